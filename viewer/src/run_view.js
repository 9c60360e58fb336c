// An optimization run (no 3D field): fitness over evaluations with the best so far, and a scatter of any
// two parameters (#param-x, #param-y) coloured by outcome (or by fitness when the run gives none), drawn
// on 2D canvases (#run-fitness, #run-scatter). It polls api/history every second and redraws while the
// run goes on.
import { fetchHistory } from './data_source.js';
import { HistoryFollower } from './run_history.js';

const byId = (id) => document.getElementById(id);
const PAD = { left: 58, right: 14, top: 26, bottom: 34 };
const OUTCOME_COLOURS = ['#4caf50', '#ffb300', '#e53935', '#42a5f5', '#ab47bc', '#26c6da', '#8d6e63', '#bdbdbd'];
// Known labels of the evolution loop get fixed colours, so BEST is always green.
const LABEL_COLOURS = { BEST: '#4caf50', EQUAL: '#ffb300', WORST: '#e53935' };

function range(values) {
  let lo = Math.min(...values);
  let hi = Math.max(...values);
  if (!Number.isFinite(lo)) return [0, 1];
  if (lo === hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  const m = (hi - lo) * 0.05;
  return [lo - m, hi + m];
}

const fmt = (v) => (Math.abs(v) >= 1000 || (Math.abs(v) < 0.01 && v !== 0) ? v.toExponential(1) : String(Number(v.toPrecision(3))));

// Sizes the canvas to its CSS box at the device pixel ratio; returns the 2D context in CSS pixels.
function prepare(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
  }
  const g = canvas.getContext('2d');
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.fillStyle = '#101810';
  g.fillRect(0, 0, w, h);
  return { g, w, h };
}

// Axes with ticks; returns the data -> CSS pixel maps.
function axes(g, w, h, xr, yr, xlabel, ylabel, title) {
  const sx = (x) => PAD.left + ((x - xr[0]) / (xr[1] - xr[0])) * (w - PAD.left - PAD.right);
  const sy = (y) => h - PAD.bottom - ((y - yr[0]) / (yr[1] - yr[0])) * (h - PAD.top - PAD.bottom);
  g.strokeStyle = '#6a7f6a';
  g.fillStyle = '#d0d8d0';
  g.lineWidth = 1;
  g.font = '11px system-ui, sans-serif';
  g.strokeRect(PAD.left, PAD.top, w - PAD.left - PAD.right, h - PAD.top - PAD.bottom);
  for (let i = 0; i <= 4; i += 1) {
    const x = xr[0] + ((xr[1] - xr[0]) * i) / 4;
    const y = yr[0] + ((yr[1] - yr[0]) * i) / 4;
    g.textAlign = 'center';
    g.fillText(fmt(x), sx(x), h - PAD.bottom + 14);
    g.textAlign = 'right';
    g.fillText(fmt(y), PAD.left - 4, sy(y) + 4);
  }
  g.textAlign = 'center';
  g.fillText(xlabel, (PAD.left + w - PAD.right) / 2, h - 6);
  g.save();
  g.translate(12, (PAD.top + h - PAD.bottom) / 2);
  g.rotate(-Math.PI / 2);
  g.fillText(ylabel, 0, 0);
  g.restore();
  g.font = '13px system-ui, sans-serif';
  g.textAlign = 'left';
  g.fillText(title, PAD.left, 16);
  return { sx, sy };
}

export class RunView {
  constructor(info) {
    this.info = info;
    this.minimize = info.minimize === true;
    this.follower = new HistoryFollower(fetchHistory);
    this.polls = 0;
    this.pollError = null;
    this.el = {
      view: byId('run-view'),
      fitness: byId('run-fitness'),
      scatter: byId('run-scatter'),
      px: byId('param-x'),
      py: byId('param-y'),
      status: byId('run-status'),
      errors: byId('run-errors'),
    };
    this.el.view.hidden = false;
    this.el.px.addEventListener('change', () => this.draw());
    this.el.py.addEventListener('change', () => this.draw());
    window.addEventListener('resize', () => this.draw());
    this.listedParams = '';
  }

  // One poll: reads what history.jsonl gained since the last one. Resolves once done (errors are shown,
  // not thrown: the next poll tries again).
  async poll() {
    try {
      await this.follower.poll();
      this.pollError = null;
    } catch (e) {
      this.pollError = e.message;
    }
    this.polls += 1;
    this.draw();
  }

