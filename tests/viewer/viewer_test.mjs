// The viewer as a person uses it, in headless Chromium (playwright-core):
//
//   node viewer_test.mjs DIR
//
// DIR is an output folder of `oba run` (animation.glb, trajectory.csv,
// stats.csv, and contacts.csv when run with --contacts). Checks that the scene renders
// (the screenshot is not blank and shows the bodies' colours, two frames
// differ), that the frame counter and the statistics cursor follow play, step
// and scrubbing, that playback runs at the scene's frame rate, that contacts
// can be toggled, that dropped files open, and that a missing or corrupt file
// gives a clear message. The expectations come from the folder's own files
// (frame numbers from trajectory.csv, colours from the .glb's materials,
// contact counts from contacts.csv), not from the viewer.
//
// Exit codes: 0 pass, 1 fail, 77 skipped (no Chromium or no node_modules;
// CTest's SKIP_RETURN_CODE).
import assert from 'node:assert/strict';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const viewerDir = path.resolve(here, '../../viewer');
const dir = process.argv[2];
if (!dir) {
  console.error('usage: node viewer_test.mjs DIR');
  process.exit(2);
}

const { browserMissing, launch } = await import(path.join(viewerDir, 'browser.mjs'));
const { startServer } = await import(path.join(viewerDir, 'serve.mjs'));
const missing = await browserMissing();
if (missing) {
  console.log(`SKIP: ${missing}`);
  process.exit(77);
}

// --- What the folder says ------------------------------------------------
function readGlbJson(file) {
  const b = readFileSync(file);
  assert.equal(b.readUInt32LE(0), 0x46546c67, `${file} is not a .glb`);
  const length = b.readUInt32LE(12);
  return JSON.parse(b.subarray(20, 20 + length).toString('utf8'));
}
// Rows of a simple CSV (the test's own reading: no quoted commas in numbers).
function csvRows(file) {
  const lines = readFileSync(file, 'utf8').split('\n').filter((l) => l && !l.startsWith('#'));
  const header = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const fields = l.match(/("([^"]|"")*"|[^,]*)(,|$)/g).map((f) => f.replace(/,$/, ''));
    return Object.fromEntries(header.map((h, i) => [h, fields[i]]));
  });
}
const gltf = readGlbJson(path.join(dir, 'animation.glb'));
const trajectoryFrames = [...new Set(csvRows(path.join(dir, 'trajectory.csv')).map((r) => Number(r.frame)))];
// csvRows keeps a quoted name's quotes: the name as the file means it.
const unquote = (f) => (f.startsWith('"') ? f.slice(1, -1).replace(/""/g, '"') : f);
const firstFrame = Math.min(...trajectoryFrames);
const lastFrame = Math.max(...trajectoryFrames);
const hasContacts = existsSync(path.join(dir, 'contacts.csv'));
const contactsPerFrame = new Map();
for (const r of hasContacts ? csvRows(path.join(dir, 'contacts.csv')) : []) {
  contactsPerFrame.set(Number(r.frame), (contactsPerFrame.get(Number(r.frame)) ?? 0) + 1);
}
const trajectoryRows = csvRows(path.join(dir, 'trajectory.csv'));
const statsFrames = csvRows(path.join(dir, 'stats.csv')).map((r) => Number(r.frame));
const frameRate = Number(gltf.asset?.extras?.frame_rate);

// Saturated body colours (hue in degrees) that must appear on screen.
function hue(r, g, b) {
  const max = Math.max(r, g, b);
  const min = Math.min(r, g, b);
  if (max - min < 1e-9) return null;
  let h = max === r ? (g - b) / (max - min) : max === g ? 2 + (b - r) / (max - min) : 4 + (r - g) / (max - min);
  h *= 60;
  return h < 0 ? h + 360 : h;
}
const bodyHues = (gltf.materials ?? [])
  .map((m) => m.pbrMetallicRoughness?.baseColorFactor ?? [1, 1, 1, 1])
  .filter(([r, g, b]) => Math.max(r, g, b) - Math.min(r, g, b) > 0.4)
  .map(([r, g, b]) => hue(r, g, b));

// --- Harness --------------------------------------------------------------
const results = [];
async function check(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    results.push(true);
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    results.push(false);
    console.log(`FAIL ${name}: ${e.stack ?? e}`);
  }
}

