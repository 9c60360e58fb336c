// One frame of the viewer as PNG, for `kicklab snapshot REPLAY --at SECONDS -o frame.png` (which starts
// `kicklab view` and calls this) or by hand:
//   node viewer/tools/snapshot.mjs URL SECONDS OUT.png WIDTH HEIGHT
// Opens URL in headless Chromium ($CHROMIUM, default /usr/bin/chromium) through playwright-core from
// viewer/node_modules, waits for window.kicklab.ready, seeks a replay to SECONDS (game time; a live page
// or a run is shot as it is), renders and saves the page without its control bars: the field, the HUD
// and any drawings. Exit 0 when saved; exit 1 with the page's #error text (or what else failed) on stderr.
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(resolve(here, '..'), 'package.json'));

function fail(message) {
  process.stderr.write(`snapshot: ${message}\n`);
  process.exit(1);
}

const [url, secondsArg, out, widthArg, heightArg] = process.argv.slice(2);
if (!url || !out) fail('usage: node viewer/tools/snapshot.mjs URL SECONDS OUT.png WIDTH HEIGHT');
const seconds = Number(secondsArg);
const width = Number(widthArg || 1280);
const height = Number(heightArg || 720);
if (!Number.isFinite(seconds) || seconds < 0) fail(`SECONDS "${secondsArg}" is not a time >= 0`);
for (const [name, v] of [['WIDTH', width], ['HEIGHT', height]]) {
  if (!Number.isInteger(v) || v < 16 || v > 8192) fail(`${name} must be a whole number of pixels in 16..8192, not "${v}"`);
}

let chromium;
try {
  ({ chromium } = require('playwright-core'));
} catch (e) {
  fail(`playwright-core is not installed in viewer/node_modules (npm ci in viewer/): ${e.message}`);
}
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
const timeoutMs = 60000; // a long replay is decoded in the page before it is ready

let browser;
try {
  // Software WebGL: headless Chromium on a machine without a GPU.
  browser = await chromium.launch({ executablePath, args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
} catch (e) {
  fail(`cannot start Chromium at ${executablePath} (set CHROMIUM): ${e.message.split('\n')[0]}`);
}
let code = 0;
try {
  const page = await browser.newPage({ viewport: { width, height } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url, { timeout: timeoutMs });
  await page.waitForFunction(() => window.kicklab && window.kicklab.ready, null, { timeout: timeoutMs });
  const ready = await page.evaluate(() => Promise.race([window.kicklab.ready, new Promise((r) => setTimeout(() => r(null), 60000))]));
  if (!ready || !ready.ok) {
    const shown = await page.evaluate(() => {
      const e = document.getElementById('error');
      return e && !e.hidden ? e.textContent : '';
    });
    throw new Error(shown || (ready ? ready.error : 'the page did not get ready within 60 s') || pageErrors.join('; ') || 'not ready');
  }
  const state = await page.evaluate(async (t) => {
    if (window.kicklab.state().mode === 'replay') await window.kicklab.seek(t);
    return window.kicklab.render();
  }, seconds);
  await page.addStyleTag({ content: '#camera-bar, #replay-bar { display: none !important; }' });
  await page.evaluate(() => window.kicklab.render());
  await page.screenshot({ path: out });
  process.stdout.write(`${JSON.stringify({ out, mode: state.mode, frame: state.frame, time: state.time ?? null, width, height })}\n`);
} catch (e) {
  process.stderr.write(`snapshot: ${e.message.split('\n')[0]}\n`);
  code = 1;
} finally {
  await browser.close();
}
process.exit(code);