  // Polls every periodMs while the page is open.
  start(periodMs = 1000) {
    const tick = async () => {
      await this.poll();
      setTimeout(tick, periodMs);
    };
    return tick();
  }

  get reader() {
    return this.follower.reader; // a new one when the file was replaced
  }

  updateSelects() {
    const names = this.reader.paramNames;
    const key = names.join('\n');
    if (key === this.listedParams) return;
    this.listedParams = key;
    for (const [select, dflt] of [[this.el.px, 0], [this.el.py, 1]]) {
      const keep = select.value;
      select.replaceChildren(...names.map((n) => new Option(n, n)));
      if (names.includes(keep)) select.value = keep;
      else if (names.length) select.value = names[Math.min(dflt, names.length - 1)];
    }
  }

  colourOf(r, fr) {
    const outcomes = this.reader.outcomes;
    if (outcomes.length) {
      if (r.outcome === null) return '#9e9e9e';
      return LABEL_COLOURS[r.outcome] || OUTCOME_COLOURS[outcomes.indexOf(r.outcome) % OUTCOME_COLOURS.length];
    }
    // No outcomes: fitness from blue (worst) to yellow (best).
    let t = (r.fitness - fr[0]) / (fr[1] - fr[0]);
    if (this.minimize) t = 1 - t;
    return `hsl(${Math.round(230 - 180 * Math.min(1, Math.max(0, t)))}, 85%, 55%)`;
  }

  draw() {
    this.updateSelects();
    const rs = this.reader.records;
    const best = this.reader.bestSoFar(this.minimize);
    const last = best.length ? best[best.length - 1] : null;
    this.el.status.textContent = `run ${this.info.name || ''}: ${rs.length} evaluations` +
      (last === null ? '' : `, best ${fmt(last)} (${this.minimize ? 'minimized' : 'maximized'})`) +
      (this.pollError ? `; reading the history failed: ${this.pollError}` : '');
    const errs = this.reader.errors;
    this.el.errors.hidden = errs.length === 0;
    this.el.errors.textContent = errs.length ? `${errs.length} line(s) skipped: ${errs.slice(-3).join('; ')}` : '';

    const fr = range(rs.map((r) => r.fitness));
    {
      const { g, w, h } = prepare(this.el.fitness);
      const { sx, sy } = axes(g, w, h, range(rs.map((r) => r.eval)), fr, 'evaluation', 'fitness', 'fitness over evaluations (line: best so far)');
      g.fillStyle = '#8fb8ff';
      for (const r of rs) g.fillRect(sx(r.eval) - 2, sy(r.fitness) - 2, 4, 4);
      if (rs.length) {
        g.strokeStyle = '#4caf50';
        g.lineWidth = 2;
        g.beginPath();
        rs.forEach((r, i) => {
          if (i === 0) g.moveTo(sx(r.eval), sy(best[i]));
          else {
            g.lineTo(sx(r.eval), sy(best[i - 1]));
            g.lineTo(sx(r.eval), sy(best[i]));
          }
        });
        g.stroke();
      }
    }
    {
      const px = this.el.px.value;
      const py = this.el.py.value;
      const pts = rs.filter((r) => typeof r.params[px] === 'number' && typeof r.params[py] === 'number');
      const { g, w, h } = prepare(this.el.scatter);
      const title = this.reader.outcomes.length ? `colour: ${this.reader.outcomes.join(', ')}` : 'colour: fitness (blue worst, yellow best)';
      const { sx, sy } = axes(g, w, h, range(pts.map((r) => r.params[px])), range(pts.map((r) => r.params[py])), px || '-', py || '-', title);
      for (const r of pts) {
        g.fillStyle = this.colourOf(r, fr);
        g.beginPath();
        g.arc(sx(r.params[px]), sy(r.params[py]), 3.5, 0, 2 * Math.PI);
        g.fill();
      }
    }
  }

  summary() {
    const best = this.reader.bestSoFar(this.minimize);
    return {
      evaluations: this.reader.records.length,
      best: best.length ? best[best.length - 1] : null,
      params: [...this.reader.paramNames],
      outcomes: [...this.reader.outcomes],
      errors: [...this.reader.errors],
      offset: this.follower.offset,
      restarts: this.follower.restarts,
      polls: this.polls,
      pollError: this.pollError,
    };
  }
}
