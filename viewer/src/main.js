// The viewer page: loads an output folder of `oba run` (served by `oba view`)
// or dropped files, and wires the 3D view, the playback controls and the
// statistics plot together.
//
// URL parameters: frame=K shows scene frame K first; still=1 shows the canvas
// alone (what `oba render` screenshots), its camera fitted to the moving
// bodies at that frame; static=auto|see-through|opaque|hidden says how static
// bodies are drawn (seethrough=1 is static=see-through). window.oba exposes the state for
// render.mjs and the tests: state ('loading' | 'ready' | 'error' | 'empty'),
// frame (the scene frame on show), index (its key), frameCount, frameRate,
// playing, contactsShown, messages ({kind, text}), and setFrame(frame),
// play(), pause(), setLayer(layer) (SceneView.setLayer, for the tests).
import { SceneView } from './scene_view.js';
import { StatsChart } from './stats_chart.js';
import { Player } from './player.js';
import { parseTable } from './csv.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const still = params.get('still') === '1';
if (still) document.body.classList.add('still');

const api = { state: 'loading', messages: [], frame: 0, frameCount: 0, frameRate: 0, playing: false };
window.oba = api;

// --- Messages -------------------------------------------------------------
function clearMessages() {
  $('messages').replaceChildren();
  api.messages = [];
}
function message(kind, text) {
  const div = document.createElement('div');
  div.className = `message ${kind}`;
  div.textContent = text;
  $('messages').appendChild(div);
  api.messages.push({ kind, text });
}
// A failure that leaves nothing to show: said in the middle of the view
// (not in the banner too).
function fatal(text) {
  const box = $('viewport-message');
  box.textContent = text;
  box.className = 'error';
  api.messages.push({ kind: 'error', text });
  api.state = 'error';
  api.error = text;
}
function hint(text) {
  const box = $('viewport-message');
  box.textContent = text;
  box.className = '';
}

// --- Views ----------------------------------------------------------------
let view = null;
try {
  view = new SceneView($('viewport'));
} catch (e) {
  fatal(`This browser cannot draw 3D graphics (WebGL): ${e.message ?? e}`);
}
const chart = new StatsChart($('stats-plot'), $('stats-readout'));
const player = new Player(showIndex);
player.onPlayingChange = (playing) => {
  api.playing = playing;
  $('play').textContent = playing ? 'Pause' : 'Play';
};

function showIndex(index) {
  if (!view) return;
  view.showFrame(index);
  const frame = view.frameNumber(index);
  const last = view.frameNumber(view.frameCount - 1);
  api.frame = frame;
  api.index = index;
  api.contactsShown = view.contactsShown;
  $('scrub').value = String(index);
  $('frame-counter').textContent = `Frame ${frame} / ${last}`;
  $('time-counter').textContent = view.frameRate > 0 ? `${(frame / view.frameRate).toFixed(3)} s` : '';
  chart.setFrame(frame);
  updateBodyLabel();
}

// The name and position of the body under the mouse, kept up to date as
// the frames change beneath a resting pointer.
let pointer = null;
function updateBodyLabel() {
  const label = $('body-label');
  const body = pointer && view ? view.bodyAt(pointer.x, pointer.y) : null;
  if (!body) {
    label.classList.add('hidden');
    return;
  }
  const box = $('viewport').getBoundingClientRect();
  label.textContent = `${body.name}  (${body.x.map((c) => c.toFixed(3)).join(', ')}) m`;
  label.style.left = `${pointer.x - box.left + 14}px`;
  label.style.top = `${pointer.y - box.top + 14}px`;
  label.classList.remove('hidden');
}
$('viewport').addEventListener('pointermove', (e) => {
  pointer = { x: e.clientX, y: e.clientY };
  updateBodyLabel();
});
$('viewport').addEventListener('pointerleave', () => {
  pointer = null;
  updateBodyLabel();
});

