// Decoder for rcssserver3d's monitor stream (../shared/spec/rcssserver3d.md 7.2), the JS twin of
// src/protocol/monitor_decoder.cpp:
//   (<predicates>)(RSG 0 1)(<scene graph>)   a full state: the whole tree in pre-order
//   (<predicates>)(RDS 0 1)(<same tree>)     an update: the same pre-order, only changed SLTs
// The tree's structure (types, parents, meshes, materials) is fixed between full states and kept in a
// frozen `scene` object; what updates change (the SLT matrices and visibility) lives in two typed arrays,
// so a snapshot for seeking is two array copies.
// Pure JS, no DOM: the page and the Node tests use the same file.

import { SexpError, isSpace, listEnd, parseLists } from './sexp.js';

export { SexpError as MonitorParseError };

const MAX_DEPTH = 256;
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

export function emptyPredicates() {
  return {
    parameters: {}, // soccer parameters of the full state: FieldLength -> 30, ...
    playModes: [], // index -> name
    time: 0,
    half: 1,
    scoreLeft: 0,
    scoreRight: 0,
    playMode: 0,
    teamLeft: '',
    teamRight: '',
    passModeScoreWaitLeft: null, // present only in the message that carried it
    passModeScoreWaitRight: null,
    fouls: [], // the fouls of the last message only: {index, type, team (1 left, 2 right), unum}
  };
}

export function clonePredicates(p) {
  return { ...p, parameters: { ...p.parameters }, fouls: p.fouls.slice() };
}

export function playModeName(p) {
  return p.playMode >= 0 && p.playMode < p.playModes.length ? p.playModes[p.playMode] : '';
}

function fail(at, what) {
  throw new SexpError(at, what);
}

function toNumber(atom, at, what) {
  if (typeof atom !== 'string' || atom === '') fail(at, `${what}: not a number`);
  const v = Number(atom);
  if (Number.isNaN(v)) fail(at, `${what}: not a number: ${atom}`);
  return v;
}

function toInt(atom, at, what) {
  const v = toNumber(atom, at, what);
  if (!Number.isInteger(v)) fail(at, `${what}: not an integer: ${atom}`);
  return v;
}

function single(item, what) {
  if (item.length !== 2) fail(item.at, `(${what} <value>) expected`);
  return item[1];
}

// Applies a parsed predicate list to p (mutates it); `full` tells a full state, which lists the soccer
// parameters anew.
function readPredicates(list, p, full) {
  p.passModeScoreWaitLeft = null;
  p.passModeScoreWaitRight = null;
  p.fouls = [];
  if (full) p.parameters = {};
  for (const item of list) {
    if (!Array.isArray(item)) fail(list.at, 'predicates: expected (<name> ...)');
    const key = item[0];
    if (typeof key !== 'string') fail(item.at, 'predicates: item without a name');
    switch (key) {
      case 'time': p.time = toNumber(single(item, key), item.at, key); break;
      case 'half': p.half = toInt(single(item, key), item.at, key); break;
      case 'score_left': p.scoreLeft = toInt(single(item, key), item.at, key); break;
      case 'score_right': p.scoreRight = toInt(single(item, key), item.at, key); break;
      case 'play_mode': p.playMode = toInt(single(item, key), item.at, key); break;
      case 'team_left':
      case 'team_right': {
        const v = single(item, key);
        if (typeof v !== 'string') fail(item.at, `${key}: expected a name`);
        if (key === 'team_left') p.teamLeft = v;
        else p.teamRight = v;
        break;
      }
      case 'play_modes':
        p.playModes = item.slice(1).map((m) => {
          if (typeof m !== 'string') fail(item.at, 'play_modes: expected names');
          return m;
        });
        break;
      case 'pass_mode_score_wait_left': p.passModeScoreWaitLeft = toNumber(single(item, key), item.at, key); break;
      case 'pass_mode_score_wait_right': p.passModeScoreWaitRight = toNumber(single(item, key), item.at, key); break;
      case 'foul':
        if (item.length !== 5) fail(item.at, 'foul: expected (foul index type team unum)');
        p.fouls.push({
          index: toInt(item[1], item.at, key),
          type: toInt(item[2], item.at, key),
          team: toInt(item[3], item.at, key),
          unum: toInt(item[4], item.at, key),
        });
        break;
      default:
        p.parameters[key] = toNumber(single(item, key), item.at, key);
    }
  }
}

