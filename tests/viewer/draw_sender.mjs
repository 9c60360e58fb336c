// An agent's debug drawings in RoboViz's binary drawing protocol (UDP datagrams: command type and subtype
// bytes, numbers as 6 ASCII characters, colours as bytes, NUL-terminated names; ../shared/spec/), for the
// end-to-end test of the relay kicklab's server does to the page:
//   node tests/viewer/draw_sender.mjs HOST PORT SECONDS
// Every 100 ms for SECONDS: a red sphere at (-3, 2, 0.3) and a yellow circle in set "e2e.marks", a cyan
// line in "e2e.path", one datagram cut short (the server must drop it and go on), then a swap of "e2e.".
import { createSocket } from 'node:dgram';

const [host, portArg, secondsArg] = process.argv.slice(2);
const port = Number(portArg);
const seconds = Number(secondsArg || 5);
if (!host || !Number.isInteger(port) || port <= 0) {
  process.stderr.write('usage: node tests/viewer/draw_sender.mjs HOST PORT SECONDS\n');
  process.exit(2);
}

// RoboViz writes numbers as exactly six characters ("-3.000", "0.3000").
function num(v) {
  const s = v.toFixed(4).slice(0, 6);
  return Buffer.from(s.padEnd(6, '0'));
}
const bytes = (...b) => Buffer.from(b);
const name = (s) => Buffer.concat([Buffer.from(s), bytes(0)]);

const sphere = (x, y, z, r, rgb, set) => Buffer.concat([bytes(1, 3), num(x), num(y), num(z), num(r), bytes(...rgb), name(set)]);
const circle = (x, y, r, t, rgb, set) => Buffer.concat([bytes(1, 0), num(x), num(y), num(r), num(t), bytes(...rgb), name(set)]);
const line = (a, b, t, rgb, set) => Buffer.concat([bytes(1, 1), ...a.map(num), ...b.map(num), num(t), bytes(...rgb), name(set)]);
const swap = (set) => Buffer.concat([bytes(0, 0), name(set)]);

const socket = createSocket(host.includes(':') ? 'udp6' : 'udp4');
const send = (b) => new Promise((res, rej) => socket.send(b, port, host, (e) => (e ? rej(e) : res())));
const end = Date.now() + seconds * 1000;
let n = 0;
while (Date.now() < end) {
  await send(sphere(-3, 2, 0.3, 0.25, [255, 0, 0], 'e2e.marks'));
  await send(circle(0, 0, 1.5, 2, [255, 255, 0], 'e2e.marks'));
  await send(line([-3, 2, 0.05], [0, 0, 0.05], 2, [0, 255, 255], 'e2e.path'));
  await send(sphere(-3, 2, 0.3, 0.25, [255, 0, 0], 'e2e.marks').subarray(0, 9)); // cut short
  await send(swap('e2e.'));
  n += 1;
  await new Promise((r) => setTimeout(r, 100));
}
socket.close();
process.stdout.write(`${JSON.stringify({ rounds: n })}\n`);
