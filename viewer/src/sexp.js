// A small S-expression reader for the rare, short parts of the monitor stream (predicates, full states):
// lists become arrays, atoms stay strings. Every list records its start offset in `at`, so an error can
// name where it is. The per-frame updates do not come through here: monitor_decoder.js scans them in
// place, because building arrays for 15000 frames would be the slow part of opening a replay.

export class SexpError extends Error {
  constructor(offset, reason) {
    super(`${reason} (at offset ${offset})`);
    this.offset = offset;
    this.reason = reason;
  }
}

const OPEN = 40;
const CLOSE = 41;

export function isSpace(c) {
  return c === 32 || c === 10 || c === 13 || c === 9;
}

// Parses text[start, end) into its top-level lists. Throws SexpError on unbalanced text, on atoms outside a
// list and on nesting deeper than maxDepth.
export function parseLists(text, start = 0, end = text.length, maxDepth = 256) {
  const roots = [];
  const stack = [];
  let i = start;
  while (i < end) {
    const c = text.charCodeAt(i);
    if (c === OPEN) {
      if (stack.length >= maxDepth) throw new SexpError(i, 'nesting too deep');
      const list = [];
      list.at = i;
      if (stack.length === 0) roots.push(list);
      else stack[stack.length - 1].push(list);
      stack.push(list);
      ++i;
    } else if (c === CLOSE) {
      if (stack.length === 0) throw new SexpError(i, "unbalanced ')'");
      stack.pop();
      ++i;
    } else if (isSpace(c)) {
      ++i;
    } else {
      let j = i + 1;
      while (j < end) {
        const d = text.charCodeAt(j);
        if (d === OPEN || d === CLOSE || isSpace(d)) break;
        ++j;
      }
      if (stack.length === 0) throw new SexpError(i, 'atom outside a list');
      stack[stack.length - 1].push(text.slice(i, j));
      i = j;
    }
  }
  if (stack.length !== 0) throw new SexpError(stack[stack.length - 1].at, "unbalanced '(': text ends inside a list");
  return roots;
}

// Index just past the list that opens at text[start] (which must be '('), or -1 if it never closes.
export function listEnd(text, start) {
  let depth = 0;
  for (let i = start; i < text.length; ++i) {
    const c = text.charCodeAt(i);
    if (c === OPEN) ++depth;
    else if (c === CLOSE && --depth === 0) return i + 1;
  }
  return -1;
}
