// Talking to kicklab's HTTP server (src/web): GET api/info, GET api/replay (422 + {"error"} for a
// malformed file), GET api/history?from=BYTES (an optimization run), and the live WebSocket ws/live (one
// monitor message per text frame, or a debug drawing "draw {json}"). URLs are relative
// to the page, so the viewer works wherever the server mounts it.

export async function fetchInfo() {
  const r = await fetch(new URL('api/info', location.href));
  if (!r.ok) throw new Error(`GET /api/info: HTTP ${r.status}`);
  const info = await r.json();
  if (!['live', 'replay', 'run'].includes(info.mode)) throw new Error(`GET /api/info: unknown mode ${JSON.stringify(info.mode)}`);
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

// The bytes history.jsonl gained after its first `from` bytes (possibly none), as a Uint8Array; throws an
// Error with the HTTP `status` and the server's message otherwise.
export async function fetchHistory(from) {
  const r = await fetch(new URL(`api/history?from=${from}`, location.href));
  if (!r.ok) {
    let message = `GET /api/history: HTTP ${r.status}`;
    try {
      const body = await r.json();
      if (body && body.error) message = `${message}: ${body.error}`;
    } catch {
      // not JSON: keep the status line
    }
    const e = new Error(message);
    e.status = r.status; // 416: the file was replaced, read again from 0
    throw e;
  }
  return new Uint8Array(await r.arrayBuffer());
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