const browser = await launch({ width: 960, height: 720 });
const page = browser.page;
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
const servers = [];
async function serve(folder) {
  const s = await startServer({ dataDir: folder });
  servers.push(s.server);
  return s.url;
}
async function open(url) {
  await page.goto(url);
  await page.waitForFunction(() => window.oba && window.oba.state !== 'loading', null, { timeout: 30000 });
  return page.evaluate(() => window.oba.state);
}

// Pixel statistics of a screenshot, decoded by the browser itself: the share
// of pixels unlike the most common colour, the hues present, and a 64×48
// grey thumbnail to compare frames.
async function analyse(png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const key = (d[i] >> 3) * 1024 + (d[i + 1] >> 3) * 32 + (d[i + 2] >> 3);
      counts.set(key, (counts.get(key) ?? 0) + 1);
    }
    const modal = [...counts.entries()].sort((a, b) => b[1] - a[1])[0][1];
    const hues = [];
    for (let i = 0; i < d.length; i += 4) {
      const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
      const max = Math.max(r, gg, b);
      const min = Math.min(r, gg, b);
      if (max - min > 60) {
        let h = max === r ? (gg - b) / (max - min) : max === gg ? 2 + (b - r) / (max - min) : 4 + (r - gg) / (max - min);
        h *= 60;
        hues.push(h < 0 ? h + 360 : h);
      }
    }
    const tw = 64;
    const th = 48;
    const t = document.createElement('canvas');
    t.width = tw;
    t.height = th;
    const tg = t.getContext('2d');
    tg.drawImage(img, 0, 0, tw, th);
    const td = tg.getImageData(0, 0, tw, th).data;
    const thumb = [];
    for (let i = 0; i < td.length; i += 4) thumb.push((td[i] + td[i + 1] + td[i + 2]) / 3);
    return { unlikeModal: 1 - modal / (d.length / 4), colours: counts.size, hues, thumb };
  }, png.toString('base64'));
}
// A pixel of hue `h` (within 15°) well inside a region of that hue (its
// neighbours 3 pixels away have it too: not an antialiased edge), the one
// nearest to the centroid of all such pixels, in the image's coordinates.
async function pixelOfHue(png, h) {
  return page.evaluate(async ({ b64, h }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const hits = [];
    const isHit = new Uint8Array(c.width * c.height);
    for (let i = 0; i < d.length; i += 4) {
      const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
      const max = Math.max(r, gg, b);
      const min = Math.min(r, gg, b);
      if (max - min <= 60) continue;
      let x = max === r ? (gg - b) / (max - min) : max === gg ? 2 + (b - r) / (max - min) : 4 + (r - gg) / (max - min);
      x = (x * 60 + 360) % 360;
      if (Math.min(Math.abs(x - h), 360 - Math.abs(x - h)) < 15) {
        hits.push([(i / 4) % c.width, Math.floor(i / 4 / c.width)]);
        isHit[i / 4] = 1;
      }
    }
    const inside = ([x, y]) => [[-3, 0], [3, 0], [0, -3], [0, 3]].every(([dx, dy]) =>
      x + dx >= 0 && x + dx < c.width && y + dy >= 0 && y + dy < c.height && isHit[(y + dy) * c.width + x + dx]);
    const interior = hits.filter(inside);
    if (interior.length === 0) return null;
    const cx = hits.reduce((a, p) => a + p[0], 0) / hits.length;
    const cy = hits.reduce((a, p) => a + p[1], 0) / hits.length;
    return interior.reduce((best, p) => (Math.hypot(p[0] - cx, p[1] - cy) < Math.hypot(best[0] - cx, best[1] - cy) ? p : best));
  }, { b64: png.toString('base64'), h });
}
const viewportShot = () => page.locator('#viewport').screenshot();
const thumbDifference = (a, b) => a.thumb.filter((v, i) => Math.abs(v - b.thumb[i]) > 8).length / a.thumb.length;

