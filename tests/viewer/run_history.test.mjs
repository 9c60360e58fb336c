// An optimization run's history.jsonl read in the pieces the page polls: lines split across polls, the
// optimizers' different field names, malformed lines reported with their number and skipped.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { HistoryFollower, HistoryReader, normalizeRecord } from '../../viewer/src/run_history.js';

test('a line split across two polls is read once, whole', () => {
  const h = new HistoryReader();
  const text = '{"eval": 1, "fitness": 0.5, "params": {"a": 1, "b": 2}}\n{"eval": 2, "fitness": 0.75, "params": {"a": 3, "b": 4}}\n';
  const cut = text.indexOf('0.75') + 2; // in the middle of a number
  assert.equal(h.feed(text.slice(0, cut)).length, 1);
  assert.equal(h.feed('').length, 0);
  const second = h.feed(text.slice(cut));
  assert.equal(second.length, 1);
  assert.deepEqual(second[0], { eval: 2, fitness: 0.75, params: { a: 3, b: 4 }, outcome: null });
  assert.deepEqual(h.paramNames, ['a', 'b']);
  assert.deepEqual(h.errors, []);
});

test('every byte fed one at a time gives the same records as the whole file', () => {
  const lines = [];
  for (let i = 1; i <= 20; i += 1) lines.push(JSON.stringify({ n: i, f: Math.sin(i), x: [i, -i], label: i % 3 ? 'WORST' : 'BEST' }));
  const text = lines.join('\n') + '\n';
  const whole = new HistoryReader();
  whole.feed(text);
  const bytes = new HistoryReader();
  for (const ch of text) bytes.feed(ch);
  assert.equal(whole.records.length, 20);
  assert.deepEqual(bytes.records, whole.records);
  assert.deepEqual(whole.paramNames, ['x0', 'x1']);
  assert.deepEqual(whole.outcomes, ['WORST', 'BEST']);
  assert.equal(whole.records[4].fitness, Math.sin(5));
});

test('a malformed line is reported with its number and the rest is still read', () => {
  const h = new HistoryReader();
  h.feed('{"eval": 1, "score": 3}\nnot json at all\n{"eval": 3}\n\n{"evaluation": 4, "value": 5, "outcome": 1}\n');
  assert.deepEqual(h.records.map((r) => [r.eval, r.fitness, r.outcome]), [[1, 3, null], [4, 5, 1]]);
  assert.equal(h.errors.length, 2);
  assert.match(h.errors[0], /^line 2: not JSON/);
  assert.match(h.errors[1], /^line 3: no numeric fitness/);
});

test('field names: nu means (s, m, sigma), missing index counts lines, candidate is the parameters', () => {
  assert.equal(normalizeRecord({ nu: { s: 3, m: 1.25, sigma: 0.1 } }, 7).fitness, 1.25);
  assert.equal(normalizeRecord({ nu: [3, 2.5, 0.1] }, 7).fitness, 2.5);
  assert.equal(normalizeRecord({ f: 1 }, 7).eval, 7);
  assert.deepEqual(normalizeRecord({ f: 1, candidate: { speed: 0.3, name: 'x' } }, 1).params, { speed: 0.3 });
  assert.throws(() => normalizeRecord([1, 2], 1), /not a JSON object/);
  assert.throws(() => normalizeRecord({ f: 1, params: 3 }, 1), /neither an object nor an array/);
});

test('best so far follows the maximum, or the minimum when asked', () => {
  const h = new HistoryReader();
  h.feed([3, 1, 4, 1, 5, 0].map((f, i) => JSON.stringify({ eval: i, fitness: f })).join('\n') + '\n');
  assert.deepEqual(h.bestSoFar(), [3, 3, 4, 4, 5, 5]);
  assert.deepEqual(h.bestSoFar(true), [3, 1, 1, 1, 1, 0]);
});

// A stand-in for GET api/history?from=BYTES over a file held in memory (replaceable, like the real one).
function fakeHistory(initial) {
  const h = { file: Buffer.from(initial), calls: [] };
  h.fetch = async (from) => {
    h.calls.push(from);
    if (from > h.file.length) throw Object.assign(new Error('past the end'), { status: 416 });
    return new Uint8Array(h.file.subarray(from));
  };
  return h;
}

test('following the file: offsets advance by bytes, a UTF-8 character split between polls survives', async () => {
  const first = '{"eval": 1, "fitness": 1, "outcome": "gut für"}\n';
  const h = fakeHistory(first.slice(0, first.indexOf('ü')));
  h.file = Buffer.concat([h.file, Buffer.from('ü').subarray(0, 1)]); // half of the two-byte ü
  const f = new HistoryFollower(h.fetch);
  assert.equal((await f.poll()).length, 0);
  h.file = Buffer.from(first + '{"eval": 2, "fitness": 2}\n');
  assert.equal((await f.poll()).length, 2);
  assert.deepEqual(f.reader.outcomes, ['gut für']);
  assert.equal(f.offset, Buffer.byteLength(first) + 26);
  assert.deepEqual(h.calls, [0, Buffer.byteLength(first.slice(0, first.indexOf('ü'))) + 1]);
  assert.equal((await f.poll()).length, 0);
});

test('a replaced (shorter) file is read again from its start', async () => {
  const h = fakeHistory('{"eval": 1, "fitness": 5}\n{"eval": 2, "fitness": 6}\n');
  const f = new HistoryFollower(h.fetch);
  await f.poll();
  assert.equal(f.reader.records.length, 2);
  h.file = Buffer.from('{"eval": 1, "fitness": 0.5}\n');
  const added = await f.poll();
  assert.equal(f.restarts, 1);
  assert.deepEqual(added.map((r) => r.fitness), [0.5]);
  assert.deepEqual(f.reader.records.map((r) => r.fitness), [0.5]);
  // Other failures are the caller's to show.
  const broken = new HistoryFollower(async () => {
    throw Object.assign(new Error('HTTP 500'), { status: 500 });
  });
  await assert.rejects(broken.poll(), /HTTP 500/);
});
