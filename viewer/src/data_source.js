// Talking to kicklab's HTTP server (src/web): GET api/info, GET api/replay (422 + {"error"} for a
// malformed file), and the live WebSocket ws/live (one monitor message per text frame). URLs are relative
// to the page, so the viewer works wherever the server mounts it.

export async function fetchInfo() {
  const r = await fetch(new URL('api/info', location.href));
  if (!r.ok) throw new Error(`GET /api/info: HTTP ${r.status}`);
  const info = await r.json();
  if (info.mode !== 'live' && info.mode !== 'replay') throw new Error(`GET /api/info: unknown mode ${JSON.stringify(info.mode)}`);
  return info;
}

// The replay text; throws an Error carrying the server's message when it refused the file.
export async function fetchReplay() {
  const r = await fetch(new URL('api/replay', location.href));
  if (!r.ok) {
    let message = `GET /api/replay: HTTP ${r.status}`;
    try {
      const body = await r.json();
      if (body && body.error) message = body.error;
    } catch {
      // not JSON: keep the status line
    }
    throw new Error(message);
  }
  return r.text();
}

// Opens the live stream and keeps it open: reconnects every `retryMs` after a close. onMessage(text) per
// monitor message; onStatus(connected: bool).
export function openLive(onMessage, onStatus, retryMs = 2000) {
  const url = new URL('ws/live', location.href);
  url.protocol = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const connect = () => {
    const ws = new WebSocket(url);
    ws.onopen = () => onStatus(true);
    ws.onmessage = (e) => {
      if (typeof e.data === 'string') onMessage(e.data);
    };
    ws.onclose = () => {
      onStatus(false);
      setTimeout(connect, retryMs);
    };
  };
  connect();
}
