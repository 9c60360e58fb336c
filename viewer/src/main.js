// The viewer page: wires the data source (replay, live stream with debug drawings, or an optimization
// run), the decoder, the three.js scene, the HUD, the camera modes and the replay controls, and exposes
// window.kicklab for end-to-end tests.
import * as THREE from 'three';

import { CameraModes } from './camera_modes.js';
import { fetchInfo, fetchReplay, openLive } from './data_source.js';
import { DrawSets } from './draw_sets.js';
import { DrawView } from './draw_view.js';
import { buildField } from './field_view.js';
import { Hud } from './hud.js';
import { MonitorDecoder } from './monitor_decoder.js';
import { ReplayControls } from './replay_controls.js';
import { ReplayTimeline } from './replay_timeline.js';
import { RobotView } from './robot_view.js';
import { RunView } from './run_view.js';
import { gameState } from './scene_model.js';

const byId = (id) => document.getElementById(id);

const hud = new Hud();
const canvas = byId('view');
// preserveDrawingBuffer: a test reads the canvas pixels after a frame was drawn.
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1b2a1b);
scene.add(new THREE.HemisphereLight(0xffffff, 0x445544, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(-10, -6, 20);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
camera.up.set(0, 0, 1);
const robots = new RobotView(scene);
const cameras = new CameraModes(camera, canvas, 30);
const drawSets = new DrawSets();
const drawView = new DrawView(scene, drawSets, byId('draw-sets'));

const view = {
  mode: null, // 'replay' | 'live' | 'run'
  run: null, // the RunView of an optimization run
  drawFrames: 0, // live: debug drawing frames received
  drawErrors: [], // live: the last few malformed drawing frames, with what is wrong
  name: '',
  decoder: null, // the decoder whose state is shown
  timeline: null,
  controls: null,
  liveMessages: 0,
  connected: false, // live: the WebSocket is open
  field: null,
  fieldKey: '',
  players: '',
  last: null, // the last drawn game state
};

function resize() {
  const w = window.innerWidth;
  const h = window.innerHeight;
  renderer.setSize(w, h, false);
  canvas.style.width = `${w}px`;
  canvas.style.height = `${h}px`;
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => {
  resize();
  draw();
});
resize();

function ensureField(s) {
  const key = [s.fieldLength, s.fieldWidth, s.goalWidth, s.goalHeight, s.goalDepth].join(' ');
  if (key === view.fieldKey) return;
  if (view.field) scene.remove(view.field);
  view.field = buildField(s);
  view.fieldKey = key;
  scene.add(view.field);
  cameras.fieldLength = s.fieldLength;
}

// The follow-a-player list: one entry per robot, "L7" / "R3".
function ensurePlayerList(s) {
  const ids = s.robots.map((r) => `${r.side === 'left' ? 'L' : r.side === 'right' ? 'R' : 'N'}${r.unum}`);
  const key = ids.join(' ');
  if (key === view.players) return;
  view.players = key;
  const select = byId('player-select');
  const keep = select.value;
  select.replaceChildren(...ids.map((id, i) => new Option(id, `${s.robots[i].side} ${s.robots[i].unum}`)));
  if ([...select.options].some((o) => o.value === keep)) select.value = keep;
}

function draw() {
  if (view.mode === 'run') return; // no field: the run view draws itself when its history grows
  drawView.update();
  const d = view.decoder;
  if (d && d.hasFullState()) {
    const s = gameState(d);
    ensureField(s);
    ensurePlayerList(s);
    robots.update(s);
    hud.update(s);
    cameras.update(s);
    view.last = s;
  } else {
    cameras.update({ robots: [], ball: null });
  }
  renderer.render(scene, camera);
}

let lastTick = performance.now();
function loop(now) {
  const dt = (now - lastTick) / 1000;
  lastTick = now;
  if (view.controls) view.controls.tick(dt);
  draw();
  requestAnimationFrame(loop);
}

function setCameraMode(mode) {
  let player = null;
  if (mode === 'player') {
    const v = byId('player-select').value;
    if (!v) return;
    const [side, unum] = v.split(' ');
    player = { side, unum: Number(unum) };
  }
  cameras.set(mode, player);
  for (const m of ['orbit', 'ball', 'player', 'top']) byId(`cam-${m}`).classList.toggle('active', m === mode);
  draw();
}
for (const m of ['orbit', 'ball', 'player', 'top']) byId(`cam-${m}`).addEventListener('click', () => setCameraMode(m));
byId('player-select').addEventListener('change', () => {
  if (cameras.mode === 'player') setCameraMode('player');
});

function summary() {
  const s = view.last;
  return {
    mode: view.mode,
    name: view.name,
    frame: view.timeline ? view.timeline.frame : view.liveMessages - 1,
    frameCount: frameCount(),
    camera: cameras.mode,
    connected: view.connected,
    clock: byId('clock').textContent,
    error: byId('error').hidden ? null : byId('error').textContent,
    drawings: {
      frames: view.drawFrames,
      errors: [...view.drawErrors],
      sets: drawSets.names().map((n) => ({ name: n, enabled: drawSets.isEnabled(n), shown: drawSets.shown(n).length })),
    },
    ...(view.run && { run: view.run.summary() }),
    ...(s && {
      time: s.time,
      half: s.half,
      scoreLeft: s.scoreLeft,
      scoreRight: s.scoreRight,
      playMode: s.playMode,
      teamLeft: s.teamLeft,
      teamRight: s.teamRight,
      ball: s.ball,
      robots: s.robots.map((r) => ({ side: r.side, unum: r.unum, type: r.type, position: r.position })),
    }),
  };
}

function frameCount() {
  return view.timeline ? view.timeline.frameCount : view.liveMessages;
}

// World point -> canvas position in CSS pixels from the canvas's top-left corner (the canvas fills the
// window, so these are page coordinates too); inView false when behind the camera or off the canvas.
function worldToScreen(x, y, z) {
  camera.updateMatrixWorld();
  const v = new THREE.Vector3(x, y, z).project(camera);
  const rect = canvas.getBoundingClientRect();
  return {
    x: ((v.x + 1) / 2) * rect.width,
    y: ((1 - v.y) / 2) * rect.height,
    inView: Math.abs(v.x) <= 1 && Math.abs(v.y) <= 1 && v.z > -1 && v.z < 1,
  };
}

// RGBA of the drawn frame at a CSS-pixel canvas position (what worldToScreen returns).
function pixel(x, y) {
  const gl = renderer.getContext();
  const ratio = renderer.getPixelRatio();
  const px = Math.round(x * ratio);
  const py = gl.drawingBufferHeight - 1 - Math.round(y * ratio);
  const out = new Uint8Array(4);
  gl.readPixels(px, py, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
  return Array.from(out);
}

let resolveReady;
const ready = new Promise((r) => {
  resolveReady = r;
});

window.kicklab = {
  ready, // resolves to {ok: true} once the first frame is drawn, or {ok: false, error} when loading failed
  state: summary,
  worldToScreen,
  pixel,
  frameCount,
  // Seeks a replay to game time t (s); resolves to the state once that frame is drawn.
  seek(t) {
    if (view.controls) {
      view.controls.setPlaying(false);
      view.controls.seek(t);
    }
    draw();
    return Promise.resolve(summary());
  },
  setCamera(mode) {
    setCameraMode(mode);
    return summary();
  },
  render() {
    draw();
    return summary();
  },
  // Switches a debug drawing set on or off, as its checkbox in #draw-sets does.
  setDrawSet(name, enabled) {
    drawSets.setEnabled(name, enabled);
    draw();
    return summary();
  },
};

// A drawing frame from the live socket; a malformed one is counted and shown in the status line, and the
// stream goes on (an agent's bad drawing must not stop the game from being watched).
function applyDrawFrame(text) {
  view.drawFrames += 1;
  try {
    drawSets.applyFrame(text);
  } catch (e) {
    view.drawErrors.push(e.message);
    if (view.drawErrors.length > 10) view.drawErrors.shift();
    hud.status(`live ${view.name}: connected; drawing ignored: ${e.message}`);
  }
}

function showError(message) {
  hud.error(message);
  console.error(message);
}

async function start() {
  let info;
  try {
    info = await fetchInfo();
  } catch (e) {
    showError(`Cannot reach the kicklab server: ${e.message}`);
    resolveReady({ ok: false, error: e.message });
    return;
  }
  view.mode = info.mode;
  view.name = info.name || '';
  document.title = `kicklab viewer: ${view.name}`;
  if (info.mode === 'run') {
    for (const id of ['view', 'hud', 'camera-bar']) byId(id).hidden = true;
    view.run = new RunView(info);
    await view.run.poll();
    if (view.run.pollError) showError(`Run ${view.name}: ${view.run.pollError}`);
    resolveReady(view.run.pollError ? { ok: false, error: view.run.pollError } : { ok: true });
    setTimeout(() => view.run.start(), 1000);
  } else if (info.mode === 'replay') {
    hud.status(`replay ${view.name}: loading`);
    try {
      const text = await fetchReplay();
      const t0 = performance.now();
      view.timeline = new ReplayTimeline(text);
      view.decoder = view.timeline.decoder;
      hud.status(`replay ${view.name}: ${view.timeline.frameCount} frames, decoded in ${((performance.now() - t0) / 1000).toFixed(1)} s`);
      view.controls = new ReplayControls(view.timeline, draw);
    } catch (e) {
      const message = `Replay ${view.name}: ${e.message}`;
      showError(message);
      hud.status(`replay ${view.name}: not shown`);
      draw();
      resolveReady({ ok: false, error: message });
      return;
    }
    draw();
    resolveReady({ ok: true });
  } else {
    view.decoder = new MonitorDecoder();
    let first = true;
    hud.status(`live ${view.name}: connecting`);
    openLive(
      (text) => {
        if (text.startsWith('draw ')) {
          applyDrawFrame(text);
          return;
        }
        try {
          view.decoder.apply(text);
          view.liveMessages += 1;
          if (first && view.decoder.hasFullState()) {
            first = false;
            draw();
            resolveReady({ ok: true });
          }
        } catch (e) {
          showError(`Live stream, message ${view.liveMessages + 1}: ${e.message}`);
        }
      },
      (connected) => {
        view.connected = connected;
        hud.status(`live ${view.name}: ${connected ? 'connected' : 'disconnected, retrying'}`);
        // A new connection starts with a full state again: drop the old one's scene.
        // The drawings of the old connection are stale too.
        if (connected) view.decoder = new MonitorDecoder();
        if (connected) drawSets.clear();
        if (connected) first = true;
      },
    );
  }
}

requestAnimationFrame(loop);
start();
