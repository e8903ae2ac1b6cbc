// A small static HTTP server for the viewer, bound to localhost only.
//
//   node serve.mjs [--dir DIR] [--port P] [--until-stdin-closes]
//
// Serves the viewer (index.html, src/, and the two npm packages it imports) at
// / and the output folder DIR of `oba run` at /data/. `oba view DIR` runs it;
// render.mjs and the tests start it in-process through startServer(). Port 0
// (the default here) asks the system for a free port; the URL is printed on
// stdout as "oba view: serving DIR at http://127.0.0.1:P/". It stops on
// SIGINT, SIGTERM and SIGHUP, and with --until-stdin-closes also when its
// standard input ends: `oba view` passes a pipe that closes when oba ends,
// however it ends (src/cli/view_command.cpp).
//
// Only GET and HEAD are answered, and only for files below the two roots: a
// request that resolves outside them (../, symlinks aside) is a 404, so the
// server shows nothing else of the machine even to local processes.
import { createServer } from 'node:http';
import { stat, readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const viewerRoot = path.dirname(fileURLToPath(import.meta.url));

// What the page may load from the viewer folder: its own files and the ES
// module builds of three.js and uPlot (import map in index.html).
const viewerPrefixes = ['index.html', 'style.css', 'src/', 'node_modules/three/', 'node_modules/uplot/'];

const contentTypes = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.csv': 'text/csv; charset=utf-8',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.png': 'image/png',
};

// Maps a URL path to a file, or null when it is not one the server may show.
function resolveFile(urlPath, dataDir) {
  let rel;
  try {
    rel = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (rel.includes('\0')) return null;
  if (rel === '/' || rel === '') rel = '/index.html';
  if (rel.startsWith('/data/')) {
    if (!dataDir) return null;
    const file = path.resolve(dataDir, '.' + rel.slice('/data'.length));
    return file.startsWith(path.resolve(dataDir) + path.sep) ? file : null;
  }
  const file = path.resolve(viewerRoot, '.' + rel);
  const inside = path.relative(viewerRoot, file).split(path.sep).join('/');
  return viewerPrefixes.some((p) => inside === p || (p.endsWith('/') && inside.startsWith(p))) ? file : null;
}

// Starts the server; resolves to { server, url } once it listens.
export function startServer({ dataDir = null, port = 0, host = '127.0.0.1' } = {}) {
  const config = JSON.stringify({
    data: dataDir ? 'data/' : null,
    name: dataDir ? path.basename(path.resolve(dataDir)) : null,
  });
  const server = createServer(async (req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405, { Allow: 'GET, HEAD' }).end();
      return;
    }
    const urlPath = new URL(req.url, 'http://localhost').pathname;
    // The page asks the server which folder it serves; a viewer opened from any
    // other static server finds no config and offers drag and drop instead.
    if (urlPath === '/config.json') {
      res.writeHead(200, { 'Content-Type': 'application/json', 'Cache-Control': 'no-store' });
      res.end(req.method === 'HEAD' ? undefined : config);
      return;
    }
    const file = resolveFile(urlPath, dataDir);
    let body = null;
    if (file) {
      try {
        if ((await stat(file)).isFile()) body = await readFile(file);
      } catch {
        body = null;
      }
    }
    if (!body) {
      res.writeHead(404, { 'Content-Type': 'text/plain; charset=utf-8' }).end(`not found: ${urlPath}\n`);
      return;
    }
    res.writeHead(200, {
      'Content-Type': contentTypes[path.extname(file)] ?? 'application/octet-stream',
      'Content-Length': body.length,
      // Outputs change between runs: never let the browser show a stale one.
      'Cache-Control': 'no-store',
    });
    res.end(req.method === 'HEAD' ? undefined : body);
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      const { port: actual } = server.address();
      resolve({ server, url: `http://${host}:${actual}/` });
    });
  });
}

function usage(message) {
  console.error(`serve: ${message}\nusage: node serve.mjs [--dir DIR] [--port P] [--until-stdin-closes]`);
  process.exit(2);
}

async function main(args) {
  let dataDir = null;
  let port = 0;
  let untilStdinCloses = false;
  for (let i = 0; i < args.length; ++i) {
    if (args[i] === '--until-stdin-closes') untilStdinCloses = true;
    else if (args[i] === '--dir' && i + 1 < args.length) dataDir = args[++i];
    else if (args[i] === '--port' && i + 1 < args.length) port = Number(args[++i]);
    else usage(`unknown argument ${args[i]}`);
  }
  if (!Number.isInteger(port) || port < 0 || port > 65535) usage('--port must be an integer in [0, 65535]');
  if (dataDir) {
    const s = await stat(dataDir).catch(() => null);
    if (!s || !s.isDirectory()) {
      console.error(`serve: ${dataDir} is not a folder`);
      process.exit(3);
    }
  }
  let started;
  try {
    started = await startServer({ dataDir, port });
  } catch (e) {
    console.error(`serve: cannot listen on 127.0.0.1:${port}: ${e.message}`);
    process.exit(1);
  }
  console.log(`oba view: serving ${dataDir ? path.resolve(dataDir) : 'no folder (drop files on the page)'} at ${started.url}`);
  console.log('oba view: press Ctrl-C to stop');
  // Ctrl-C is how a viewing session ends: a normal exit, not a failure.
  let stopping = false;
  const stop = () => {
    if (stopping) return;  // Ctrl-C reaches node from the terminal and from oba
    stopping = true;
    started.server.close(() => process.exit(0));
    started.server.closeAllConnections();
  };
  for (const signal of ['SIGINT', 'SIGTERM', 'SIGHUP']) process.on(signal, stop);
  if (untilStdinCloses) {
    process.stdin.on('end', stop);
    process.stdin.on('error', stop);
    process.stdin.resume();
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  await main(process.argv.slice(2));
}
