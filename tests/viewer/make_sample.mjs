// Writes a small output folder in the format of `oba run --contacts`
// (docs/outputs.md) without running the simulator:
//
//   node make_sample.mjs DIR
//
// DIR/animation.glb, trajectory.csv, stats.csv and contacts.csv for a static
// floor, two boxes and a two-part compound moving on closed-form paths (a
// parabolic fall and a constant spin), 30 frames at 30 frames per second. The
// viewer tests use it when no `oba` executable is built, so that the viewer
// can be tested on its own (see CMakeLists.txt). The .glb has the layout of
// GltfRecorder (src/oba/io/gltf_recorder.h): one node per body named after it,
// with a mesh in body coordinates (a compound: one mesh, one primitive per
// part), one animation with LINEAR samplers at t = frame · frame_time, every
// value in glTF's axes, (x, y, z) -> (x, z, -y) (src/oba/io/gltf_axes.h),
// and the frame rate in the asset's extras.
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';

const frameRate = 30;
const frameTime = 1 / frameRate;
const frames = 31;  // frame 0 (the initial state) to frame 30

// Boxes of half extents h centred at c, in body coordinates.
const part = (h, c = [0, 0, 0]) => ({ h, c });
const bodies = [
  { name: 'floor', kind: 'static', parts: [part([2, 2, 0.1])], color: [0.55, 0.55, 0.6],
    pose: () => ({ x: [0, 0, -0.1], q: [1, 0, 0, 0] }) },
  { name: 'red box', kind: 'dynamic', parts: [part([0.25, 0.25, 0.25])], color: [0.8, 0.1, 0.1],
    pose: (t) => ({ x: [-0.6, 0, 1.5 - 5 * t * t], q: axisAngle([0, 0, 1], 3 * t) }) },
  { name: 'blue box, sliding', kind: 'dynamic', parts: [part([0.3, 0.2, 0.15])], color: [0.1, 0.2, 0.8],
    pose: (t) => ({ x: [0.5 + 1.2 * t, 0.4, 0.15], q: axisAngle([0, 0, 1], 2 * t) }) },
  { name: 'jack', kind: 'dynamic', parts: [part([0.4, 0.08, 0.08]), part([0.08, 0.08, 0.4])], color: [0.9, 0.7, 0.1],
    pose: (t) => ({ x: [0, -0.8, 1 + t], q: axisAngle([1, 1, 0], 4 * t) }) },
];

// Scene (z up) to glTF (y up) axes: the change of basis C of gltf_axes.h.
const toGltf = ([x, y, z]) => [x, z, -y];
const toGltfRotation = ([w, x, y, z]) => [x, z, -y, w];

function axisAngle(axis, angle) {
  const n = Math.hypot(...axis);
  const s = Math.sin(angle / 2) / n;
  return [Math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s];  // w, x, y, z
}

// --- Binary buffer with 4-byte aligned views -----------------------------
const chunks = [];
let byteLength = 0;
const bufferViews = [];
const accessors = [];
function addView(typed, target) {
  const bytes = Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength);
  const view = { buffer: 0, byteOffset: byteLength, byteLength: bytes.length };
  if (target) view.target = target;
  chunks.push(bytes);
  byteLength += bytes.length;
  const pad = (4 - (byteLength % 4)) % 4;
  if (pad) {
    chunks.push(Buffer.alloc(pad));
    byteLength += pad;
  }
  bufferViews.push(view);
  return bufferViews.length - 1;
}
function addAccessor(typed, type, componentType, target, withBounds) {
  const width = { SCALAR: 1, VEC3: 3, VEC4: 4 }[type];
  const accessor = { bufferView: addView(typed, target), componentType, count: typed.length / width, type };
  if (withBounds) {
    accessor.min = Array.from({ length: width }, (_, k) => Infinity);
    accessor.max = Array.from({ length: width }, (_, k) => -Infinity);
    for (let i = 0; i < typed.length; ++i) {
      accessor.min[i % width] = Math.min(accessor.min[i % width], typed[i]);
      accessor.max[i % width] = Math.max(accessor.max[i % width], typed[i]);
    }
  }
  accessors.push(accessor);
  return accessors.length - 1;
}

