// A stand-in for kicklab's HTTP server (src/web), to look at the viewer without it:
//   node tests/viewer/fake_server.mjs PORT DIST REPLAY.txt [--live [--draw]] [--malformed]
//   node tests/viewer/fake_server.mjs PORT DIST HISTORY.jsonl --run
// serves the built page from DIST, GET /api/info, GET /api/replay (REPLAY's text; with --malformed a 422
// as the real server sends for a bad file) and, with --live, streams REPLAY's lines at 25 Hz over the
// WebSocket /ws/live (the first line must be a full state); --draw adds RoboViz drawings every 10 frames
// (drawingFrames() below: set "fake.marks" with a red sphere at (-3, 2, 0.3), and one malformed frame).
// --run: an optimization run; GET /api/history?from=BYTES answers the file's bytes after BYTES, read at
// each request, so a test may append to the file while the page polls.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { basename, extname, join, normalize } from 'node:path';

const [port, dist, replay] = process.argv.slice(2);
const live = process.argv.includes('--live');
const malformed = process.argv.includes('--malformed');
const draw = process.argv.includes('--draw');
const run = process.argv.includes('--run');
const text = run ? '' : readFileSync(replay, 'utf8');

// The drawings --draw sends, in the contract's JSON (viewer/README.md).
function drawingFrames(k) {
  const f = (o) => `draw ${JSON.stringify(o)}`;
  return [
    f({ op: 'sphere', set: 'fake.marks', p: [-3, 2, 0.3], radius: 0.25, color: [1, 0, 0, 1] }),
    f({ op: 'circle', set: 'fake.marks', x: 0, y: 0, radius: 1 + (k % 5) * 0.2, thickness: 2, color: [1, 1, 0, 1] }),
    f({ op: 'line', set: 'fake.path', a: [-3, 2, 0.05], b: [0, 0, 0.05], thickness: 2, color: [0, 1, 1, 1] }),
    f({ op: 'annotation', set: 'fake.path', p: [0, 0, 0.5], text: `frame ${k}`, color: [1, 1, 1, 1] }),
    'draw {"op": "sphere", "set": "fake.bad"',
    f({ op: 'swap', set: 'fake.' }),
  ];
}
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css' };

const server = createServer((req, res) => {
  const path = new URL(req.url, 'http://x').pathname;
  const json = (code, v) => res.writeHead(code, { 'content-type': 'application/json' }).end(JSON.stringify(v));
  if (path === '/api/info') return json(200, { mode: run ? 'run' : live ? 'live' : 'replay', name: basename(replay) });
  if (path === '/api/history' && run) {
    const from = Number(new URL(req.url, 'http://x').searchParams.get('from') || 0);
    return res.writeHead(200, { 'content-type': 'application/octet-stream' }).end(readFileSync(replay).subarray(from));
  }
  if (path === '/api/replay') {
    if (malformed) return json(422, { error: `${basename(replay)}:3: truncated message` });
    return res.writeHead(200, { 'content-type': 'text/plain' }).end(text);
  }
  const file = join(dist, normalize(path === '/' ? '/index.html' : path));
  let body;
  try {
    body = readFileSync(file);
  } catch {
    return res.writeHead(404).end();
  }
  res.writeHead(200, { 'content-type': types[extname(file)] || 'application/octet-stream' }).end(body);
});

// RFC 6455, server side, text frames only (unmasked, as a server sends them).
function frame(s) {
  const body = Buffer.from(s);
  const n = body.length;
  const head = n < 126 ? Buffer.from([0x81, n]) : n < 65536 ? Buffer.from([0x81, 126, n >> 8, n & 255]) : Buffer.alloc(10);
  if (n >= 65536) {
    head[0] = 0x81;
    head[1] = 127;
    head.writeBigUInt64BE(BigInt(n), 2);
  }
  return Buffer.concat([head, body]);
}

server.on('upgrade', (req, socket) => {
  const accept = createHash('sha1').update(req.headers['sec-websocket-key'] + '258EAFA5-E914-47DA-95CA-C5AB0DC85B11').digest('base64');
  socket.write(`HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Accept: ${accept}\r\n\r\n`);
  const lines = text.split('\n').filter((l) => l.length);
  let i = 0;
  const timer = setInterval(() => {
    if (i >= lines.length) return;
    socket.write(frame(lines[i++]));
    if (draw && i % 10 === 1) for (const d of drawingFrames(i)) socket.write(frame(d));
  }, 40);
  socket.on('close', () => clearInterval(timer));
  socket.on('error', () => clearInterval(timer));
});

server.listen(Number(port), '127.0.0.1', () => console.log(`http://127.0.0.1:${port}/`));