api.setFrame = (frame) => {
  const index = view ? view.frameNumbers.indexOf(frame) : -1;
  if (index < 0) return false;
  player.pause();
  player.seek(index);
  return true;
};
api.play = () => player.play();
api.setLayer = (layer) => view?.setLayer(layer);
api.pause = () => player.pause();

// --- Controls -------------------------------------------------------------
$('play').onclick = () => player.toggle();
$('back').onclick = () => player.step(-1);
$('forward').onclick = () => player.step(1);
$('first').onclick = () => { player.pause(); player.seek(0); };
$('last').onclick = () => { player.pause(); player.seek(player.count - 1); };
$('scrub').oninput = (e) => { player.pause(); player.seek(Number(e.target.value)); };
$('speed').onchange = (e) => { player.speed = Number(e.target.value); if (player.playing) player.restartClock(); };
const updateContactToggles = () => view?.setContactVisibility({ points: $('show-points').checked, normals: $('show-normals').checked });
$('show-points').onchange = updateContactToggles;
const STATIC_MODES = ['auto', 'see-through', 'opaque', 'hidden'];
const askedMode = params.get('seethrough') === '1' ? 'see-through' : params.get('static');
$('static-mode').value = STATIC_MODES.includes(askedMode) ? askedMode : 'auto';
$('static-mode').onchange = () => view?.setStaticMode($('static-mode').value);
view?.setStaticMode($('static-mode').value);
$('show-normals').onchange = updateContactToggles;
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
  // A menu's own keys choose its entries (the static menu), not frames.
  if (e.target instanceof HTMLSelectElement) return;
  const keys = { ' ': () => player.toggle(), ArrowLeft: () => player.step(-1), ArrowRight: () => player.step(1),
    Home: () => $('first').onclick(), End: () => $('last').onclick() };
  if (keys[e.key]) {
    keys[e.key]();
    e.preventDefault();
  }
});

// --- Loading --------------------------------------------------------------
// files: { glb: {name, data: ArrayBuffer} | {name, missing}, stats, contacts }
// where stats and contacts are {name, text} or {name, missing} or undefined.
async function show(files, sourceLabel) {
  clearMessages();
  api.state = 'loading';
  player.pause();
  $('source').textContent = sourceLabel;
  if (!view) {
    fatal('This browser cannot draw 3D graphics (WebGL), so the animation cannot be shown.');
    return;
  }
  if (!files.glb || files.glb.missing) {
    fatal(files.glb?.missing ?? 'No animation.glb: drop the .glb that `oba run` wrote (with stats.csv and contacts.csv if you like).');
    return;
  }
  let info;
  try {
    info = await view.load(files.glb.data, files.glb.name);
  } catch (e) {
    fatal(`Cannot show ${files.glb.name}: ${e.message}`);
    return;
  }
  $('viewport-message').className = 'hidden';
  $('scrub').max = String(info.frames - 1);
  $('source').textContent = `${sourceLabel} — ${info.bodies} bodies, ${info.frames} frames` +
    (info.frameRate > 0 ? ` at ${+info.frameRate.toFixed(3)} fps` : '');
  api.frameCount = info.frames;
  api.frameRate = info.frameRate;

  chart.clear();
  if (!files.stats || files.stats.missing) {
    message('note', files.stats?.missing ?? 'No stats.csv: the statistics plot is empty.');
  } else {
    try {
      chart.setTable(parseTable(files.stats.text, { file: files.stats.name, required: ['frame'] }));
    } catch (e) {
      message('warning', `Statistics not shown: ${e.message}`);
    }
  }

  view.setContacts(null);
  const haveContacts = files.contacts && !files.contacts.missing;
  $('show-points').disabled = $('show-normals').disabled = !haveContacts;
  if (files.contacts?.missing) message('note', files.contacts.missing);
  if (haveContacts) {
    try {
      view.setContacts(parseTable(files.contacts.text,
        { file: files.contacts.name, required: ['frame', 'px', 'py', 'pz', 'nx', 'ny', 'nz'] }));
      updateContactToggles();
    } catch (e) {
      message('warning', `Contacts not shown: ${e.message}`);
    }
  }

  player.reset(info.frames, info.frameRate);
  const wanted = params.get('frame');
  if (wanted !== null && !api.setFrame(Number(wanted))) {
    fatal(`Frame ${wanted} is not in the animation: it has frames ${view.frameNumber(0)} to ${view.frameNumber(info.frames - 1)}.`);
    return;
  }
  // A still frames the bodies where they are at its frame.
  if (still) view.frameCamera(view.frameIndex);
  // Ready once the frame has been drawn on screen.
  requestAnimationFrame(() => requestAnimationFrame(() => { api.state = 'ready'; }));
}

