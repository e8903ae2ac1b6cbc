// The first look at every bundled scene: the default still (what `oba render
// DIR --frame K` draws) shows the moving bodies, framed and not hidden.
//
//   node still_coverage.mjs OBA SCENE:FRAMES[:K[:view]] ...
//
// For each scene, `oba run scenes/SCENE.json --frames FRAMES` into a scratch
// folder, then the viewer's still of frame K (default: FRAMES) is drawn three
// times with the same camera, in one headless Chromium (with `view`, the
// viewer's first view at frame K instead of the still: the whole page, its
// camera fitted to the whole run): as is, with the
// moving bodies alone in flat white on black (layer moving-mask) and with
// everything but the moving bodies (layer without-moving). From these:
//   coverage: the share of the picture the moving bodies cover (mask pixels);
//   span:     the larger of the width and the height of the mask pixels'
//             bounding rectangle, as shares of the picture's (a thin stick
//             covers little, but it should reach across the picture);
//   cut off:  mask pixels on the picture's border (a body partly out of view);
//   visible:  the share of mask pixels where the still differs from the
//             picture without the moving bodies, i.e. where the bodies are
//             seen rather than hidden behind opaque walls.
// Each must be within its bound (below). Prints one line per scene.
//
// Exit codes: 0 pass, 1 fail, 2 usage, 77 skipped (no Chromium or node_modules).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const source = path.resolve(here, '../..');
const [oba, ...specs] = process.argv.slice(2);
if (!oba || specs.length === 0) {
  console.error('usage: node still_coverage.mjs OBA SCENE:FRAMES[:K] ...');
  process.exit(2);
}
const { browserMissing, launch } = await import(path.join(source, 'viewer/browser.mjs'));
const { startServer } = await import(path.join(source, 'viewer/serve.mjs'));
const missing = await browserMissing();
if (missing) {
  console.log(`SKIP: ${missing}`);
  process.exit(77);
}

// The bounds. With the walls drawn opaque (static=opaque), as they were by
// default before, 27% of the Stack's cube pixels at frame 3 are seen.
const kMinCoverage = 0.01;
const kMinSpan = 0.5;
const kMinVisible = 0.8;
const width = 480;
const height = 300;

const scratch = mkdtempSync(path.join(os.tmpdir(), 'oba-still-coverage-'));
const browser = await launch({ width, height });
const pageErrors = [];
browser.page.on('pageerror', (e) => pageErrors.push(e.message));

// Opens the still of `frame`, as render.mjs does, or the viewer at that frame.
async function open(url, frame, still) {
  await browser.page.goto(`${url}?frame=${frame}${still ? '&still=1' : ''}`);
  await browser.page.waitForFunction(() => window.oba && window.oba.state !== 'loading', null, { timeout: 90000 });
  const state = await browser.page.evaluate(() => window.oba.state);
  assert.equal(state, 'ready', `the viewer is ${state}: ${pageErrors.join('; ')}`);
}

// The canvas's pixels (RGBA, top row first) drawn with `layer` (SceneView.setLayer).
async function pixels(layer) {
  const base64 = await browser.page.evaluate((l) => {
    window.oba.setLayer(l);
    const gl = document.querySelector('#viewport canvas');
    const c = document.createElement('canvas');
    c.width = gl.width;
    c.height = gl.height;
    const g = c.getContext('2d');
    g.drawImage(gl, 0, 0);
    const data = g.getImageData(0, 0, c.width, c.height).data;
    let text = '';
    for (let i = 0; i < data.length; i += 0x8000) text += String.fromCharCode(...data.subarray(i, i + 0x8000));
    return `${c.width}x${c.height}:${btoa(text)}`;
  }, layer);
  const [size, data] = base64.split(':');
  const [w, h] = size.split('x').map(Number);
  return { w, h, rgba: Buffer.from(data, 'base64') };
}

function measure(still, mask, without) {
  const { w, h } = mask;
  let covered = 0, seen = 0, border = 0;
  let left = w, right = -1, top = h, bottom = -1;
  for (let y = 0; y < h; ++y) {
    for (let x = 0; x < w; ++x) {
      const i = 4 * (y * w + x);
      if (mask.rgba[i] < 128) continue;
      ++covered;
      left = Math.min(left, x);
      right = Math.max(right, x);
      top = Math.min(top, y);
      bottom = Math.max(bottom, y);
      if (x === 0 || y === 0 || x === w - 1 || y === h - 1) ++border;
      const d = Math.max(...[0, 1, 2].map((c) => Math.abs(still.rgba[i + c] - without.rgba[i + c])));
      if (d > 12) ++seen;
    }
  }
  const span = covered ? Math.max((right - left + 1) / w, (bottom - top + 1) / h) : 0;
  return { coverage: covered / (w * h), span, visible: covered ? seen / covered : 0, border };
}

let failed = false;
for (const spec of specs) {
  const [scene, framesText, stillText, kind] = spec.split(':');
  const frames = Number(framesText);
  const frame = stillText === undefined ? frames : Number(stillText);
  const still = kind !== 'view';
  const dir = path.join(scratch, `${scene}-${frame}-${kind}`);
  try {
    const run = spawnSync(oba, ['run', path.join(source, 'scenes', `${scene}.json`), '--frames', String(frames),
      '--out', dir, '--quiet'], { encoding: 'utf8', timeout: 300000 });
    assert.equal(run.status, 0, `oba run ${scene}: ${run.stderr}`);
    const { server, url } = await startServer({ dataDir: dir });
    let m;
    try {
      await open(url, frame, still);
      const shot = await pixels('all');
      const mask = await pixels('moving-mask');
      const without = await pixels('without-moving');
      if (still) assert.equal(shot.rgba.length, width * height * 4, 'the still has the page size');
      m = measure(shot, mask, without);
    } finally {
      server.close();
      server.closeAllConnections();
    }
    const line = `${scene} frame ${frame}${still ? '' : ' (viewer)'}: moving bodies cover ${(100 * m.coverage).toFixed(1)}% of the still ` +
      `and span ${(100 * m.span).toFixed(0)}% of its width or height, ${(100 * m.visible).toFixed(1)}% of them seen, ` +
      `${m.border} pixels on the border`;
    assert.ok(m.coverage >= kMinCoverage, `${line}: less than ${100 * kMinCoverage}% covered`);
    assert.ok(m.span >= kMinSpan, `${line}: they span less than ${100 * kMinSpan}% of the still`);
    assert.ok(m.visible >= kMinVisible, `${line}: less than ${100 * kMinVisible}% seen`);
    assert.equal(m.border, 0, `${line}: bodies cut off at the border`);
    console.log(`ok   ${line}`);
  } catch (e) {
    failed = true;
    console.log(`FAIL ${scene}: ${e.message ?? e}`);
  }
}
await browser.close();
rmSync(scratch, { recursive: true, force: true });
process.exit(failed ? 1 : 0);
