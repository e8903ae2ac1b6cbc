// How long the viewer takes to open a folder with a large contacts.csv:
//
//   node measure_contacts_load.mjs [CONTACTS_PER_FRAME [FRAMES]]
//
// Writes the sample folder of make_sample.mjs with a contacts.csv of
// CONTACTS_PER_FRAME × FRAMES rows instead (default 278 × 1500, the paper's
// Cubejam: 278.4 contacts per frame over 1500 frames, Table 2), opens it in
// headless Chromium and prints the time until the viewer is ready and the
// page's JavaScript heap. A measurement for docs/viewer.md, not a test.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, statSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const viewer = path.resolve(here, '../../viewer');
const perFrame = Number(process.argv[2] ?? 278);
const frames = Number(process.argv[3] ?? 1500);

const dir = mkdtempSync(path.join(os.tmpdir(), 'oba-contacts-load-'));
execFileSync('node', [path.join(here, 'make_sample.mjs'), dir]);
const rows = ['frame,body_a,body_b,px,py,pz,nx,ny,nz'];
for (let f = 1; f <= frames; ++f) {
  for (let i = 0; i < perFrame; ++i) {
    rows.push([f, `cube[${i}]`, `cube[${i + 1}]`, Math.random(), Math.random(), 3 * Math.random(), 0, 0, 1].join(','));
  }
}
writeFileSync(path.join(dir, 'contacts.csv'), rows.join('\n') + '\n');
const megabytes = statSync(path.join(dir, 'contacts.csv')).size / 1e6;

const { startServer } = await import(path.join(viewer, 'serve.mjs'));
const { launch } = await import(path.join(viewer, 'browser.mjs'));
const { server, url } = await startServer({ dataDir: dir });
const browser = await launch({ width: 800, height: 600 });
const t0 = Date.now();
await browser.page.goto(url);
await browser.page.waitForFunction(() => window.oba && window.oba.state !== 'loading', null, { timeout: 300000 });
const seconds = (Date.now() - t0) / 1000;
const { state, heap } = await browser.page.evaluate(() => ({ state: window.oba.state, heap: performance.memory?.usedJSHeapSize }));
await browser.close();
server.close();
server.closeAllConnections();
rmSync(dir, { recursive: true, force: true });
console.log(`${perFrame * frames} contacts (${megabytes.toFixed(1)} MB): ${state} after ${seconds.toFixed(1)} s, ` +
  `JavaScript heap ${(heap / 1e6).toFixed(0)} MB`);
