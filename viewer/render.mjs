// Renders one frame of an output folder to a PNG, without a display.
//
//   node render.mjs --dir DIR --frame K --out FILE.png [--width W] [--height H] [--static MODE]
//
// Serves DIR as `oba view` does, opens the viewer in headless Chromium with
// ?still=1 (the 3D view alone, at W×H pixels, its camera fitted to the moving
// bodies at that frame) at scene frame K, waits for the frame to be drawn
// and saves a screenshot; --static auto|see-through|opaque|hidden says how
// static bodies are drawn (the viewer's "static" menu; auto by default:
// faintly where they hide a moving body). `oba render` runs it.
//
// Exit codes follow src/cli/commands.h: 0 written, 1 the browser failed,
// 2 bad command line, 3 the folder, its animation.glb or the frame is unusable.
import { stat, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { startServer } from './serve.mjs';
import { browserMissing, launch } from './browser.mjs';

function fail(code, text) {
  console.error(`render: ${text}`);
  process.exit(code);
}

const options = { width: 1280, height: 720, static: 'auto' };
const args = process.argv.slice(2);
for (let i = 0; i < args.length; ++i) {
  const key = args[i].replace(/^--/, '');
  if (!['dir', 'frame', 'out', 'width', 'height', 'static'].includes(key) || i + 1 >= args.length) {
    fail(2, `unknown or incomplete argument ${args[i]}\n` +
      'usage: node render.mjs --dir DIR --frame K --out FILE.png [--width W] [--height H] [--static MODE]');
  }
  options[key] = args[++i];
}
if (!['auto', 'see-through', 'opaque', 'hidden'].includes(options.static)) {
  fail(2, `--static must be auto, see-through, opaque or hidden, not ${options.static}`);
}
for (const key of ['dir', 'frame', 'out']) if (options[key] === undefined) fail(2, `--${key} is required`);
const frame = Number(options.frame);
const width = Number(options.width);
const height = Number(options.height);
if (!Number.isInteger(frame) || frame < 0) fail(2, `--frame must be a frame number (0, 1, ...), not ${options.frame}`);
for (const [name, v] of [['width', width], ['height', height]]) {
  if (!Number.isInteger(v) || v < 16 || v > 8192) fail(2, `--${name} must be an integer in [16, 8192]`);
}
const dirStat = await stat(options.dir).catch(() => null);
if (!dirStat?.isDirectory()) fail(3, `${options.dir} is not a folder`);

const missing = await browserMissing();
if (missing) fail(1, missing);

const { server, url } = await startServer({ dataDir: options.dir });
let browser = null;
let code = 0;
try {
  browser = await launch({ width, height });
  const pageErrors = [];
  browser.page.on('pageerror', (e) => pageErrors.push(e.message));
  await browser.page.goto(`${url}?still=1&frame=${frame}&static=${options.static}`);
  await browser.page.waitForFunction(() => window.oba && window.oba.state !== 'loading', null, { timeout: 60000 });
  const state = await browser.page.evaluate(() => ({ state: window.oba.state, error: window.oba.error }));
  if (state.state !== 'ready') {
    code = 3;
    console.error(`render: ${state.error || pageErrors.join('; ') || 'the viewer could not show the folder'}`);
  } else {
    const png = await browser.page.screenshot({ type: 'png' });
    await writeFile(options.out, png);
    console.log(`render: wrote ${path.resolve(options.out)} (frame ${frame}, ${width}×${height})`);
  }
} catch (e) {
  code = 1;
  console.error(`render: ${e.message}`);
} finally {
  if (browser) await browser.close();
  server.close();
  server.closeAllConnections();
}
process.exit(code);
