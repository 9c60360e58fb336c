// Replay controls: play/pause, step, seek slider (game seconds), next goal, speed. Playback advances by
// frames (one monitor message = 0.04 s of game time at 1x), not by the time field, because game time
// stands still in some play modes (BeforeKickOff) while the robots still move.
const FRAME_SECONDS = 0.04;

function byId(id) {
  return document.getElementById(id);
}

export class ReplayControls {
  // timeline: a ReplayTimeline; onFrame(): redraw after the timeline moved.
  constructor(timeline, onFrame) {
    this.timeline = timeline;
    this.onFrame = onFrame;
    this.playing = false;
    this.speed = 1;
    this.carry = 0; // fractional frames not played yet
    this.el = { bar: byId('replay-bar'), play: byId('play'), step: byId('step'), seek: byId('seek'),
      nextGoal: byId('next-goal'), speed: byId('speed'), info: byId('frame-info') };
    this.el.bar.hidden = false;
    this.el.seek.max = String(timeline.duration);
    this.el.play.addEventListener('click', () => this.setPlaying(!this.playing));
    this.el.step.addEventListener('click', () => {
      this.setPlaying(false);
      this.goto(this.timeline.frame + 1);
    });
    this.el.seek.addEventListener('input', () => this.seek(Number(this.el.seek.value)));
    this.el.nextGoal.addEventListener('click', () => {
      const f = this.timeline.nextGoalFrame(this.timeline.frame);
      if (f !== null) this.goto(f);
    });
    this.el.nextGoal.disabled = timeline.goals.length === 0;
    this.el.nextGoal.title = `${timeline.goals.length} goal(s) in this replay`;
    this.el.speed.addEventListener('change', () => {
      this.speed = Number(this.el.speed.value);
    });
    window.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
      if (e.code === 'Space') {
        this.setPlaying(!this.playing);
        e.preventDefault();
      } else if (e.code === 'ArrowRight') {
        this.setPlaying(false);
        this.goto(this.timeline.frame + 1);
      } else if (e.code === 'ArrowLeft') {
        this.setPlaying(false);
        this.goto(this.timeline.frame - 1);
      }
    });
    this.showPosition();
  }

  setPlaying(on) {
    if (on && this.timeline.frame >= this.timeline.frameCount - 1) this.goto(0);
    this.playing = on;
    this.carry = 0;
    this.el.play.textContent = on ? 'Pause' : 'Play';
  }

  goto(frame) {
    this.timeline.goto(frame);
    this.showPosition();
    this.onFrame();
  }

  // Seek to game time t (seconds): the first frame at or after it.
  seek(t) {
    this.goto(this.timeline.frameAtTime(t));
  }

  showPosition() {
    const tl = this.timeline;
    if (document.activeElement !== this.el.seek) this.el.seek.value = String(tl.time[tl.frame]);
    this.el.info.textContent = `frame ${tl.frame + 1} / ${tl.frameCount}`;
  }

  // Called once per animation frame with the wall time since the last call.
  tick(dtSeconds) {
    if (!this.playing) return;
    this.carry += (Math.min(dtSeconds, 0.25) * this.speed) / FRAME_SECONDS;
    const whole = Math.floor(this.carry);
    if (whole < 1) return;
    this.carry -= whole;
    const last = this.timeline.frameCount - 1;
    const next = Math.min(last, this.timeline.frame + whole);
    this.goto(next);
    if (next >= last) this.setPlaying(false);
  }
}