// A flat-shaded box: 4 vertices per face with the face normal.
function boxPrimitive({ h, c }, material) {
  const positions = [];
  const normals = [];
  const indices = [];
  for (let axis = 0; axis < 3; ++axis) {
    for (const sign of [-1, 1]) {
      const u = (axis + 1) % 3;
      const v = (axis + 2) % 3;
      const base = positions.length / 3;
      for (const [a, b] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
        const p = [0, 0, 0];
        p[axis] = sign * h[axis];
        p[u] = a * h[u];
        p[v] = b * h[v];
        positions.push(...toGltf([p[0] + c[0], p[1] + c[1], p[2] + c[2]]));
        const n = [0, 0, 0];
        n[axis] = sign;
        normals.push(...toGltf(n));
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
      else indices.push(base, base + 2, base + 1, base, base + 3, base + 2);
    }
  }
  return {
    attributes: {
      POSITION: addAccessor(new Float32Array(positions), 'VEC3', 5126, 34962, true),
      NORMAL: addAccessor(new Float32Array(normals), 'VEC3', 5126, 34962, false),
    },
    indices: addAccessor(new Uint16Array(indices), 'SCALAR', 5123, 34963, false),
    material,
  };
}

// --- The scene ------------------------------------------------------------
const materials = bodies.map((b) => ({
  name: b.name,
  pbrMetallicRoughness: { baseColorFactor: [...b.color, 1], metallicFactor: 0, roughnessFactor: 0.8 },
}));
const meshes = bodies.map((b, i) => ({ name: b.name, primitives: b.parts.map((p) => boxPrimitive(p, i)) }));
const samples = bodies.map((b) => {
  const out = [];
  let previous = null;
  for (let f = 0; f < frames; ++f) {
    const s = b.pose(f * frameTime);
    // Quaternion sign continuity, so that LINEAR interpolation takes the short way.
    if (previous && s.q.reduce((acc, v, k) => acc + v * previous.q[k], 0) < 0) s.q = s.q.map((v) => -v);
    out.push(s);
    previous = s;
  }
  return out;
});
const nodes = bodies.map((b, i) => ({
  name: b.name, mesh: i, translation: toGltf(samples[i][0].x), rotation: toGltfRotation(samples[i][0].q) }));
const times = addAccessor(Float32Array.from({ length: frames }, (_, f) => f * frameTime), 'SCALAR', 5126, undefined, true);
const channels = [];
const samplers = [];
bodies.forEach((b, i) => {
  if (b.kind === 'static') return;
  const translation = new Float32Array(samples[i].flatMap((s) => toGltf(s.x)));
  const rotation = new Float32Array(samples[i].flatMap((s) => toGltfRotation(s.q)));
  samplers.push({ input: times, output: addAccessor(translation, 'VEC3', 5126, undefined, false), interpolation: 'LINEAR' });
  channels.push({ sampler: samplers.length - 1, target: { node: i, path: 'translation' } });
  samplers.push({ input: times, output: addAccessor(rotation, 'VEC4', 5126, undefined, false), interpolation: 'LINEAR' });
  channels.push({ sampler: samplers.length - 1, target: { node: i, path: 'rotation' } });
});
const extras = { frame_time: frameTime, frame_rate: frameRate, first_frame: 0, frames, up_axis: 'scene +z is glTF +y' };
const gltf = {
  asset: { version: '2.0', generator: 'oba tests/viewer/make_sample.mjs', extras },
  scene: 0,
  // The scene's extras repeat the asset's: Blender keeps those (docs/outputs.md).
  scenes: [{ name: 'sample', nodes: nodes.map((_, i) => i), extras }],
  nodes,
  meshes,
  materials,
  accessors,
  bufferViews,
  buffers: [{ byteLength }],
  animations: [{ name: 'oba', channels, samplers }],
};

function glb(json, bin) {
  let jsonBytes = Buffer.from(JSON.stringify(json));
  jsonBytes = Buffer.concat([jsonBytes, Buffer.alloc((4 - (jsonBytes.length % 4)) % 4, 0x20)]);
  const header = Buffer.alloc(12);
  const total = 12 + 8 + jsonBytes.length + 8 + bin.length;
  header.writeUInt32LE(0x46546c67, 0);  // "glTF"
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(total, 8);
  const chunk = (type, bytes) => {
    const h = Buffer.alloc(8);
    h.writeUInt32LE(bytes.length, 0);
    h.writeUInt32LE(type, 4);
    return Buffer.concat([h, bytes]);
  };
  return Buffer.concat([header, chunk(0x4e4f534a, jsonBytes), chunk(0x004e4942, bin)]);
}

// --- Files ----------------------------------------------------------------
const dir = process.argv[2];
if (!dir) {
  console.error('usage: node make_sample.mjs DIR');
  process.exit(2);
}
mkdirSync(dir, { recursive: true });
writeFileSync(path.join(dir, 'animation.glb'), glb(gltf, Buffer.concat(chunks)));

const quote = (s) => (/[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s);
const trajectory = [`# oba-trajectory version=1 bodies=${bodies.length}`,
  'frame,time,body,name,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,px,py,pz,lx,ly,lz'];
for (let f = 0; f < frames; ++f) {
  bodies.forEach((b, i) => {
    const s = samples[i][f];
    trajectory.push([f, f * frameTime, i, quote(b.name), ...s.x, ...s.q, ...Array(12).fill(0)].join(','));
  });
}
writeFileSync(path.join(dir, 'trajectory.csv'), trajectory.join('\n') + '\n');

// Statistics that vary with the frame, so that a plot and its cursor show.
const stats = ['frame,time,seconds,close_pairs,critical_vertices,collisions,contacts,qps,rollbacks,position_iterations,' +
  'position_seconds,momentum_seconds,acceleration_seconds,kinetic_energy,potential_energy,warnings'];
for (let f = 1; f < frames; ++f) {
  const contacts = f < 15 ? 1 : 4 + (f % 3);
  const seconds = 0.002 + 0.0001 * f;
  stats.push([f, f * frameTime, seconds, 2 + (f % 4), 8, f === 15 ? 4 : 0, contacts, 3 + (f % 2), 0, 2,
    seconds * 0.5, seconds * 0.25, seconds * 0.2, 10 - 0.1 * f, 5 + 0.1 * f, 0].join(','));
}
writeFileSync(path.join(dir, 'stats.csv'), stats.join('\n') + '\n');

// The blue box resting on the floor: its four bottom corners, normal up from floor to box.
const contacts = ['frame,body_a,body_b,px,py,pz,nx,ny,nz'];
for (let f = 1; f < frames; ++f) {
  const x = samples[2][f].x;
  const [c, s] = [Math.cos(2 * f * frameTime), Math.sin(2 * f * frameTime)];
  for (const [dx, dy] of [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]]) {
    contacts.push([f, 'floor', quote('blue box, sliding'), x[0] + c * dx - s * dy, x[1] + s * dx + c * dy, 0, 0, 0, 1].join(','));
  }
}
writeFileSync(path.join(dir, 'contacts.csv'), contacts.join('\n') + '\n');
console.log(`make_sample: wrote ${dir}`);