// Fetches one file of the served folder: {name, data|text} or {name, missing}.
async function fetchFile(base, name, kind, missingText) {
  let response;
  try {
    response = await fetch(base + name, { cache: 'no-store' });
  } catch (e) {
    return { name, missing: `Could not reach the server for ${name}: ${e.message}. Is \`oba view\` still running?` };
  }
  if (response.status === 404) return { name, missing: missingText };
  if (!response.ok) return { name, missing: `${name}: the server answered ${response.status} ${response.statusText}` };
  return kind === 'binary' ? { name, data: await response.arrayBuffer() } : { name, text: await response.text() };
}

async function loadServedFolder() {
  let config = null;
  try {
    const r = await fetch('config.json', { cache: 'no-store' });
    if (r.ok) config = await r.json();
  } catch {
    config = null;
  }
  if (!config?.data) {
    hint('Drop animation.glb (and stats.csv, contacts.csv) here, or use “Open files…”.\n' +
      'Or run `oba view DIR` on the folder that `oba run SCENE --out DIR` wrote.');
    api.state = 'empty';
    return;
  }
  const folder = config.name ?? 'the output folder';
  const [glb, stats, contacts] = await Promise.all([
    fetchFile(config.data, 'animation.glb', 'binary',
      `There is no animation.glb in ${folder}. It is what \`oba run SCENE --out DIR\` writes: is this the right folder?`),
    fetchFile(config.data, 'stats.csv', 'text', `No stats.csv in ${folder}: the statistics plot is empty.`),
    fetchFile(config.data, 'contacts.csv', 'text',
      `No contacts.csv in ${folder}: \`oba run --contacts\` writes the contact points and normals.`),
  ]);
  await show({ glb, stats, contacts }, folder);
}

// Sorts dropped files by what they hold, not only by their names.
async function loadDropped(fileList) {
  const files = {};
  const ignored = [];
  for (const file of fileList) {
    if (file.name.toLowerCase().endsWith('.glb')) {
      files.glb = { name: file.name, data: await file.arrayBuffer() };
    } else if (file.name.toLowerCase().endsWith('.csv')) {
      const text = await file.text();
      const header = text.split('\n').find((l) => !l.startsWith('#')) ?? '';
      if (/\bbody_a\b/.test(header)) files.contacts = { name: file.name, text };
      else if (/\b(qps|contacts|close_pairs)\b/.test(header)) files.stats = { name: file.name, text };
      else ignored.push(file.name);
    } else {
      ignored.push(file.name);
    }
  }
  await show(files, [...fileList].map((f) => f.name).join(', '));
  if (ignored.length) message('note', `Not used: ${ignored.join(', ')} (the viewer reads the .glb, stats.csv and contacts.csv).`);
}

let dragDepth = 0;
window.addEventListener('dragenter', (e) => { e.preventDefault(); ++dragDepth; $('drop-overlay').classList.remove('hidden'); });
window.addEventListener('dragleave', () => { if (--dragDepth <= 0) $('drop-overlay').classList.add('hidden'); });
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop-overlay').classList.add('hidden');
  if (e.dataTransfer?.files?.length) loadDropped(e.dataTransfer.files);
});
$('file-input').onchange = (e) => { if (e.target.files.length) loadDropped(e.target.files); };

loadServedFolder();
