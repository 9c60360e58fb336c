// The text overlay: team names, score, clock (mm:ss of game time), half and play mode, status line and the
// error box. Written only when a value changed, so it costs nothing per frame.
function byId(id) {
  return document.getElementById(id);
}

export function formatClock(seconds) {
  const s = Math.max(0, Math.floor(seconds + 1e-6));
  return `${String(Math.floor(s / 60)).padStart(2, '0')}:${String(s % 60).padStart(2, '0')}`;
}

export class Hud {
  constructor() {
    this.el = {
      teamLeft: byId('team-left'),
      teamRight: byId('team-right'),
      score: byId('score'),
      clock: byId('clock'),
      half: byId('half'),
      playMode: byId('play-mode'),
      status: byId('status'),
      error: byId('error'),
    };
    this.shown = {};
  }

  set(key, text) {
    if (this.shown[key] === text) return;
    this.shown[key] = text;
    this.el[key].textContent = text;
  }

  update(state) {
    this.set('teamLeft', state.teamLeft || 'Left');
    this.set('teamRight', state.teamRight || 'Right');
    this.set('score', `${state.scoreLeft} : ${state.scoreRight}`);
    this.set('clock', formatClock(state.time));
    this.set('half', state.half === 1 ? '1st half' : state.half === 2 ? '2nd half' : `half ${state.half}`);
    this.set('playMode', state.playMode || '-');
  }

  status(text) {
    this.set('status', text);
  }

  // A problem the user must see (a malformed replay, a lost connection): shown in #error until cleared.
  error(text) {
    this.el.error.textContent = text;
    this.el.error.hidden = !text;
  }
}
