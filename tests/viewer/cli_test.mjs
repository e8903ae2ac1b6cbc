// `oba view` and `oba render` as a person runs them:
//
//   node cli_test.mjs OBA DIR
//
// OBA is the oba executable, DIR an output folder of `oba run`. Checks that
// `oba render` writes a PNG of the size asked for, different for two frames
// and with --see-through (all static bodies faint, not only those in front),
// and refuses a missing folder, a frame outside the run and a missing --out
// with the exit codes of docs/cli.md; and that `oba view` serves the viewer
// and the folder's files on 127.0.0.1 only (nothing outside the folder), and
// ends normally on Ctrl-C (SIGINT).
//
// Exit codes: 0 pass, 1 fail, 77 skipped (no Chromium or node_modules).
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import http from 'node:http';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const [oba, dir] = process.argv.slice(2);
if (!oba || !dir) {
  console.error('usage: node cli_test.mjs OBA DIR');
  process.exit(2);
}
const { browserMissing } = await import(path.resolve(here, '../../viewer/browser.mjs'));
const missing = await browserMissing();
if (missing) {
  console.log(`SKIP: ${missing}`);
  process.exit(77);
}

const results = [];
async function check(name, fn) {
  try {
    await fn();
    results.push(true);
    console.log(`ok   ${name}`);
  } catch (e) {
    results.push(false);
    console.log(`FAIL ${name}: ${e.stack ?? e}`);
  }
}
const scratch = mkdtempSync(path.join(os.tmpdir(), 'oba-cli-test-'));
const run = (...args) => spawnSync(oba, args, { encoding: 'utf8', timeout: 90000 });
// Width and height from a PNG's IHDR chunk.
function pngSize(file) {
  const b = readFileSync(file);
  assert.deepEqual([...b.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], `${file} is not a PNG`);
  assert.equal(b.subarray(12, 16).toString('latin1'), 'IHDR');
  return { width: b.readUInt32BE(16), height: b.readUInt32BE(20), bytes: b };
}
// The status of GET `rawPath`, sent as it is (fetch would resolve the dots).
function rawStatus(url, rawPath) {
  const { hostname, port } = new URL(url);
  return new Promise((resolve, reject) => {
    http.get({ hostname, port, path: rawPath }, (res) => {
      res.resume();
      resolve(res.statusCode);
    }).on('error', reject);
  });
}
const frames = [...new Set(readFileSync(path.join(dir, 'trajectory.csv'), 'utf8').split('\n')
  .filter((l) => /^\d/.test(l)).map((l) => Number(l.split(',')[0])))];
const last = Math.max(...frames);

await check('oba render writes a PNG of the size asked for; two frames differ', async () => {
  const a = path.join(scratch, 'first.png');
  const b = path.join(scratch, 'last.png');
  let r = run('render', dir, '--frame', String(frames[0]), '--out', a, '--width', '320', '--height', '200');
  assert.equal(r.status, 0, r.stderr);
  r = run('render', dir, '--frame', String(last), '--out', b, '--width', '320', '--height', '200');
  assert.equal(r.status, 0, r.stderr);
  const first = pngSize(a);
  const second = pngSize(b);
  assert.deepEqual([first.width, first.height], [320, 200]);
  assert.deepEqual([second.width, second.height], [320, 200]);
  assert.ok(!first.bytes.equals(second.bytes), `frames ${frames[0]} and ${last} give the same image`);
  const c = path.join(scratch, 'see-through.png');
  r = run('render', dir, '--frame', String(frames[0]), '--out', c, '--width', '320', '--height', '200', '--see-through');
  assert.equal(r.status, 0, r.stderr);
  assert.ok(!pngSize(c).bytes.equals(first.bytes), '--see-through changes nothing');
});

await check('oba render refuses what it cannot draw, with the documented exit codes', async () => {
  const out = path.join(scratch, 'x.png');
  let r = run('render', path.join(scratch, 'no-such-folder'), '--frame', '0', '--out', out);
  assert.equal(r.status, 3, r.stderr);
  assert.match(r.stderr, /not a folder/);
  r = run('render', dir, '--frame', String(last + 1), '--out', out);
  assert.equal(r.status, 3, r.stderr);
  assert.match(r.stderr, new RegExp(`Frame ${last + 1} is not in the animation`));
  r = run('render', scratch, '--frame', '0', '--out', out);
  assert.equal(r.status, 3, r.stderr);
  assert.match(r.stderr, /no animation\.glb/);
  r = run('render', dir, '--frame', '0');
  assert.equal(r.status, 2, r.stderr);
  r = run('render', dir, '--frame', '0', '--out', out, '--static', 'glass');
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /--static/);
});

await check('oba view serves the viewer and the folder on localhost, and stops on Ctrl-C', async () => {
  // Its own process group, as a terminal's foreground job: Ctrl-C reaches
  // oba and the node server it runs alike.
  const child = spawn(oba, ['view', dir, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'], detached: true });
  let stdout = '';
  child.stdout.on('data', (d) => { stdout += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  try {
    const deadline = Date.now() + 15000;
    while (!/http:\/\/127\.0\.0\.1:\d+\//.test(stdout) && Date.now() < deadline) {
      await new Promise((r) => setTimeout(r, 50));
    }
    const url = /http:\/\/127\.0\.0\.1:\d+\//.exec(stdout)?.[0];
    assert.ok(url, `no URL printed: ${stdout}`);
    const page = await fetch(url);
    assert.equal(page.status, 200);
    assert.match(await page.text(), /oba viewer/);
    const glb = Buffer.from(await (await fetch(`${url}data/animation.glb`)).arrayBuffer());
    assert.ok(glb.equals(readFileSync(path.join(dir, 'animation.glb'))), 'the served .glb is not the file');
    // Nothing outside the folder and the viewer's own files.
    const outside = ['/data/../../CMakeLists.txt', '/data/%2e%2e/trajectory.csv', '/../viewer/serve.mjs', '/serve.mjs',
      '/node_modules/playwright-core/package.json', '/data/..%2f..%2fCMakeLists.txt'];
    for (const p of outside) assert.equal(await rawStatus(url, p), 404, p);
    assert.equal(await rawStatus(url, '/data/trajectory.csv'), 200);
  } finally {
    process.kill(-child.pid, 'SIGINT');
  }
  const { code, signal } = await exited;
  assert.equal(signal, null);
  assert.equal(code, 0);
});

rmSync(scratch, { recursive: true, force: true });
const failed = results.filter((r) => !r).length;
console.log(failed ? `${failed} of ${results.length} checks failed` : `all ${results.length} checks passed`);
process.exit(failed ? 1 : 0);
