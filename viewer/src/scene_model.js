// What a monitor scene graph holds for a soccer viewer: the ball and every robot with its body parts.
// rcssserver3d.md 7.2: a robot is found by its torso mesh models/naobody<type>.obj, which hangs under an
// extra TRF (the mesh's fixed rotation); that TRF's parent is the torso pose (AgentAspect). The body
// parts are the siblings of the torso under the robot's top TRF, each a TRF holding a models/*.obj mesh
// (directly, or under another fixed-rotation TRF like the head). Team side and number come from the
// torso mesh's materials matLeft/matRight and matNum<unum> (renamed by the server after init, as in
// src/sim/monitor_scene.cpp); before init they read matTeam/matNum, and such robots are numbered by order
// within their team. Pure JS, no DOM.

import { playModeName } from './monitor_decoder.js';

const BODY = 'models/naobody';
const BALL = 'models/soccerball.obj';

function firstLoad(scene, i) {
  const l = scene.load[i];
  return l && l.length ? l[0] : '';
}

// Subtree of node r in pre-order: r+1 .. end-1.
function subtreeEnd(scene, r) {
  let e = r + 1;
  while (e < scene.count && scene.depth[e] > scene.depth[r]) ++e;
  return e;
}

// 'models/rupperarm0.obj' -> 'rupperarm0'
function meshName(path) {
  const slash = path.lastIndexOf('/');
  const dot = path.lastIndexOf('.');
  return path.slice(slash + 1, dot > slash ? dot : path.length);
}

// Structure facts of one full state, computed once and cached on the (frozen) scene.
export function sceneFacts(scene) {
  if (scene.cache.facts) return scene.cache.facts;
  let ball = -1;
  const robots = [];
  for (let i = 0; i < scene.count; ++i) {
    const load = firstLoad(scene, i);
    if (ball < 0 && load === BALL && scene.parent[i] >= 0) ball = scene.parent[i];
    if (!load.startsWith(BODY)) continue;
    const meshTrf = scene.parent[i];
    const torso = meshTrf >= 0 ? scene.parent[meshTrf] : -1;
    if (torso < 0) continue;
    const type = Number.parseInt(load.slice(BODY.length), 10);
    let side = 'none';
    let unum = null;
    for (const m of scene.materials[i] || []) {
      if (m === 'matLeft') side = 'left';
      else if (m === 'matRight') side = 'right';
      else if (m.startsWith('matNum') && m.length > 6) {
        const u = Number.parseInt(m.slice(6), 10);
        if (Number.isInteger(u)) unum = u;
      }
    }
    robots.push({ torso, mesh: i, root: scene.parent[torso], type: Number.isInteger(type) ? type : 0, side, unum });
  }
  // A robot's top TRF holds exactly one torso; otherwise (a torso at the top level, or several robots
  // under one TRF) only the torso's own subtree is taken as the robot.
  const torsosPerRoot = new Map();
  for (const r of robots) torsosPerRoot.set(r.root, (torsosPerRoot.get(r.root) || 0) + 1);
  const counted = { left: 0, right: 0, none: 0 };
  for (const r of robots) {
    const top = r.root >= 0 && torsosPerRoot.get(r.root) === 1 ? r.root : r.torso;
    r.parts = [];
    if (top === r.torso) {
      r.parts.push({ node: r.torso, mesh: r.mesh, name: meshName(firstLoad(scene, r.mesh)) });
    } else {
      const end = subtreeEnd(scene, top);
      for (let i = top + 1; i < end; ++i) {
        const load = firstLoad(scene, i);
        if (scene.type[i] !== 'StaticMesh' || !load.startsWith('models/')) continue;
        // The part's pose is its ancestor TRF right under the robot's top (skipping fixed mesh rotations).
        let node = scene.parent[i];
        while (node >= 0 && scene.parent[node] !== top) node = scene.parent[node];
        if (node >= 0) r.parts.push({ node, mesh: i, name: meshName(load) });
      }
    }
    counted[r.side] += 1;
    r.inferredUnum = r.unum === null;
    if (r.unum === null) r.unum = counted[r.side];
  }
  const facts = { ball, robots };
  scene.cache.facts = facts;
  return facts;
}

function position(world, node) {
  const o = node * 16;
  return [world[o + 12], world[o + 13], world[o + 14]];
}

// The game state of a decoder at this moment: predicates, ball, every robot (torso position and the world
// matrix of each body part). `world` may be passed in when already computed.
export function gameState(decoder, world = decoder.worldAll()) {
  const p = decoder.predicates;
  const facts = sceneFacts(decoder.scene);
  return {
    time: p.time,
    half: p.half,
    scoreLeft: p.scoreLeft,
    scoreRight: p.scoreRight,
    playMode: playModeName(p),
    teamLeft: p.teamLeft,
    teamRight: p.teamRight,
    fieldLength: p.parameters.FieldLength ?? 30,
    fieldWidth: p.parameters.FieldWidth ?? 20,
    goalWidth: p.parameters.GoalWidth ?? 2.1,
    goalHeight: p.parameters.GoalHeight ?? 0.8,
    goalDepth: p.parameters.GoalDepth ?? 0.6,
    ballRadius: p.parameters.BallRadius ?? 0.042,
    ball: facts.ball >= 0 ? position(world, facts.ball) : null,
    robots: facts.robots.map((r) => ({
      side: r.side,
      unum: r.unum,
      inferredUnum: r.inferredUnum,
      type: r.type,
      position: position(world, r.torso),
      torso: world.slice(r.torso * 16, r.torso * 16 + 16),
      parts: r.parts.map((part) => ({ name: part.name, matrix: world.slice(part.node * 16, part.node * 16 + 16) })),
    })),
  };
}