async function counter() {
  const text = await page.locator('#frame-counter').textContent();
  const m = /^Frame (\d+) \/ (\d+)$/.exec(text);
  assert.ok(m, `frame counter reads "${text}"`);
  return { frame: Number(m[1]), last: Number(m[2]) };
}
async function statsCursor() {
  return page.evaluate(() => {
    const c = document.getElementById('stats-cursor');
    return { frame: Number(c.dataset.frame), left: parseFloat(c.style.left), readout: document.getElementById('stats-readout').textContent };
  });
}
// The counter, the cursor and its readout agree on the frame on show.
async function expectFrame(frame) {
  const c = await counter();
  assert.equal(c.frame, frame, 'frame counter');
  assert.equal(c.last, lastFrame, 'last frame on the counter');
  const s = await statsCursor();
  assert.equal(s.frame, frame, 'stats cursor frame');
  assert.ok(s.readout.startsWith(`frame ${frame}:`), `stats readout "${s.readout}"`);
  return s;
}

// On the plot's own scale: hovering the cursor line, the plot's legend names
// the frame under the mouse.
async function expectCursorOnPlot(frame) {
  const box = await page.locator('#stats-cursor').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  const hovered = await page.locator('.u-legend .u-series:first-child .u-value').textContent();
  await page.mouse.move(0, 0);
  assert.equal(Number(hovered), frame, `the plot puts frame ${hovered} under the cursor of frame ${frame}`);
}

const url = await serve(dir);

await check('the folder loads without a message', async () => {
  assert.equal(await open(url), 'ready');
  const messages = await page.evaluate(() => window.oba.messages);
  // Only a folder without contacts.csv has something to say: where they come from.
  const expected = hasContacts ? [] : [{ kind: 'note', text: messages[0]?.text }];
  assert.deepEqual(messages, expected);
  if (!hasContacts) assert.ok(messages[0].text.includes('--contacts'), messages[0].text);
  assert.equal(await page.evaluate(() => window.oba.frameCount), trajectoryFrames.length);
  await expectFrame(firstFrame);
});

let first;
await check('the scene renders: not blank, with the bodies\' colours', async () => {
  first = await analyse(await viewportShot());
  assert.ok(first.unlikeModal > 0.05, `only ${(100 * first.unlikeModal).toFixed(2)}% of the pixels differ from the background`);
  assert.ok(first.colours > 50, `only ${first.colours} colours on screen`);
  for (const h of bodyHues) {
    const near = first.hues.filter((x) => Math.min(Math.abs(x - h), 360 - Math.abs(x - h)) < 20).length;
    assert.ok(near > 30, `a body of hue ${h.toFixed(0)}° shows on ${near} pixels only`);
  }
});

await check('hovering a body names it and gives its position at the frame', async () => {
  // The bodies drawn in the first saturated colour, from the .glb.
  const m = (gltf.materials ?? []).findIndex((mat) => {
    const [r, g, b] = mat.pbrMetallicRoughness?.baseColorFactor ?? [1, 1, 1];
    return Math.max(r, g, b) - Math.min(r, g, b) > 0.4;
  });
  assert.ok(m >= 0, 'no saturated body colour to look for');
  const [r, g, b] = gltf.materials[m].pbrMetallicRoughness.baseColorFactor;
  const names = gltf.nodes.filter((n) => n.mesh !== undefined && gltf.meshes[n.mesh].primitives.some((p) => p.material === m))
    .map((n) => n.name);
  const at = await pixelOfHue(await viewportShot(), hue(r, g, b));
  assert.ok(at, `no pixel of the colour of ${names.join(', ')}`);
  const box = await page.locator('#viewport').boundingBox();
  await page.mouse.move(box.x + at[0], box.y + at[1]);
  const label = page.locator('#body-label');
  assert.ok(await label.isVisible(), 'no label under the mouse');
  const text = await label.textContent();
  const match = /^(.*)  \((-?[\d.]+), (-?[\d.]+), (-?[\d.]+)\) m$/.exec(text);
  assert.ok(match, `label "${text}"`);
  assert.ok(names.includes(match[1]), `the label names ${match[1]}, the colour is that of ${names.join(', ')}`);
  const row = trajectoryRows.find((t) => Number(t.frame) === firstFrame && unquote(t.name) === match[1]);
  for (const [k, c] of ['x', 'y', 'z'].entries()) {
    assert.ok(Math.abs(Number(match[2 + k]) - Number(row[c])) <= 0.0015, `${c} = ${match[2 + k]} on the label, ${row[c]} in the trajectory`);
  }
  await page.mouse.move(box.x + 2, box.y + 2);
  assert.ok(!(await label.isVisible()) || !(await label.textContent()).startsWith(match[1]), 'the label stays off the body');
});