// The full state's tree, walked in pre-order into flat arrays.
function readFullTree(graph) {
  const type = [];
  const parent = [];
  const depth = [];
  const load = [];
  const materials = [];
  const scale = [];
  const transparent = [];
  const hasSlt = [];
  const slt = [];
  const visible = [];
  // Explicit stack of [list, next child index, parent node]: no recursion limits.
  const stack = [[graph, 0, -1]];
  while (stack.length) {
    const f = stack[stack.length - 1];
    if (f[1] >= f[0].length) {
      stack.pop();
      continue;
    }
    const nd = f[0][f[1]++];
    const par = f[2];
    if (!Array.isArray(nd) || nd[0] !== 'nd') fail(Array.isArray(nd) ? nd.at : f[0].at, 'scene: expected (nd ...)');
    const index = type.length;
    let k = 1;
    let t = '';
    if (k < nd.length && typeof nd[k] === 'string') t = nd[k++];
    let m = IDENTITY;
    let has = false;
    let ld = null;
    let mats = null;
    let sc = null;
    let vis = 1;
    let tr = false;
    let firstChild = -1;
    for (; k < nd.length; ++k) {
      const v = nd[k];
      if (!Array.isArray(v)) fail(nd.at, 'scene: expected a list inside (nd ...)');
      const key = v[0];
      if (key === 'nd') {
        if (firstChild < 0) firstChild = k;
        continue;
      }
      if (firstChild >= 0) fail(v.at, 'scene: node property after a child node');
      if (key === 'SLT') {
        if (v.length !== 17) fail(v.at, 'SLT: expected 16 numbers');
        m = v.slice(1).map((a) => toNumber(a, v.at, 'SLT'));
        has = true;
      } else if (key === 'load') {
        ld = v.slice(1);
      } else if (key === 'resetMaterials' || key === 'sMat') {
        mats = v.slice(1);
      } else if (key === 'sSc') {
        if (v.length !== 4) fail(v.at, 'sSc: expected 3 numbers');
        sc = [toNumber(v[1], v.at, 'sSc'), toNumber(v[2], v.at, 'sSc'), toNumber(v[3], v.at, 'sSc')];
      } else if (key === 'setVisible') {
        vis = toInt(single(v, key), v.at, key) !== 0 ? 1 : 0;
      } else if (key === 'setTransparent') {
        tr = true;
      }
      // Other properties (light colours) are not needed to follow a game.
    }
    type.push(t);
    parent.push(par);
    depth.push(par < 0 ? 0 : depth[par] + 1);
    load.push(ld);
    materials.push(mats);
    scale.push(sc);
    transparent.push(tr);
    hasSlt.push(has);
    slt.push(m);
    visible.push(vis);
    if (firstChild >= 0) stack.push([nd, firstChild, index]);
  }
  const count = type.length;
  const sltArray = new Float64Array(count * 16);
  for (let i = 0; i < count; ++i) sltArray.set(slt[i], i * 16);
  const scene = Object.freeze({
    count,
    type,
    parent: Int32Array.from(parent),
    depth: Int32Array.from(depth),
    load,
    materials,
    scale,
    transparent,
    hasSlt,
    cache: {}, // derived facts (ball node, robots) filled in by scene_model.js
  });
  return { scene, slt: sltArray, visible: Uint8Array.from(visible) };
}

