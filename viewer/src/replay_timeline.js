// A replay opened for viewing: every line decoded once up front (to know each frame's time and score and
// to catch a malformed line before anything is shown), with a decoder snapshot every `snapshotEvery`
// frames so that seeking restores the nearest earlier snapshot and replays at most that many lines.
// Pure JS, no DOM.

import { MonitorDecoder } from './monitor_decoder.js';

export class ReplayError extends Error {
  constructor(line, reason) {
    super(`line ${line}: ${reason}`);
    this.line = line;
    this.reason = reason;
  }
}

export class ReplayTimeline {
  // text: the replay, one monitor message per line.
  constructor(text, { snapshotEvery = 50 } = {}) {
    this.lines = text.split('\n');
    if (this.lines.length && this.lines[this.lines.length - 1].trim() === '') this.lines.pop();
    if (this.lines.length === 0) throw new ReplayError(1, 'the replay is empty');
    const n = this.lines.length;
    this.snapshotEvery = snapshotEvery;
    this.time = new Float64Array(n);
    this.sortedTime = new Float64Array(n); // running maximum: a monotone key for seeking by time
    this.scoreLeft = new Int32Array(n);
    this.scoreRight = new Int32Array(n);
    this.snapshots = [];
    this.goals = []; // frames where a score went up
    const d = new MonitorDecoder();
    for (let i = 0; i < n; ++i) {
      try {
        d.apply(this.lines[i]);
      } catch (e) {
        throw new ReplayError(i + 1, e.message);
      }
      const p = d.predicates;
      this.time[i] = p.time;
      this.sortedTime[i] = i > 0 ? Math.max(this.sortedTime[i - 1], p.time) : p.time;
      this.scoreLeft[i] = p.scoreLeft;
      this.scoreRight[i] = p.scoreRight;
      if (i > 0 && p.scoreLeft + p.scoreRight > this.scoreLeft[i - 1] + this.scoreRight[i - 1]) this.goals.push(i);
      if (i % snapshotEvery === 0) this.snapshots.push(d.snapshot());
    }
    this.decoder = new MonitorDecoder();
    this.frame = -1;
    this.goto(0);
  }

  get frameCount() {
    return this.lines.length;
  }

  get duration() {
    return this.sortedTime[this.lines.length - 1];
  }

  // Moves the decoder to frame f (clamped): forward by applying lines when that is shorter than going
  // through a snapshot, otherwise from the nearest snapshot at or before f.
  goto(f) {
    f = Math.max(0, Math.min(this.lines.length - 1, Math.round(f)));
    const s = Math.floor(f / this.snapshotEvery);
    if (f < this.frame || this.frame < 0 || f - this.frame > f - s * this.snapshotEvery) {
      this.decoder.restore(this.snapshots[s]);
      this.frame = s * this.snapshotEvery;
    }
    while (this.frame < f) this.decoder.apply(this.lines[++this.frame]);
    return this.frame;
  }

  // The first frame whose time is at least t (the last frame if none).
  frameAtTime(t) {
    const a = this.sortedTime;
    let lo = 0;
    let hi = a.length - 1;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (a[mid] < t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  // Where "next goal" jumps from frame `from`: `leadFrames` before the next score change, so the shot is
  // seen, or the score change itself when that lead is already behind; null when no goal is ahead.
  nextGoalFrame(from, leadFrames = 75) {
    for (const g of this.goals) {
      if (g - leadFrames > from) return g - leadFrames;
      if (g > from) return g;
    }
    return null;
  }
}
