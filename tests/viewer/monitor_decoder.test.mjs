// The viewer's monitor decoder (viewer/src/monitor_decoder.js, scene_model.js) against the same messages
// and the same expectations as the C++ decoder's tests (tests/protocol/monitor_decoder_test.cpp).
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { MonitorDecoder, MonitorParseError, playModeName } from '../../viewer/src/monitor_decoder.js';
import { gameState, sceneFacts } from '../../viewer/src/scene_model.js';
import { sharedFile } from './shared_dir.mjs';
import { FULL, UPDATE } from './synthetic_scene.mjs';

function near(actual, expected, tol, what) {
  assert.equal(actual.length, expected.length, what);
  const d = Math.hypot(...actual.map((a, i) => a - expected[i]));
  assert.ok(d <= tol, `${what}: [${actual}] is ${d} from [${expected}]`);
}

function readLines(path) {
  return readFileSync(path, 'utf8').split('\n').filter((l) => l.length > 0);
}

test('a full state gives predicates, nodes, the ball and the robot', () => {
  const d = new MonitorDecoder();
  assert.equal(d.hasFullState(), false);
  assert.equal(d.apply(FULL), 'full');
  const p = d.predicates;
  assert.equal(p.parameters.FieldLength, 30);
  assert.equal(p.parameters.BallRadius, 0.042);
  assert.equal(p.parameters.GoalWidth, undefined);
  assert.equal(p.playModes.length, 4);
  assert.equal(playModeName(p), 'BeforeKickOff');
  assert.equal(p.teamLeft, 'Test');
  assert.equal(d.scene.count, 8);
  assert.equal(d.scene.type[1], 'Light');
  assert.equal(d.scene.parent[1], 0);
  assert.equal(d.scene.load[3][0], 'models/soccerball.obj');
  assert.equal(d.scene.depth[7], 3);
  const s = gameState(d);
  near(s.ball, [1, 2, 0.042], 1e-12, 'ball');
  assert.equal(s.robots.length, 1);
  assert.equal(sceneFacts(d.scene).robots[0].torso, 5);
  assert.equal(s.robots[0].type, 4);
  assert.equal(s.robots[0].unum, 7);
  assert.equal(s.robots[0].inferredUnum, false);
  assert.equal(s.robots[0].side, 'right');
  // World = product of the ancestors' SLTs: the outer TRF adds (10, 0, 0).
  near(s.robots[0].position, [7, 0.5, 0.38], 1e-12, 'torso');
  // The torso is the robot's only part here (its top TRF is the outer one, which holds only it).
  assert.deepEqual(s.robots[0].parts.map((x) => x.name), ['naobody4']);
});

test('updates apply by pre-order index', () => {
  const d = new MonitorDecoder();
  d.apply(FULL);
  assert.equal(d.apply(UPDATE), 'update');
  const p = d.predicates;
  assert.equal(playModeName(p), 'PlayOn');
  assert.equal(p.scoreLeft, 1);
  assert.equal(p.time, 0.04);
  assert.equal(p.teamLeft, 'Test'); // kept from the full state
  const s = gameState(d);
  near(s.ball, [4, -1, 0.042], 1e-12, 'ball');
  near(s.robots[0].position, [7, 0.5, 0.2], 1e-12, 'torso');
  // Column-major "0 1 0 0 -1 0 0 0 ...": local x (column 0) points to world +y, local y to world -x.
  assert.ok(Math.abs(s.robots[0].torso[1] - 1) < 1e-12);
  assert.ok(Math.abs(s.robots[0].torso[4] + 1) < 1e-12);
  assert.equal(d.visible[7], 0);
  assert.equal(d.updates, 1);
  // One node's world matrix equals the one of the whole-tree pass.
  assert.deepEqual(Array.from(d.world(5)), Array.from(d.worldAll().slice(80, 96)));
});

test('bad messages are rejected with an offset and leave the state unchanged', () => {
  const fresh = new MonitorDecoder();
  assert.throws(() => fresh.apply('((time 1))(RDS 0 1)((nd))'), /update before any full state/);
  const d = new MonitorDecoder();
  d.apply(FULL);
  const before = gameState(d).ball;
  const bad = [
    // one node too few, a node too many, a wrong header, a broken SLT, unbalanced text, a bad number
    '((time 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 9 9 9 1)(nd StaticMesh))(nd(nd(nd))))',
    '((time 1))(RDS 0 1)((nd(nd))(nd(nd StaticMesh))(nd(nd(nd(nd StaticMesh))))(nd))',
    '((time 1))(XYZ 0 1)((nd))',
    '((time 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0)(nd StaticMesh))(nd(nd(nd(nd StaticMesh)))))',
    '((time 1))(RDS 0 1)((nd(nd))',
    '((time 1))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 x 9 9 1)(nd StaticMesh))(nd(nd(nd(nd StaticMesh)))))',
    '((time one))(RDS 0 1)((nd(nd))(nd(nd StaticMesh))(nd(nd(nd(nd StaticMesh)))))',
  ];
  for (const m of bad) {
    assert.throws(() => d.apply(m), (e) => e instanceof MonitorParseError && Number.isInteger(e.offset), m);
    assert.deepEqual(gameState(d).ball, before, m);
    assert.equal(d.predicates.time, 0, m);
  }
});

