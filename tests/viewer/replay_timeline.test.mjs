// Seeking in a replay (viewer/src/replay_timeline.js): any frame reached through snapshots equals the
// same frame reached by decoding every line in order.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { MonitorDecoder } from '../../viewer/src/monitor_decoder.js';
import { ReplayError, ReplayTimeline } from '../../viewer/src/replay_timeline.js';
import { gameState } from '../../viewer/src/scene_model.js';
import { sharedFile } from './shared_dir.mjs';
import { FULL, ballUpdate } from './synthetic_scene.mjs';

// 1 full state, then the ball rolls along x for 200 frames; the left team scores at frame 150.
function syntheticReplay() {
  const lines = [FULL];
  for (let i = 1; i <= 200; ++i) lines.push(ballUpdate((i * 0.04).toFixed(2), (i * 0.01).toFixed(2), 0, i === 150 ? '(score_left 1)' : ''));
  return lines;
}

test('seeking by frame and by time gives the state of a sequential decode', () => {
  const lines = syntheticReplay();
  const tl = new ReplayTimeline(lines.join('\n') + '\n', { snapshotEvery: 16 });
  assert.equal(tl.frameCount, 201);
  assert.ok(Math.abs(tl.duration - 8) < 1e-12);
  const order = [200, 3, 150, 149, 17, 16, 15, 0, 199, 64, 65, 100];
  for (const f of order) {
    assert.equal(tl.goto(f), f);
    const s = gameState(tl.decoder);
    const x = f === 0 ? 1 : f * 0.01; // the full state has the ball at (1, 2)
    assert.ok(Math.abs(s.ball[0] - x) < 1e-9, `frame ${f}: ball x ${s.ball[0]}`);
    assert.equal(s.scoreLeft, f >= 150 ? 1 : 0, `frame ${f}`);
  }
  assert.equal(tl.frameAtTime(2.0), 50);
  assert.equal(tl.frameAtTime(2.01), 51);
  assert.equal(tl.frameAtTime(-1), 0);
  assert.equal(tl.frameAtTime(99), 200);
  assert.deepEqual(tl.goals, [150]);
  assert.equal(tl.nextGoalFrame(0), 75);
  assert.equal(tl.nextGoalFrame(75), 150); // within the lead: to the goal itself
  assert.equal(tl.nextGoalFrame(150), null);
  assert.equal(tl.goto(-5), 0);
  assert.equal(tl.goto(1e9), 200);
});

test('a malformed line is reported with its line number', () => {
  const lines = syntheticReplay();
  lines[41] = lines[41].slice(0, 60); // truncated
  assert.throws(() => new ReplayTimeline(lines.join('\n')), (e) => e instanceof ReplayError && e.line === 42 && /line 42/.test(e.message));
  assert.throws(() => new ReplayTimeline(''), (e) => e instanceof ReplayError && /empty/.test(e.message));
  assert.throws(() => new ReplayTimeline(lines.slice(1).join('\n')), (e) => e.line === 1 && /before any full state/.test(e.message));
});

test('seeking through the recorded three-agent game (several full states) matches a sequential decode', (t) => {
  const path = sharedFile('fixtures/rcssserver3d/rules_monitor_msgs.txt');
  if (!path) return t.skip('shared file fixtures/rcssserver3d/rules_monitor_msgs.txt not found (KICKLAB_SHARED_DIR)');
  const text = readFileSync(path, 'utf8');
  const tl = new ReplayTimeline(text, { snapshotEvery: 20 });
  const seq = new MonitorDecoder();
  const expected = [];
  for (const line of tl.lines) {
    seq.apply(line);
    expected.push({ world: Array.from(seq.worldAll()), time: seq.predicates.time, mode: seq.predicates.playMode, score: seq.predicates.scoreLeft });
  }
  assert.equal(tl.goals.length, 1);
  const g = tl.goals[0]; // the left team's goal: the score goes from 0 to 1 there
  assert.deepEqual([expected[g - 1].score, expected[g].score], [0, 1]);
  assert.equal(tl.nextGoalFrame(g), null);
  assert.ok(tl.nextGoalFrame(0) > 0 && tl.nextGoalFrame(0) <= g);
  for (const f of [259, 0, 130, 129, 21, 20, 19, 200, 1, tl.goals[0]]) {
    tl.goto(f);
    assert.equal(tl.decoder.predicates.time, expected[f].time, `frame ${f}`);
    assert.equal(tl.decoder.predicates.playMode, expected[f].mode, `frame ${f}`);
    assert.deepEqual(Array.from(tl.decoder.worldAll()), expected[f].world, `frame ${f}`);
  }
});