await check('the plot shows energy and the time of each stage, and reads them out at the frame', async () => {
  // The columns of stats.csv the plot shows, with their labels and units (docs/viewer.md).
  const plotted = [['contacts', 'contacts', 1], ['close_pairs', 'close pairs', 1], ['qps', 'QPs', 1],
    ['seconds', 'ms per frame', 1000], ['position_seconds', 'position ms', 1000],
    ['momentum_seconds', 'momentum ms', 1000], ['acceleration_seconds', 'acceleration ms', 1000],
    ['rd_seconds', 'RD ms', 1000], ['kinetic_energy', 'kinetic energy J', 1], ['potential_energy', 'potential energy J', 1]];
  const rows = csvRows(path.join(dir, 'stats.csv'));
  const present = plotted.filter(([column]) => column in rows[0]);
  for (const column of ['kinetic_energy', 'potential_energy', 'position_seconds', 'momentum_seconds', 'acceleration_seconds']) {
    assert.ok(present.some(([c]) => c === column), `stats.csv has no ${column} column`);
  }
  const legend = await page.locator('.u-legend .u-series .u-label').allTextContents();
  assert.deepEqual(legend.slice(1), present.map(([, label]) => label), 'the plot\'s legend');
  const row = rows[Math.floor(rows.length / 2)];
  const frame = Number(row.frame);
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(frame)));
  const { readout } = await expectFrame(frame);
  for (const [column, label, factor] of present) {
    const m = new RegExp(`(?:: |, )${label} (-?[0-9.e+-]+)(?:,|$)`).exec(readout);
    assert.ok(m, `the readout "${readout}" has no ${label}`);
    const expected = Number(row[column]) * factor;
    assert.ok(Math.abs(Number(m[1]) - expected) <= 5e-3 * Math.abs(expected) + 1e-12,
      `${label} reads ${m[1]}, stats.csv has ${expected}`);
  }
});

await check('scrubbing moves the frame counter and the stats cursor; two frames differ', async () => {
  const k = Math.round((firstFrame + lastFrame) * 0.7);
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(k)));
  const a = await expectFrame(k);
  const later = await analyse(await viewportShot());
  const changed = thumbDifference(first, later);
  assert.ok(changed > 0.005, `frames ${firstFrame} and ${k} differ on ${(100 * changed).toFixed(2)}% of the image only`);
  // The cursor sits on the plot's frame axis: positions linear in the frame.
  const j = Math.max(statsFrames[0], Math.round((firstFrame + lastFrame) * 0.3));
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(j)));
  const b = await expectFrame(j);
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(lastFrame)));
  const c = await expectFrame(lastFrame);
  assert.ok(b.left < a.left && a.left < c.left, `cursor at ${b.left}, ${a.left}, ${c.left} px`);
  const predicted = b.left + ((c.left - b.left) * (k - j)) / (lastFrame - j);
  assert.ok(Math.abs(predicted - a.left) < 1.5, `cursor at ${a.left} px for frame ${k}, expected ${predicted}`);
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(k)));
  await expectCursorOnPlot(k);
});

await check('opened at a frame (?frame=K), the counter and the cursor start there', async () => {
  const k = Math.round((firstFrame + lastFrame) * 0.6);
  assert.equal(await open(`${url}?frame=${k}`), 'ready');
  await expectFrame(k);
  await expectCursorOnPlot(k);
  assert.equal(await open(url), 'ready');
});

await check('stepping by buttons and keys', async () => {
  await page.locator('#scrub').fill('0');
  await page.locator('#forward').click();
  await expectFrame(trajectoryFrames[1]);
  await page.keyboard.press('ArrowRight');
  await expectFrame(trajectoryFrames[2]);
  await page.locator('#back').click();
  await expectFrame(trajectoryFrames[1]);
  await page.locator('#last').click();
  await expectFrame(lastFrame);
  await page.keyboard.press('Home');
  await expectFrame(firstFrame);
});