// The one-agent recording of rcssserver3d: the decoded world follows the trainer commands of
// trainer_cmds.json (same checks as MonitorDecoder.FollowsTheRecordedSessionOfTrainerCommands).
test('follows the recorded session of trainer commands', (t) => {
  const path = sharedFile('fixtures/rcssserver3d/monitor_msgs.txt');
  if (!path) return t.skip('shared file fixtures/rcssserver3d/monitor_msgs.txt not found (KICKLAB_SHARED_DIR)');
  const lines = readLines(path);
  const d = new MonitorDecoder();
  const modes = [];
  let seenPos = false, seenMove = false, seenScore = false, seenTime = false;
  let minZ = 1e9, maxZ = -1e9, ballXMax = -1e9, lastBallX = -1e9, rolledBack = false;
  lines.forEach((line, i) => {
    d.apply(line);
    const p = d.predicates;
    if (!modes.length || modes[modes.length - 1] !== p.playMode) modes.push(p.playMode);
    const s = gameState(d);
    assert.ok(s.ball, `line ${i + 1}`);
    // (ball (pos 1.0 2.0 0.042)) came during BeforeKickOff, where the rules pin the ball at the centre.
    if (s.playMode === 'BeforeKickOff' && i < 60) assert.ok(Math.hypot(s.ball[0], s.ball[1]) < 1e-6, `line ${i + 1}`);
    for (const r of s.robots) {
      if (r.inferredUnum) continue; // the body before init, still at the RSG's spawn point
      assert.equal(r.type, 0);
      assert.equal(r.side, 'left');
      const [x, y, z] = r.position;
      if (Math.hypot(x + 5, y - 1, z - 0.4) < 1e-3) seenPos = true;
      if (Math.hypot(x + 6, y + 1, z - 0.4) < 1e-3) {
        seenMove = true;
        // (move ... 90): the robot's local forward +y (matrix column 1) points to world -x.
        assert.ok(Math.abs(r.torso[4] + 1) < 1e-3, `line ${i + 1}: forward x ${r.torso[4]}`);
      }
      if (!seenPos) {
        minZ = Math.min(minZ, z);
        maxZ = Math.max(maxZ, z);
      }
      assert.equal(r.parts.length, 12, 'a Nao of type 0 has 12 meshes');
    }
    if (p.scoreLeft === 2 && p.scoreRight === 1) seenScore = true;
    if (p.time >= 100) seenTime = true;
    if (s.playMode === 'PlayOn' && p.time > 101.6) {
      if (s.ball[0] < lastBallX - 1e-9) rolledBack = true;
      lastBallX = s.ball[0];
      ballXMax = Math.max(ballXMax, s.ball[0]);
    }
  });
  assert.equal(d.fullStates, 5);
  assert.equal(d.fullStates + d.updates, lines.length);
  assert.ok(seenPos && seenMove && seenScore && seenTime, JSON.stringify({ seenPos, seenMove, seenScore, seenTime }));
  // Beamed and standing: the torso sits at 0.379-0.388 (rcssserver3d.md 3.1).
  assert.ok(minZ > 0.37 && maxZ < 0.4, `${minZ} ${maxZ}`);
  // playMode PlayOn, kickOff Left, dropBall (-> PlayOn), playMode BeforeKickOff.
  assert.deepEqual(modes, [0, 3, 1, 3, 0]);
  // (ball (vel 3 0 0)) in PlayOn: the ball rolls towards +x and slows down, never back.
  assert.ok(ballXMax > 1, `${ballXMax}`);
  assert.equal(rolledBack, false);
});

// The three-agent game: a goal, a hetero type-4 opponent, kill and repos (as
// MonitorDecoder.FollowsTheThreeAgentGame).
test('follows the three-agent game', (t) => {
  const path = sharedFile('fixtures/rcssserver3d/rules_monitor_msgs.txt');
  if (!path) return t.skip('shared file fixtures/rcssserver3d/rules_monitor_msgs.txt not found (KICKLAB_SHARED_DIR)');
  const d = new MonitorDecoder();
  let maxRobots = 0, goal = false, reposed = false, kickedOffLeft = false;
  for (const line of readLines(path)) {
    d.apply(line);
    const s = gameState(d);
    maxRobots = Math.max(maxRobots, s.robots.length);
    if (s.playMode === 'Goal_Left' && !goal) {
      goal = true;
      assert.equal(s.scoreLeft, 1);
      assert.ok(s.ball[0] > 15, `ball x ${s.ball[0]}`); // the centre crossed the goal line
    }
    for (const r of s.robots) {
      if (r.type === 4 && !r.inferredUnum) {
        assert.equal(r.side, 'right');
        if (Math.hypot(r.position[0] - 3.6, r.position[1] + 10.5, r.position[2] - 1) < 1e-3) reposed = true;
      }
    }
    if (reposed && s.playMode === 'KickOff_Left') kickedOffLeft = true;
  }
  const s = gameState(d);
  assert.equal(maxRobots, 3);
  assert.equal(s.robots.length, 2); // (kill (unum 2)(team Left)) removed one
  assert.equal(s.teamLeft, 'Test');
  assert.equal(s.teamRight, 'Opp');
  assert.ok(goal && reposed && kickedOffLeft, JSON.stringify({ goal, reposed, kickedOffLeft }));
  // Each body part sits near its torso (within a Nao's size), and the feet below it.
  for (const r of s.robots) {
    for (const part of r.parts) {
      const dist = Math.hypot(part.matrix[12] - r.position[0], part.matrix[13] - r.position[1], part.matrix[14] - r.position[2]);
      assert.ok(dist < 0.5, `${part.name} ${dist} m from the torso`);
    }
    const foot = r.parts.find((x) => x.name === 'lfoot');
    assert.ok(foot.matrix[14] < r.position[2] - 0.2, `foot z ${foot.matrix[14]}, torso z ${r.position[2]}`);
  }
});