// Scans an update tree in place starting at text[pos] = '(' of the graph list. Checks its shape against the
// scene and appends the changes to `pending` (applied by the caller only if the whole message is good).
// Returns the index just past the graph list.
function scanUpdateTree(text, pos, scene, pending) {
  const n = text.length;
  const stack = new Int32Array(MAX_DEPTH + 1); // per open list: node index for (nd), -1 graph root, -3 other
  let depth = 0;
  let count = 0;
  let i = pos;
  for (;;) {
    if (i >= n) fail(pos, "update: text ends inside the scene graph (unbalanced '(')");
    const c = text.charCodeAt(i);
    if (c === 40) {
      if (depth === 0) {
        stack[depth++] = -1;
        ++i;
        continue;
      }
      if (depth >= MAX_DEPTH) fail(i, 'nesting too deep');
      let j = i + 1;
      while (j < n && isSpace(text.charCodeAt(j))) ++j;
      let k = j;
      while (k < n) {
        const d = text.charCodeAt(k);
        if (d === 40 || d === 41 || isSpace(d)) break;
        ++k;
      }
      const len = k - j;
      const top = stack[depth - 1];
      if (len === 2 && text.charCodeAt(j) === 110 && text.charCodeAt(j + 1) === 100) {
        // (nd
        if (top === -3) fail(i, 'scene: (nd ...) inside a property');
        if (count >= scene.count) fail(i, 'update: more nodes than the full state');
        if (scene.parent[count] !== top) fail(i, 'update: tree shape differs from the full state');
        stack[depth++] = count++;
        i = k;
      } else if (len === 3 && text.startsWith('SLT', j)) {
        if (top < 0) fail(i, 'SLT outside a node');
        const at = pending.slt.length;
        let p = k;
        for (let e = 0; e < 16; ++e) {
          while (p < n && isSpace(text.charCodeAt(p))) ++p;
          let q = p;
          while (q < n) {
            const d = text.charCodeAt(q);
            if (d === 40 || d === 41 || isSpace(d)) break;
            ++q;
          }
          if (q === p) fail(i, 'SLT: expected 16 numbers');
          const v = Number(text.slice(p, q));
          if (Number.isNaN(v)) fail(p, 'SLT: not a number');
          pending.slt.push(v);
          p = q;
        }
        while (p < n && isSpace(text.charCodeAt(p))) ++p;
        if (text.charCodeAt(p) !== 41) fail(i, 'SLT: expected 16 numbers');
        pending.sltNodes.push(top);
        if (pending.slt.length !== at + 16) fail(i, 'SLT: expected 16 numbers');
        i = p + 1;
      } else if (len === 10 && text.startsWith('setVisible', j)) {
        if (top < 0) fail(i, 'setVisible outside a node');
        const end = text.indexOf(')', k);
        if (end < 0) fail(i, "unbalanced '('");
        const v = toInt(text.slice(k, end).trim(), i, 'setVisible');
        pending.visNodes.push(top);
        pending.vis.push(v !== 0 ? 1 : 0);
        i = end + 1;
      } else {
        stack[depth++] = -3;
        i = k;
      }
    } else if (c === 41) {
      --depth;
      ++i;
      if (depth === 0) break;
    } else {
      ++i; // atoms such as StaticMesh, or white space
    }
  }
  if (count !== scene.count) fail(pos, 'update: fewer nodes than the full state');
  return i;
}

export class MonitorDecoder {
  constructor() {
    this.predicates = emptyPredicates();
    this.scene = null; // frozen structure of the last full state
    this.slt = null; // Float64Array, 16 per node, column-major local matrices
    this.visible = null; // Uint8Array, 1 per node
    this.fullStates = 0;
    this.updates = 0;
    this._pending = { slt: [], sltNodes: [], vis: [], visNodes: [] };
  }

  hasFullState() {
    return this.scene !== null;
  }

  // Decodes one message and applies it; returns 'full' or 'update'. Throws MonitorParseError (with the
  // offset into the message) on malformed text, on an update before any full state, or when an update's
  // tree does not have the shape of the last full state; the state is then left unchanged.
  apply(message) {
    let i = 0;
    const n = message.length;
    while (i < n && isSpace(message.charCodeAt(i))) ++i;
    if (message.charCodeAt(i) !== 40) fail(i, 'monitor message: expected (predicates)(RSG|RDS 0 1)(scene)');
    const predEnd = listEnd(message, i);
    if (predEnd < 0) fail(i, "predicates: unbalanced '('");
    const preds = parseLists(message, i, predEnd)[0];
    let h = predEnd;
    while (h < n && isSpace(message.charCodeAt(h))) ++h;
    const hEnd = h < n && message.charCodeAt(h) === 40 ? listEnd(message, h) : -1;
    if (hEnd < 0) fail(h, 'expected (RSG 0 1) or (RDS 0 1)');
    const header = parseLists(message, h, hEnd)[0];
    if ((header[0] !== 'RSG' && header[0] !== 'RDS') || header.length !== 3) {
      fail(h, 'expected (RSG 0 1) or (RDS 0 1)');
    }
    let g = hEnd;
    while (g < n && isSpace(message.charCodeAt(g))) ++g;
    if (g >= n || message.charCodeAt(g) !== 40) fail(g, 'monitor message: expected the scene graph');

    if (header[0] === 'RSG') {
      const roots = parseLists(message, g, n, MAX_DEPTH);
      if (roots.length !== 1) fail(g, 'monitor message: expected (predicates)(RSG|RDS 0 1)(scene)');
      const p = clonePredicates(this.predicates);
      readPredicates(preds, p, true);
      const tree = readFullTree(roots[0]);
      this.predicates = p;
      this.scene = tree.scene;
      this.slt = tree.slt;
      this.visible = tree.visible;
      ++this.fullStates;
      return 'full';
    }
    if (!this.scene) fail(h, 'update before any full state');
    const p = clonePredicates(this.predicates);
    readPredicates(preds, p, false);
    const pending = this._pending;
    pending.slt.length = 0;
    pending.sltNodes.length = 0;
    pending.vis.length = 0;
    pending.visNodes.length = 0;
    let end = scanUpdateTree(message, g, this.scene, pending);
    while (end < n && isSpace(message.charCodeAt(end))) ++end;
    if (end !== n) fail(end, 'monitor message: text after the scene graph');
    for (let c = 0; c < pending.sltNodes.length; ++c) {
      const base = pending.sltNodes[c] * 16;
      for (let e = 0; e < 16; ++e) this.slt[base + e] = pending.slt[c * 16 + e];
    }
    for (let c = 0; c < pending.visNodes.length; ++c) this.visible[pending.visNodes[c]] = pending.vis[c];
    this.predicates = p;
    ++this.updates;
    return 'update';
  }