await check('play advances at the scene frame rate and pause stops it', async () => {
  assert.ok(frameRate > 0, 'the .glb states its frame rate in asset.extras.frame_rate');
  // A quarter of the speed: the frames of one second of wall time fit in the
  // animation without wrapping around.
  await page.locator('#speed').selectOption('0.25');
  const seconds = Math.min(1.0, (0.8 * (trajectoryFrames.length - 1)) / (0.25 * frameRate));
  const t0 = Date.now();
  await page.locator('#play').click();
  // While it plays, the counter and the cursor show the same frame whenever
  // one looks (both read in one go, between two drawn frames).
  const seen = new Set();
  while (Date.now() - t0 < seconds * 1000) {
    const now = await page.evaluate(() => ({
      counter: Number(/^Frame (\d+)/.exec(document.getElementById('frame-counter').textContent)[1]),
      cursor: Number(document.getElementById('stats-cursor').dataset.frame),
    }));
    assert.equal(now.cursor, now.counter, 'while playing, the stats cursor is on the counter\'s frame');
    seen.add(now.counter);
    await page.waitForTimeout(100);
  }
  await page.locator('#play').click();
  assert.ok(seen.size >= 3, `while playing, the counter showed only frames ${[...seen]}`);
  const elapsed = (Date.now() - t0) / 1000;
  assert.equal(await page.evaluate(() => window.oba.playing), false);
  const c = await counter();
  const expected = 0.25 * frameRate * elapsed;
  assert.ok(c.frame > 0, 'playing moved the frame');
  assert.ok(Math.abs(c.frame - firstFrame - expected) <= Math.max(2, 0.35 * expected),
    `${c.frame - firstFrame} frames in ${elapsed.toFixed(2)} s, expected about ${expected.toFixed(1)}`);
  await expectFrame(c.frame);
  await page.waitForTimeout(300);
  assert.equal((await counter()).frame, c.frame, 'paused, the frame stays');
  await page.locator('#speed').selectOption('1');
});

await check('contact points and normals: as many as contacts.csv has, and they toggle', async () => {
  if (!hasContacts) {
    // Nothing to draw: the toggles say so by being disabled.
    assert.ok(await page.locator('#show-points').isDisabled());
    assert.ok(await page.locator('#show-normals').isDisabled());
    console.log('     (no contacts.csv in the folder: only the disabled toggles are checked)');
    return;
  }
  const busiest = [...contactsPerFrame.entries()].sort((a, b) => b[1] - a[1])[0];
  assert.ok(busiest, 'contacts.csv has contacts');
  await page.locator('#scrub').fill(String(trajectoryFrames.indexOf(busiest[0])));
  assert.equal(await page.evaluate(() => window.oba.contactsShown), busiest[1]);
  const on = await analyse(await viewportShot());
  await page.locator('#show-points').uncheck();
  await page.locator('#show-normals').uncheck();
  const off = await analyse(await viewportShot());
  assert.ok(thumbDifference(on, off) > 0 || on.colours !== off.colours, 'hiding the contacts changes nothing on screen');
  await page.locator('#show-points').check();
  await page.locator('#show-normals').check();
  const again = await analyse(await viewportShot());
  assert.deepEqual(again.thumb, on.thumb, 'showing them again restores the picture');
});

await check('static bodies can be drawn see-through, hidden, opaque, and back', async () => {
  const moved = new Set((gltf.animations ?? []).flatMap((a) => a.channels.map((c) => c.target.node)));
  const statics = gltf.nodes.filter((n, i) => n.mesh !== undefined && !moved.has(i));
  assert.ok(statics.length > 0, 'the folder has no static body');
  assert.equal(await page.locator('#static-mode').inputValue(), 'auto', 'the first view draws static bodies in auto mode');
  await page.locator('#scrub').fill('0');
  await page.locator('#static-mode').selectOption('opaque');
  const opaque = await analyse(await viewportShot());
  await page.locator('#static-mode').selectOption('see-through');
  const faint = await analyse(await viewportShot());
  assert.ok(thumbDifference(opaque, faint) > 0.005, 'see-through static bodies change nothing on screen');
  await page.locator('#static-mode').selectOption('hidden');
  const hidden = await analyse(await viewportShot());
  assert.ok(thumbDifference(opaque, hidden) > 0.005, 'hidden static bodies change nothing on screen');
  await page.locator('#static-mode').selectOption('opaque');
  const again = await analyse(await viewportShot());
  assert.deepEqual(again.thumb, opaque.thumb, 'opaque again, the picture is as before');
  await page.locator('#static-mode').selectOption('auto');
});

