// RoboViz debug drawings as named sets (no three.js here, so node tests it). Semantics of RoboViz's drawing
// protocol: every shape goes into its set's back buffer; a swap with name prefix P shows the back buffer
// of every set whose name starts with P (replacing what it showed) and starts a new, empty back buffer.
// The server relays the drawings as WebSocket text frames "draw {json}" (see README.md).

export const SHAPES = ['circle', 'line', 'point', 'sphere', 'polygon', 'annotation'];
// An agent that never swaps must not grow the page without bound: past this many shapes a back buffer
// drops its oldest ones (RoboViz itself has no limit; a page has less memory).
export const MAX_SHAPES_PER_SET = 20000;

const num = (v) => typeof v === 'number' && Number.isFinite(v);
const vec3 = (v) => Array.isArray(v) && v.length === 3 && v.every(num);

// Checks one shape's geometry fields; returns an error text, or null when it is well formed.
function shapeError(c) {
  const need = (ok, what) => (ok ? null : `${c.op}: ${what}`);
  if (c.color !== undefined && !(Array.isArray(c.color) && (c.color.length === 3 || c.color.length === 4) && c.color.every(num))) {
    return `${c.op}: color must be [r, g, b, a] in 0..1`;
  }
  switch (c.op) {
    case 'circle':
      return need(num(c.x) && num(c.y) && num(c.radius), 'needs numbers x, y, radius');
    case 'line':
      return need(vec3(c.a) && vec3(c.b), 'needs a: [x, y, z] and b: [x, y, z]');
    case 'point':
      return need(vec3(c.p), 'needs p: [x, y, z]');
    case 'sphere':
      return need(vec3(c.p) && num(c.radius), 'needs p: [x, y, z] and radius');
    case 'polygon':
      return need(Array.isArray(c.points) && c.points.length >= 3 && c.points.every(vec3), 'needs points: at least three [x, y, z]');
    case 'annotation':
      return need(vec3(c.p) && typeof c.text === 'string', 'needs p: [x, y, z] and text');
    default:
      return null;
  }
}

// One WebSocket frame "draw {json}" -> the command object; throws an Error saying what is wrong.
export function parseDrawFrame(text) {
  if (!text.startsWith('draw ')) throw new Error('not a drawing frame (no "draw " prefix)');
  let c;
  try {
    c = JSON.parse(text.slice(5));
  } catch (e) {
    throw new Error(`drawing frame is not JSON: ${e.message}`);
  }
  if (c === null || typeof c !== 'object' || Array.isArray(c)) throw new Error('drawing frame is not a JSON object');
  if (typeof c.set !== 'string') throw new Error(`drawing ${JSON.stringify(c.op)}: no set name`);
  if (c.op !== 'swap' && !SHAPES.includes(c.op)) throw new Error(`unknown drawing op ${JSON.stringify(c.op)}`);
  const err = shapeError(c);
  if (err) throw new Error(`drawing in set "${c.set}": ${err}`);
  return c;
}

export class DrawSets {
  constructor() {
    this.sets = new Map(); // name -> {front: [shape], back: [shape], enabled, version}
    this.version = 0; // grows whenever what is shown (front buffers, enabled flags, the list) changes
  }

  entry(name) {
    let s = this.sets.get(name);
    if (!s) {
      s = { front: [], back: [], enabled: true, version: 0 };
      this.sets.set(name, s);
      this.version += 1; // a new name in the panel
    }
    return s;
  }

  // Applies one parsed command (parseDrawFrame's result).
  apply(c) {
    if (c.op === 'swap') {
      for (const [name, s] of this.sets) {
        if (!name.startsWith(c.set)) continue;
        s.front = s.back;
        s.back = [];
        s.version += 1;
        this.version += 1;
      }
      return;
    }
    const s = this.entry(c.set);
    s.back.push(c);
    if (s.back.length > MAX_SHAPES_PER_SET) s.back.splice(0, s.back.length - MAX_SHAPES_PER_SET);
  }

  // Parses and applies a "draw ..." frame; throws like parseDrawFrame.
  applyFrame(text) {
    this.apply(parseDrawFrame(text));
  }

  names() {
    return [...this.sets.keys()].sort();
  }

  isEnabled(name) {
    const s = this.sets.get(name);
    return Boolean(s && s.enabled);
  }

  setEnabled(name, enabled) {
    const s = this.sets.get(name);
    if (!s || s.enabled === enabled) return;
    s.enabled = enabled;
    this.version += 1;
  }

  // The shapes a set shows now (its front buffer), whether or not it is enabled.
  shown(name) {
    const s = this.sets.get(name);
    return s ? s.front : [];
  }

  // [{name, shapes, version}] of the enabled sets, sorted by name: what the page draws.
  visible() {
    return this.names()
      .filter((n) => this.sets.get(n).enabled)
      .map((n) => ({ name: n, shapes: this.sets.get(n).front, version: this.sets.get(n).version }));
  }

  clear() {
    this.sets.clear();
    this.version += 1;
  }
}
