// Opens the viewer in headless Chromium (playwright-core from viewer/node_modules) and checks what an
// end-to-end test of issue 4 needs, against whatever server answers at URL (kicklab's, or
// fake_server.mjs):
//   node tests/viewer/page_check.mjs URL [--screenshot FILE] [--expect-error] [--chromium PATH]
// - window.kicklab.ready resolves; the HUD texts (#score, #play-mode, #clock, #team-left/right) agree with
//   the decoded state;
// - every robot's torso and the ball are drawn where the stream says: the canvas pixel at the projected
//   world point has the team's colour (blue left, red right; white for the ball, seen from close up);
// - replay: seeking changes the clock shown, step moves one frame, play advances, next goal jumps ahead;
// - live: the frame count grows;
// - --expect-error: the page shows #error (a malformed replay) and ready says ok: false.
// - --expect JSON: what the server says, checked at the end (a replay: after seeking to its last frame):
//   {"score": "1 : 0", "play_mode": "Goal_Left", "team_left": "...", "team_right": "...",
//    "points": [{"x": -3, "y": 0, "z": 0.36, "side": "left"}]} (each key optional; a point must show its
//   team's colour where it is projected).
// Prints one JSON line of results; exit code 1 on any failed check.
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(resolve(here, '..', '..', 'viewer'), 'package.json'));
const { chromium } = require('playwright-core');

const args = process.argv.slice(2);
const url = args[0];
const opt = (name, dflt) => (args.includes(name) ? args[args.indexOf(name) + 1] : dflt);
const screenshot = opt('--screenshot', null);
const expectError = args.includes('--expect-error');
const expected = JSON.parse(opt('--expect', '{}'));
const executablePath = opt('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');

const failures = [];
const results = {};
function check(ok, what) {
  if (!ok) failures.push(what);
}