// Folders with one file spoilt: the viewer must say what is wrong.
const scratch = mkdtempSync(path.join(os.tmpdir(), 'oba-viewer-test-'));
function folder(name, files) {
  const d = path.join(scratch, name);
  mkdirSync(d);
  for (const [file, content] of Object.entries(files)) {
    if (content === 'copy') copyFileSync(path.join(dir, file), path.join(d, file));
    else writeFileSync(path.join(d, file), content);
  }
  return d;
}
// The message in the middle of the view, which must be visible and say `words`.
async function expectViewportMessage(words) {
  const box = page.locator('#viewport-message');
  assert.ok(await box.isVisible(), 'the message box is visible');
  const text = await box.textContent();
  for (const w of words) assert.ok(text.includes(w), `message "${text}" does not mention "${w}"`);
  const shot = await analyse(await page.screenshot());
  assert.ok(shot.unlikeModal > 0.01, 'the page is blank');
}

await check('a folder without animation.glb says so', async () => {
  const url2 = await serve(folder('missing', { 'stats.csv': 'copy' }));
  assert.equal(await open(url2), 'error');
  await expectViewportMessage(['no animation.glb', 'oba run']);
});

await check('a corrupt animation.glb says so', async () => {
  const url2 = await serve(folder('garbage', { 'animation.glb': 'this is not a glb file at all' }));
  assert.equal(await open(url2), 'error');
  await expectViewportMessage(['animation.glb', 'not a glTF binary']);
});

await check('a truncated animation.glb says so', async () => {
  const whole = readFileSync(path.join(dir, 'animation.glb'));
  const url2 = await serve(folder('truncated', { 'animation.glb': whole.subarray(0, Math.floor(whole.length / 2)) }));
  assert.equal(await open(url2), 'error');
  await expectViewportMessage(['animation.glb', 'could not be read as glTF']);
});

await check('a corrupt stats.csv is named with its line, and the animation still shows', async () => {
  const lines = readFileSync(path.join(dir, 'stats.csv'), 'utf8').split('\n');
  lines[2] = lines[2].split(',').slice(0, 3).join(',');  // a row cut short on line 3
  const url2 = await serve(folder('bad-stats', { 'animation.glb': 'copy', 'stats.csv': lines.join('\n') }));
  assert.equal(await open(url2), 'ready');
  const messages = await page.evaluate(() => window.oba.messages);
  assert.ok(messages.some((m) => m.kind === 'warning' && m.text.includes('stats.csv') && m.text.includes('line 3')),
    JSON.stringify(messages));
  assert.ok(await page.locator('#messages').isVisible());
  assert.ok(!(await page.locator('#viewport-message').isVisible()));
});

await check('dropped files open on a page without a folder', async () => {
  const url2 = await serve(null);
  assert.equal(await open(url2), 'empty');
  assert.ok((await page.locator('#viewport-message').textContent()).includes('Drop'));
  const files = ['animation.glb', 'stats.csv', ...(hasContacts ? ['contacts.csv'] : [])].map((name) => ({
    name, b64: readFileSync(path.join(dir, name)).toString('base64') }));
  await page.evaluate((list) => {
    const transfer = new DataTransfer();
    for (const f of list) {
      const bytes = Uint8Array.from(atob(f.b64), (ch) => ch.charCodeAt(0));
      transfer.items.add(new File([bytes], f.name));
    }
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
  }, files);
  await page.waitForFunction(() => window.oba.state === 'ready', null, { timeout: 30000 });
  assert.deepEqual((await page.evaluate(() => window.oba.messages)).filter((m) => m.kind !== 'note'), []);
  assert.equal(await page.evaluate(() => window.oba.frameCount), trajectoryFrames.length);
  await expectFrame(firstFrame);
});

await check('no script errors on the page', async () => {
  assert.deepEqual(pageErrors, []);
});

await browser.close();
for (const s of servers) {
  s.close();
  s.closeAllConnections();
}
rmSync(scratch, { recursive: true, force: true });
const failed = results.filter((r) => !r).length;
console.log(failed ? `${failed} of ${results.length} checks failed` : `all ${results.length} checks passed`);
process.exit(failed ? 1 : 0);