  // World matrices of every node (16 per node, column-major): the product of the SLTs down the tree.
  // Pre-order puts every parent before its children, so one pass suffices.
  worldAll(out = new Float64Array(this.scene.count * 16)) {
    const { count, parent } = this.scene;
    const s = this.slt;
    for (let i = 0; i < count; ++i) {
      const p = parent[i];
      const o = i * 16;
      if (p < 0) {
        for (let e = 0; e < 16; ++e) out[o + e] = s[o + e];
      } else {
        multiply(out, p * 16, s, o, out, o);
      }
    }
    return out;
  }

  // World matrix of one node.
  world(node) {
    let m = Float64Array.from(IDENTITY);
    const tmp = new Float64Array(16);
    for (let i = node; i >= 0; i = this.scene.parent[i]) {
      multiply(this.slt, i * 16, m, 0, tmp, 0);
      m.set(tmp);
    }
    return m;
  }

  // Everything an update can change, for seeking.
  snapshot() {
    return {
      predicates: clonePredicates(this.predicates),
      scene: this.scene,
      slt: this.slt && this.slt.slice(),
      visible: this.visible && this.visible.slice(),
      fullStates: this.fullStates,
      updates: this.updates,
    };
  }

  restore(snap) {
    this.predicates = clonePredicates(snap.predicates);
    this.scene = snap.scene;
    this.slt = snap.slt && snap.slt.slice();
    this.visible = snap.visible && snap.visible.slice();
    this.fullStates = snap.fullStates;
    this.updates = snap.updates;
  }
}

// out[oo..] = a[ao..] * b[bo..], 4x4 column-major. out may alias b only if it does not alias a.
function multiply(a, ao, b, bo, out, oo) {
  const a00 = a[ao], a10 = a[ao + 1], a20 = a[ao + 2], a30 = a[ao + 3];
  const a01 = a[ao + 4], a11 = a[ao + 5], a21 = a[ao + 6], a31 = a[ao + 7];
  const a02 = a[ao + 8], a12 = a[ao + 9], a22 = a[ao + 10], a32 = a[ao + 11];
  const a03 = a[ao + 12], a13 = a[ao + 13], a23 = a[ao + 14], a33 = a[ao + 15];
  for (let c = 0; c < 4; ++c) {
    const b0 = b[bo + c * 4], b1 = b[bo + c * 4 + 1], b2 = b[bo + c * 4 + 2], b3 = b[bo + c * 4 + 3];
    out[oo + c * 4] = a00 * b0 + a01 * b1 + a02 * b2 + a03 * b3;
    out[oo + c * 4 + 1] = a10 * b0 + a11 * b1 + a12 * b2 + a13 * b3;
    out[oo + c * 4 + 2] = a20 * b0 + a21 * b1 + a22 * b2 + a23 * b3;
    out[oo + c * 4 + 3] = a30 * b0 + a31 * b1 + a32 * b2 + a33 * b3;
  }
}