// Software WebGL: headless Chromium on a machine without a GPU.
const browser = await chromium.launch({ executablePath, args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on('pageerror', (e) => failures.push(`page error: ${e.message}`));
  await page.goto(url);
  const ready = await page.evaluate(() => window.kicklab.ready);
  results.ready = ready;
  const texts = () => page.evaluate(() => Object.fromEntries(['score', 'play-mode', 'clock', 'team-left', 'team-right', 'error'].map((id) => [id, document.getElementById(id).textContent])));
  const visible = (id) => page.evaluate((i) => !document.getElementById(i).hidden && getComputedStyle(document.getElementById(i)).display !== 'none', id);
  if (expectError) {
    check(ready.ok === false, 'ready should report the error');
    check(await visible('error'), '#error should be shown');
    results.error = (await texts()).error;
    check(results.error.length > 0, '#error should say what is wrong');
  } else {
    check(ready.ok === true, `ready: ${JSON.stringify(ready)}`);
    check(!(await visible('error')), `#error shown: ${(await texts()).error}`);
    let s = await page.evaluate(() => window.kicklab.state());
    // Seek somewhere with the teams on the field (a replay), or wait for a few live messages.
    if (s.mode === 'replay') s = await page.evaluate(() => window.kicklab.seek(Math.min(5, window.kicklab.state().frameCount * 0.04 / 2)));
    else await page.waitForTimeout(500);
    s = await page.evaluate(() => window.kicklab.render());
    const t = await texts();
    results.state = { mode: s.mode, frame: s.frame, frameCount: s.frameCount, time: s.time, playMode: s.playMode, robots: s.robots.length, texts: t };
    check(t.score === `${s.scoreLeft} : ${s.scoreRight}`, `#score "${t.score}" vs state ${s.scoreLeft}:${s.scoreRight}`);
    check(t['play-mode'] === s.playMode, `#play-mode "${t['play-mode']}" vs state ${s.playMode}`);
    check(t.clock === s.clock, '#clock');
    if (s.teamLeft) check(t['team-left'] === s.teamLeft, '#team-left');
    if (s.teamRight) check(t['team-right'] === s.teamRight, '#team-right');

    // Robots: the pixel at each torso is the team's colour.
    const robots = await page.evaluate(() => window.kicklab.state().robots.map((r) => {
      const p = window.kicklab.worldToScreen(...r.position);
      return { side: r.side, unum: r.unum, p, rgba: window.kicklab.pixel(p.x, p.y) };
    }));
    const coloured = robots.filter((r) => r.p.inView && r.side !== 'none').map((r) => {
      const [red, , blue] = r.rgba;
      return { ...r, ok: r.side === 'left' ? blue > red + 20 : red > blue + 20 };
    });
    results.robotsChecked = coloured.length;
    results.robotsColoured = coloured.filter((r) => r.ok).length;
    check(coloured.length > 0, 'no robot in view');
    // A torso may hide behind another robot from this camera; all but one in ten must show.
    check(results.robotsColoured >= Math.ceil(coloured.length * 0.9), `robot pixels: ${JSON.stringify(coloured.filter((r) => !r.ok))}`);

    // The ball, from the follow-ball camera: white at its centre.
    const ball = await page.evaluate(() => {
      window.kicklab.setCamera('ball');
      const st = window.kicklab.render();
      if (!st.ball) return null;
      const p = window.kicklab.worldToScreen(...st.ball);
      return { p, rgba: window.kicklab.pixel(p.x, p.y) };
    });
    results.ball = ball;
    check(ball && ball.rgba.slice(0, 3).every((c) => c > 150), `ball pixel ${JSON.stringify(ball)}`);
    await page.evaluate(() => window.kicklab.setCamera('orbit'));

    if (s.mode === 'replay') {
      const before = (await texts()).clock;
      const end = await page.evaluate(() => window.kicklab.seek(1e9));
      const after = (await texts()).clock;
      results.seek = { before, after, endFrame: end.frame };
      check(before !== after && end.frame === end.frameCount - 1, `seeking did not change the clock (${before} -> ${after})`);
      await page.evaluate(() => window.kicklab.seek(0));
      await page.click('#step');
      const stepped = await page.evaluate(() => window.kicklab.state().frame);
      check(stepped === 1, `step: frame ${stepped}, expected 1`);
      await page.selectOption('#speed', '4');
      await page.click('#play');
      await page.waitForTimeout(1000);
      await page.click('#play');
      const played = await page.evaluate(() => window.kicklab.state().frame);
      results.playedFrames = played - stepped;
      check(played > stepped + 5, `play at 4x for 1 s moved ${played - stepped} frames`);
      if (!(await page.isDisabled('#next-goal'))) {
        await page.evaluate(() => window.kicklab.seek(0));
        await page.click('#next-goal');
        const g = await page.evaluate(() => window.kicklab.state());
        results.nextGoal = { frame: g.frame, time: g.time };
        check(g.frame > 0, 'next goal did not move');
      }
    } else {
      const n0 = await page.evaluate(() => window.kicklab.frameCount());
      await page.waitForTimeout(1000);
      const n1 = await page.evaluate(() => window.kicklab.frameCount());
      results.liveMessagesPerSecond = n1 - n0;
      check(n1 > n0, 'the live stream did not advance');
    }
  }
  if (!expectError && Object.keys(expected).length > 0) {
    const end = await page.evaluate(() => (window.kicklab.state().mode === 'replay' ? window.kicklab.seek(1e9) : window.kicklab.render()));
    const t = await texts();
    results.expected = { expected, texts: t, frame: end.frame };
    if (expected.score !== undefined) check(t.score === expected.score, `#score "${t.score}", server says "${expected.score}"`);
    if (expected.play_mode !== undefined) check(t['play-mode'] === expected.play_mode, `#play-mode "${t['play-mode']}", server says "${expected.play_mode}"`);
    if (expected.team_left !== undefined) check(t['team-left'] === expected.team_left, `#team-left "${t['team-left']}", server says "${expected.team_left}"`);
    if (expected.team_right !== undefined) check(t['team-right'] === expected.team_right, `#team-right "${t['team-right']}", server says "${expected.team_right}"`);
    for (const pt of expected.points || []) {
      const px = await page.evaluate(([x, y, z]) => {
        window.kicklab.render();
        const p = window.kicklab.worldToScreen(x, y, z);
        return { p, rgba: window.kicklab.pixel(p.x, p.y) };
      }, [pt.x, pt.y, pt.z]);
      const [red, , blue] = px.rgba;
      const ok = px.p.inView && (pt.side === 'left' ? blue > red + 20 : red > blue + 20);
      check(ok, `server point ${JSON.stringify(pt)} drawn as ${JSON.stringify(px)}`);
    }
  }
  if (screenshot) await page.screenshot({ path: screenshot });
} finally {
  await browser.close();
}
results.failures = failures;
console.log(JSON.stringify(results));
process.exit(failures.length ? 1 : 0);
