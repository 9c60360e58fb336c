// Opens the viewer in headless Chromium (playwright-core from viewer/node_modules) and checks the parts
// of issue 4 beyond the field: debug drawings on a live page, and an optimization run's page.
//   node tests/viewer/draw_run_check.mjs URL --drawings SPEC [--chromium PATH] [--screenshot FILE]
//     SPEC: {"set": "fake.marks", "point": [-3, 2, 0.3], "malformed": true}: the set appears in #draw-sets
//     with shapes shown, the pixel at the projected point is red (a red sphere is drawn there), unticking
//     the set's checkbox removes the red, ticking it brings it back; "malformed": the page counted a bad
//     drawing frame and went on.
//   node tests/viewer/draw_run_check.mjs URL --run HISTORY.jsonl [--append LINES_FILE] [--chromium PATH]
//     the page shows as many evaluations as HISTORY has well-formed lines, names the malformed ones, lists
//     the parameters in #param-x / #param-y, draws points on #run-fitness and #run-scatter; with --append,
//     LINES_FILE's lines are appended to HISTORY while the page is open and must show up within 3 s.
// Prints one JSON line of results; exit code 1 on any failed check.
import { appendFileSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { HistoryReader } from '../../viewer/src/run_history.js';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(resolve(here, '..', '..', 'viewer'), 'package.json'));
const { chromium } = require('playwright-core');

const args = process.argv.slice(2);
const url = args[0];
const opt = (name, dflt) => (args.includes(name) ? args[args.indexOf(name) + 1] : dflt);
const executablePath = opt('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
const drawings = opt('--drawings', null) && JSON.parse(opt('--drawings'));
const history = opt('--run', null);
const append = opt('--append', null);
const screenshot = opt('--screenshot', null);

const failures = [];
const results = {};
const check = (ok, what) => ok || failures.push(what);
const isRed = ([r, g, b]) => r > 150 && g < 90 && b < 90;

async function waitFor(page, fn, arg, ms) {
  const end = Date.now() + ms;
  for (;;) {
    const v = await page.evaluate(fn, arg);
    if (v || Date.now() > end) return v;
    await page.waitForTimeout(100);
  }
}

const browser = await chromium.launch({ executablePath, args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on('pageerror', (e) => failures.push(`page error: ${e.message}`));
  await page.goto(url);
  results.ready = await page.evaluate(() => window.kicklab.ready);
  check(results.ready.ok === true, `ready: ${JSON.stringify(results.ready)}`);

  if (drawings) {
    const shown = await waitFor(page, (set) => window.kicklab.state().drawings.sets.some((s) => s.name === set && s.shown > 0), drawings.set, 10000);
    check(shown, `set ${drawings.set} never shown: ${JSON.stringify((await page.evaluate(() => window.kicklab.state())).drawings)}`);
    // From above, nothing stands between the camera and the sphere.
    const at = () => page.evaluate((p) => {
      window.kicklab.setCamera('top');
      window.kicklab.render();
      const s = window.kicklab.worldToScreen(...p);
      return { s, rgba: window.kicklab.pixel(s.x, s.y) };
    }, drawings.point);
    const on = await at();
    check(on.s.inView && isRed(on.rgba), `the red sphere's spot is ${JSON.stringify(on)}`);
    const box = `#draw-sets input[data-set="${drawings.set}"]`;
    check(await page.isVisible('#draw-sets'), '#draw-sets hidden');
    await page.uncheck(box);
    const off = await at();
    check(!isRed(off.rgba), `the set switched off still draws red: ${JSON.stringify(off)}`);
    await page.check(box);
    const again = await at();
    check(isRed(again.rgba), `the set switched on again is not drawn: ${JSON.stringify(again)}`);
    const d = (await page.evaluate(() => window.kicklab.state())).drawings;
    results.drawings = { frames: d.frames, sets: d.sets, errors: d.errors.slice(0, 2), on: on.rgba, off: off.rgba };
    if (drawings.malformed) check(d.errors.length > 0, 'the malformed drawing frame was not reported');
    check(await page.evaluate(() => window.kicklab.state().connected), 'the live socket closed');
  }

  if (history) {
    const expected = new HistoryReader();
    expected.feed(readFileSync(history, 'utf8'));
    const run = () => page.evaluate(() => window.kicklab.state().run);
    let r = await run();
    results.run = r;
    check(r && r.evaluations === expected.records.length, `evaluations ${r && r.evaluations}, the file has ${expected.records.length}`);
    check(r && r.errors.length === expected.errors.length, `malformed lines: page ${JSON.stringify(r && r.errors)}, file ${JSON.stringify(expected.errors)}`);
    const best = expected.bestSoFar().at(-1);
    check(r && r.best === best, `best ${r && r.best}, the file's ${best}`);
    const options = await page.evaluate(() => ['param-x', 'param-y'].map((id) => [...document.getElementById(id).options].map((o) => o.value)));
    check(JSON.stringify(options) === JSON.stringify([expected.paramNames, expected.paramNames]), `parameter lists ${JSON.stringify(options)}`);
    check(await page.isVisible('#run-fitness') && await page.isVisible('#run-scatter'), 'run canvases hidden');
    check(!(await page.isVisible('#view')), 'the 3D field is shown for a run');
    // Points drawn: pixels that are not the plot's background, inside the plot area.
    const inked = await page.evaluate(() => ['run-fitness', 'run-scatter'].map((id) => {
      const c = document.getElementById(id);
      const d = c.getContext('2d').getImageData(Math.round(c.width * 0.1), Math.round(c.height * 0.15), Math.round(c.width * 0.85), Math.round(c.height * 0.65)).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 200) n += 1;
      return n;
    }));
    results.inkedPixels = inked;
    check(inked[0] > 20 && inked[1] > 20, `plots look empty: ${inked}`);
    if (append) {
      appendFileSync(history, readFileSync(append));
      const more = new HistoryReader();
      more.feed(readFileSync(history, 'utf8'));
      const grown = await waitFor(page, (n) => window.kicklab.state().run.evaluations === n, more.records.length, 3000);
      r = await run();
      results.appended = { evaluations: r.evaluations, expected: more.records.length, polls: r.polls };
      check(grown, `after appending: ${r.evaluations} evaluations, the file has ${more.records.length}`);
    }
  }
  if (screenshot) await page.screenshot({ path: screenshot });
} finally {
  await browser.close();
}
results.failures = failures;
console.log(JSON.stringify(results));
process.exit(failures.length ? 1 : 0);
