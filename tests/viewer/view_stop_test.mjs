// Every way of stopping `oba view` stops the Node.js server it runs:
//
//   node view_stop_test.mjs OBA
//
// For SIGTERM, SIGINT and SIGHUP sent to oba alone (not to its process
// group, as `kill PID` does), oba must exit 0 with its node child gone and
// the port closed; for SIGKILL, which oba cannot catch, the server must still
// stop within a few seconds, because its standard input, a pipe held by oba,
// closes.
//
// Exit codes: 0 pass, 1 fail, 77 skipped (the viewer's node_modules are absent).
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const [oba] = process.argv.slice(2);
if (!oba) {
  console.error('usage: node view_stop_test.mjs OBA');
  process.exit(2);
}
if (!existsSync(path.resolve(here, '../../viewer/node_modules/three'))) {
  console.log('SKIP: the viewer\'s npm packages are not installed (scripts/setup.sh installs them)');
  process.exit(77);
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// Whether something accepts connections on 127.0.0.1:port.
const listening = (port) => new Promise((resolve) => {
  const socket = net.connect({ host: '127.0.0.1', port }, () => { socket.destroy(); resolve(true); });
  socket.on('error', () => resolve(false));
});
// A process is gone when it no longer exists or is a zombie nobody reaped.
function gone(pid) {
  try {
    return readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].startsWith('Z');
  } catch {
    return true;
  }
}

// Starts `oba view` on a free port; resolves once it serves, with the port
// and the pid of its node child.
async function startView(dir) {
  const child = spawn(oba, ['view', dir, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '';
  let stderr = '';
  child.stdout.on('data', (d) => { stdout += d; });
  child.stderr.on('data', (d) => { stderr += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  const deadline = Date.now() + 15000;
  let port = null;
  while (port === null && Date.now() < deadline) {
    const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(stdout);
    if (m) port = Number(m[1]);
    else await sleep(50);
  }
  assert.ok(port, `oba view printed no URL: ${stdout} ${stderr}`);
  assert.ok(await listening(port), `nothing listens on port ${port}`);
  const children = readFileSync(`/proc/${child.pid}/task/${child.pid}/children`, 'utf8').trim().split(/\s+/);
  assert.equal(children.length, 1, `oba has children ${children}`);
  return { child, exited, port, node: Number(children[0]) };
}

const dir = mkdtempSync(path.join(os.tmpdir(), 'oba-view-stop-'));
let failed = 0;
for (const signal of ['SIGTERM', 'SIGINT', 'SIGHUP', 'SIGKILL']) {
  try {
    const view = await startView(dir);
    process.kill(view.child.pid, signal);
    const { code, signal: by } = await view.exited;
    if (signal === 'SIGKILL') {
      assert.equal(by, 'SIGKILL');
      const deadline = Date.now() + 5000;
      while (!gone(view.node) && Date.now() < deadline) await sleep(50);
    } else {
      // oba waits for node before it exits: both are gone at once.
      assert.deepEqual({ code, by }, { code: 0, by: null }, `oba view after ${signal}`);
    }
    assert.ok(gone(view.node), `node ${view.node} still runs after ${signal} to oba`);
    assert.equal(await listening(view.port), false, `port ${view.port} still open after ${signal} to oba`);
    console.log(`ok   ${signal} to oba stops the server`);
  } catch (e) {
    failed += 1;
    console.log(`FAIL ${signal}: ${e.stack ?? e}`);
  }
}
rmSync(dir, { recursive: true, force: true });
console.log(failed ? `${failed} of 4 checks failed` : 'all 4 checks passed');
process.exit(failed ? 1 : 0);
