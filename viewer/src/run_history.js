// An optimization run's history.jsonl read in pieces (no DOM here, so node tests it): the page polls
// GET api/history?from=BYTES and feeds whatever text came; a line split across two polls waits for its
// end, and a malformed line is reported with its line number and skipped, never fatal.
//
// Accepted per line (one JSON object; names vary between optimizers):
//   evaluation index: "eval" | "evaluation" | "n" | "index"   (else: the count of lines read so far)
//   fitness:          "fitness" | "f" | "value" | "score"      (else "nu": {"m"} or [s, m, sigma]: the mean)
//   parameters:       "params" | "x" | "candidate": {name: number} or [number, ...] (named x0, x1, ...)
//   outcome:          "outcome" | "label" (string or number; optional, colours the scatter)

const firstKey = (o, keys) => keys.find((k) => o[k] !== undefined);

function fitnessOf(o) {
  const k = firstKey(o, ['fitness', 'f', 'value', 'score']);
  if (k !== undefined) return o[k];
  if (o.nu !== undefined) return Array.isArray(o.nu) ? o.nu[1] : o.nu && o.nu.m;
  return undefined;
}

function paramsOf(o) {
  const k = firstKey(o, ['params', 'x', 'candidate']);
  if (k === undefined) return {};
  const p = o[k];
  const out = {};
  if (Array.isArray(p)) {
    p.forEach((v, i) => {
      if (typeof v === 'number') out[`x${i}`] = v;
    });
  } else if (p && typeof p === 'object') {
    for (const [name, v] of Object.entries(p)) if (typeof v === 'number') out[name] = v;
  } else {
    throw new Error(`"${k}" is neither an object nor an array`);
  }
  return out;
}

// One parsed line -> {eval, fitness, params, outcome}; throws an Error saying what is missing.
export function normalizeRecord(o, ordinal) {
  if (o === null || typeof o !== 'object' || Array.isArray(o)) throw new Error('not a JSON object');
  const fitness = fitnessOf(o);
  if (typeof fitness !== 'number' || !Number.isFinite(fitness)) {
    throw new Error('no numeric fitness ("fitness", "f", "value", "score" or "nu")');
  }
  const ek = firstKey(o, ['eval', 'evaluation', 'n', 'index']);
  const ev = ek === undefined ? ordinal : o[ek];
  if (typeof ev !== 'number') throw new Error(`"${ek}" is not a number`);
  const ok = firstKey(o, ['outcome', 'label']);
  return { eval: ev, fitness, params: paramsOf(o), outcome: ok === undefined ? null : o[ok] };
}

export class HistoryReader {
  constructor() {
    this.pending = ''; // the start of a line whose end has not come yet
    this.line = 0; // lines consumed so far (1-based numbers in errors)
    this.records = [];
    this.errors = []; // ["line N: what"]
    this.paramNames = [];
    this.outcomes = []; // the distinct outcome values seen, in order of appearance
  }

  // Feeds the next piece of the file; returns the records it completed.
  feed(text) {
    const parts = (this.pending + text).split('\n');
    this.pending = parts.pop();
    const added = [];
    for (const raw of parts) {
      this.line += 1;
      const line = raw.trim();
      if (!line) continue;
      try {
        let o;
        try {
          o = JSON.parse(line);
        } catch (e) {
          throw new Error(`not JSON (${e.message})`);
        }
        const r = normalizeRecord(o, this.records.length + 1);
        this.records.push(r);
        added.push(r);
        for (const name of Object.keys(r.params)) if (!this.paramNames.includes(name)) this.paramNames.push(name);
        if (r.outcome !== null && !this.outcomes.includes(r.outcome)) this.outcomes.push(r.outcome);
      } catch (e) {
        this.errors.push(`line ${this.line}: ${e.message}`);
      }
    }
    return added;
  }

  // The best fitness after each record (maximize, or minimize when asked).
  bestSoFar(minimize = false) {
    let best = null;
    return this.records.map((r) => {
      if (best === null || (minimize ? r.fitness < best : r.fitness > best)) best = r.fitness;
      return best;
    });
  }
}

// Follows history.jsonl through a byte-offset API: fetchBytes(from) resolves to the bytes past `from`
// (a Uint8Array), or throws an Error whose `status` is 416 when `from` is past the file's end (the file
// was replaced: the reading starts again from 0 with a new reader). A UTF-8 character split between two
// answers waits for its end.
export class HistoryFollower {
  constructor(fetchBytes) {
    this.fetchBytes = fetchBytes;
    this.restart();
    this.restarts = 0;
  }

  restart() {
    this.reader = new HistoryReader();
    this.offset = 0;
    this.decoder = new TextDecoder();
  }

  // One poll; resolves to the records it added (all of them after a restart). Other errors propagate.
  async poll() {
    let bytes;
    try {
      bytes = await this.fetchBytes(this.offset);
    } catch (e) {
      if (e.status !== 416 || this.offset === 0) throw e;
      this.restart();
      this.restarts += 1;
      bytes = await this.fetchBytes(0);
    }
    this.offset += bytes.byteLength;
    return this.reader.feed(this.decoder.decode(bytes, { stream: true }));
  }
}
