// RoboViz drawing sets on the page: shapes accumulate in a set's back buffer, a swap by name prefix shows
// them, a set can be switched off; malformed frames are refused with a reason.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { DrawSets, MAX_SHAPES_PER_SET, parseDrawFrame } from '../../viewer/src/draw_sets.js';

const line = (set, x) => `draw ${JSON.stringify({ op: 'line', set, a: [x, 0, 0], b: [x, 1, 0], thickness: 2, color: [1, 0, 0, 1] })}`;
const swap = (set) => `draw ${JSON.stringify({ op: 'swap', set })}`;

test('shapes accumulate unseen until their set is swapped', () => {
  const d = new DrawSets();
  d.applyFrame(line('agent.1.path', 1));
  d.applyFrame(line('agent.1.path', 2));
  assert.deepEqual(d.names(), ['agent.1.path']);
  assert.equal(d.shown('agent.1.path').length, 0);
  d.applyFrame(swap('agent.1.path'));
  assert.deepEqual(d.shown('agent.1.path').map((s) => s.a[0]), [1, 2]);
  // The next frame's shapes replace these only at the next swap.
  d.applyFrame(line('agent.1.path', 3));
  assert.deepEqual(d.shown('agent.1.path').map((s) => s.a[0]), [1, 2]);
  d.applyFrame(swap('agent.1.path'));
  assert.deepEqual(d.shown('agent.1.path').map((s) => s.a[0]), [3]);
  // A swap with nothing drawn since empties the set.
  d.applyFrame(swap('agent.1.path'));
  assert.equal(d.shown('agent.1.path').length, 0);
});

test('a swap shows every set whose name starts with its prefix, and only those', () => {
  const d = new DrawSets();
  d.applyFrame(line('a1.path', 1));
  d.applyFrame(line('a1.target', 2));
  d.applyFrame(line('a2.path', 3));
  d.applyFrame(swap('a1.'));
  assert.equal(d.shown('a1.path').length, 1);
  assert.equal(d.shown('a1.target').length, 1);
  assert.equal(d.shown('a2.path').length, 0);
  d.applyFrame(swap(''));
  assert.equal(d.shown('a2.path').length, 1);
  assert.equal(d.shown('a1.path').length, 0, 'the empty prefix swaps a1.path too, whose back buffer was empty');
});

test('a set switched off is not drawn but keeps its shapes', () => {
  const d = new DrawSets();
  d.applyFrame(line('x', 1));
  d.applyFrame(line('y', 2));
  d.applyFrame(swap(''));
  const v0 = d.version;
  d.setEnabled('x', false);
  assert.ok(d.version > v0);
  assert.deepEqual(d.visible().map((s) => s.name), ['y']);
  assert.equal(d.isEnabled('x'), false);
  d.setEnabled('x', true);
  assert.deepEqual(d.visible().map((s) => [s.name, s.shapes.length]), [['x', 1], ['y', 1]]);
});

test('every shape kind is accepted with its geometry; malformed frames say why', () => {
  const d = new DrawSets();
  const ok = [
    { op: 'circle', set: 's', x: 0, y: 0, radius: 1, thickness: 1, color: [0, 1, 0, 1] },
    { op: 'point', set: 's', p: [0, 0, 0], size: 4, color: [0, 1, 0, 1] },
    { op: 'sphere', set: 's', p: [0, 0, 1], radius: 0.2, color: [0, 1, 0, 0.5] },
    { op: 'polygon', set: 's', points: [[0, 0, 0], [1, 0, 0], [1, 1, 0]], color: [0, 0, 1, 1] },
    { op: 'annotation', set: 's', p: [0, 0, 1], text: 'hello', color: [1, 1, 1, 1] },
  ];
  for (const c of ok) d.applyFrame(`draw ${JSON.stringify(c)}`);
  d.applyFrame(swap('s'));
  assert.deepEqual(d.shown('s').map((s) => s.op), ['circle', 'point', 'sphere', 'polygon', 'annotation']);
  assert.throws(() => parseDrawFrame('draw {"op":"line","set":"s","a":[0,0],"b":[1,1,1]}'), /line: needs a/);
  assert.throws(() => parseDrawFrame('draw {"op":"blob","set":"s"}'), /unknown drawing op "blob"/);
  assert.throws(() => parseDrawFrame('draw {"op":"swap"}'), /no set name/);
  assert.throws(() => parseDrawFrame('draw {"op":"circle",'), /not JSON/);
  assert.throws(() => parseDrawFrame('draw {"op":"polygon","set":"s","points":[[0,0,0],[1,0,0]]}'), /at least three/);
  assert.throws(() => parseDrawFrame('draw {"op":"point","set":"s","p":[0,0,0],"color":[1,"x",0,1]}'), /color/);
  assert.throws(() => parseDrawFrame('(time 1)'), /no "draw " prefix/);
});

test('a set that is never swapped keeps at most MAX_SHAPES_PER_SET shapes, the newest', () => {
  const d = new DrawSets();
  for (let i = 0; i < MAX_SHAPES_PER_SET + 10; i += 1) d.apply({ op: 'point', set: 'p', p: [i, 0, 0] });
  d.applyFrame(swap('p'));
  const shown = d.shown('p');
  assert.equal(shown.length, MAX_SHAPES_PER_SET);
  assert.equal(shown[0].p[0], 10);
  assert.equal(shown[shown.length - 1].p[0], MAX_SHAPES_PER_SET + 9);
});
