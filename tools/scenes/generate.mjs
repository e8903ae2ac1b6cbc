// Writes the paper's scenes (Milenkovic & Schmidl 2001, section 4 and Table 2)
// into scenes/: node tools/scenes/generate.mjs [OUT_DIR]
// The JSON it writes is committed, so nothing else needs this script; it is
// kept so that the layouts can be changed and regenerated. Constants of
// section 4: g = 10, epsilon = 0.3 (0.7 hourglass), mu = 0.3 (0 hourglass),
// density 800 kg/m^3.
import { writeFileSync } from "node:fs";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const outDir = process.argv[2] ?? join(here, "..", "..", "scenes");
const FRAME = 1 / 30;
const wood = { name: "wood", friction: 0.3, restitution: 0.3, density: 800 };
const grey = [0.55, 0.55, 0.55];
const palette = [[0.85, 0.33, 0.1], [0.93, 0.69, 0.13], [0.47, 0.67, 0.19], [0.3, 0.75, 0.93],
                 [0.0, 0.45, 0.74], [0.49, 0.18, 0.56], [0.64, 0.08, 0.18], [0.85, 0.55, 0.35]];
const r6 = (v) => Math.round(v * 1e6) / 1e6;
const vec = (v) => v.map(r6);
const deg = (rad) => (rad * 180) / Math.PI;

// Quaternion helpers, [w, x, y, z].
const qAxis = (axis, rad) => {
  const n = Math.hypot(...axis), s = Math.sin(rad / 2);
  return [Math.cos(rad / 2), (axis[0] / n) * s, (axis[1] / n) * s, (axis[2] / n) * s];
};
const qMul = (a, b) => [
  a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
  a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
  a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
const qRot = (q, v) => {
  const p = qMul(qMul(q, [0, ...v]), [q[0], -q[1], -q[2], -q[3]]);
  return [p[1], p[2], p[3]];
};
const add = (a, b) => a.map((x, i) => x + b[i]);
const scale = (a, s) => a.map((x) => x * s);

function write(name, scene) {
  writeFileSync(join(outDir, `${name}.json`), JSON.stringify(scene, null, 1) + "\n");
  const n = scene.bodies.reduce((s, b) => s + (b.array ? b.array.count[0] * b.array.count[1] * b.array.count[2] : 1), 0);
  console.log(`${name}.json: ${n} bodies`);
}

const staticBox = (name, shape, position, orientation) => {
  const b = { name, kind: "static", shape, material: "wood", position: vec(position), color: grey };
  if (orientation) b.orientation = orientation;
  return b;
};

// Cubejam: 100 cubes of 0.5 m slide down a 10 degree channel 4 m wide and wind
// around staggered posts, like a river around rocks.
function cubejam() {
  const theta = (10 * Math.PI) / 180, t = Math.tan(theta);
  const surface = (x) => -t * x;  // floor surface height along the channel
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.25, 0.25, 0.25] },
    { name: "floor", type: "box", half_extents: [14, 2.6, 0.25] },
    { name: "side", type: "box", half_extents: [14, 0.1, 3] },
    { name: "end", type: "box", half_extents: [0.1, 2.6, 3] },
    { name: "post", type: "prism", sides: 8, radius: 0.45, half_height: 4 }];
  const tilt = { axis: [0, 1, 0], degrees: 10 };
  const n = [Math.sin(theta), 0, Math.cos(theta)];
  const onSlope = (s, up) => [s * Math.cos(theta) + up * n[0], 0, -s * Math.sin(theta) + up * n[2]];
  const bodies = [
    staticBox("floor", "floor", onSlope(2, -0.25), tilt),
    staticBox("side_south", "side", add(onSlope(2, 2.5), [0, -2.1, 0]), tilt),
    staticBox("side_north", "side", add(onSlope(2, 2.5), [0, 2.1, 0]), tilt),
    staticBox("end_top", "end", onSlope(-11, 2.5), tilt),
    staticBox("end_bottom", "end", onSlope(15, 2.5), tilt)];
  // Posts standing on the floor, alternating sides so the flow winds.
  [[-2, -1.0], [1.5, 1.0], [5, -1.0], [8.5, 1.0], [1.5, -1.9], [8.5, -1.9], [-2, 1.9], [5, 1.9]].forEach(([x, y], i) => {
    bodies.push(staticBox(`post${i}`, "post", [x, y, surface(x) + 3]));
  });
  // 5 x 4 x 5 cubes above the upper end, each row clear of the slope.
  let k = 0;
  for (let iz = 0; iz < 5; ++iz) for (let iy = 0; iy < 4; ++iy) for (let ix = 0; ix < 5; ++ix) {
    const x = -9.6 + 0.62 * ix, y = -0.93 + 0.62 * iy;
    const z = surface(x - 0.25) + 0.3 + 0.62 * iz;
    bodies.push({ name: `cube${k}`, shape: "cube", material: "wood", position: vec([x, y, z]),
                  orientation: { axis: [ix + 1, iy + 2, 3], degrees: ((k * 37) % 11) - 5 },
                  color: palette[k % palette.length] });
    ++k;
  }
  write("cubejam", {
    name: "cubejam",
    description: "The paper's Cubejam (section 4): 100 wooden cubes of 0.5 m slide down a channel 4 m wide tilted by 10 degrees and squeeze around eight staggered posts, like a winding river, until they jam against the lower end.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 1500, materials: [wood], shapes, bodies });
}

// Wall: 90 bricks (15 per course, 6 courses, running bond) hit by two blast waves.
function wall() {
  const shapes = [
    { name: "brick", type: "box", half_extents: [0.5, 0.25, 0.25] },
    { name: "ground", type: "box", half_extents: [20, 20, 0.5] }];
  const bodies = [staticBox("ground", "ground", [0, 0, -0.5])];
  let k = 0;
  for (let course = 0; course < 6; ++course) for (let i = 0; i < 15; ++i) {
    const x = -7.0 + 1.002 * i + (course % 2 ? 0.5 : 0);
    bodies.push({ name: `brick${k}`, shape: "brick", material: "wood", position: vec([x, 0, 0.25 + 0.5 * course]),
                  color: [0.62 + 0.08 * ((k * 7) % 3), 0.25 + 0.04 * ((k * 5) % 3), 0.18] });
    ++k;
  }
  write("wall", {
    name: "wall",
    description: "The paper's Wall (section 4): a wall of 90 wooden bricks of 1 x 0.5 x 0.5 m, 15 per course in running bond over 6 courses, is hit by a blast wave from the south at frame 30 and another from the north at frame 200, and collapses.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 600, materials: [wood], shapes, bodies,
    events: [
      { type: "blast", frame: 30, center: [-2, -1.5, 0.5], radius: 4, impulse: 2500 },
      { type: "blast", frame: 200, center: [3, 1.5, 0.5], radius: 4.5, impulse: 2500 }] });
}

// Jacks: 50 jacks of three crossed boxes dropped in random orientations into a bin.
function jacks() {
  const shapes = [
    { name: "jack", type: "compound", parts: [
      { type: "box", half_extents: [0.5, 0.1, 0.1] },
      { type: "box", half_extents: [0.1, 0.5, 0.1] },
      { type: "box", half_extents: [0.1, 0.1, 0.5] }] },
    { name: "ground", type: "box", half_extents: [4, 4, 0.5] },
    { name: "wall_x", type: "box", half_extents: [0.1, 4, 1] },
    { name: "wall_y", type: "box", half_extents: [3.9, 0.1, 1] }];
  const bodies = [
    staticBox("ground", "ground", [0, 0, -0.5]),
    staticBox("wall_west", "wall_x", [-3.6, 0, 1]), staticBox("wall_east", "wall_x", [3.6, 0, 1]),
    staticBox("wall_south", "wall_y", [0, -3.6, 1]), staticBox("wall_north", "wall_y", [0, 3.6, 1]),
    { name: "jack", shape: "jack", material: "wood", position: [-2.4, -2.4, 1.0], color: [0.85, 0.33, 0.1],
      array: { count: [5, 5, 2], spacing: [1.2, 1.2, 1.3], jitter: { position: 0.05, degrees: 180, seed: 8 } } }];
  write("jacks", {
    name: "jacks",
    description: "The paper's Jacks (section 4, Figure 8): 50 non-convex jacks, each three crossed wooden boxes of 1 x 0.2 x 0.2 m (150 convex parts), dropped in random orientations from a 5 x 5 x 2 grid into a square bin 7 m wide.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 1500, materials: [wood], shapes, bodies });
}

// Pendulum: 6 sticks linked end to end, the top one to the world, released horizontal.
function pendulum() {
  const shapes = [{ name: "stick", type: "box", half_extents: [0.5, 0.05, 0.05] }];
  const bodies = [], joints = [{ bodies: ["stick0"], point: [0, 0, 8] }];
  for (let i = 0; i < 6; ++i) {
    bodies.push({ name: `stick${i}`, shape: "stick", material: "wood", position: [0.5 + i, 0, 8], color: palette[i] });
    if (i > 0) joints.push({ bodies: [`stick${i - 1}`, `stick${i}`], point: [i, 0, 8] });
  }
  write("pendulum", {
    name: "pendulum",
    description: "The paper's Pendulum (section 4, section 3.3's links): 6 wooden sticks of 1 m linked end to end by joints, the first to the world at (0, 0, 8), released horizontal; nothing else to touch.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 1000, materials: [wood], shapes, bodies, joints });
}

// Hybrid: 100 small cubes fall fast onto thin walls and wedge between them.
function hybrid() {
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.05, 0.05, 0.05] },
    { name: "plate", type: "box", half_extents: [0.01, 1.2, 0.3] },
    { name: "ground", type: "box", half_extents: [2, 2, 0.25] }];
  const bodies = [staticBox("ground", "ground", [0, 0, -0.25])];
  for (let i = 0; i < 15; ++i) bodies.push(staticBox(`plate${i}`, "plate", [-0.98 + 0.14 * i, 0, 0.3]));
  bodies.push({ name: "cube", shape: "cube", material: "wood", position: [-0.9, -0.9, 2.5], color: [0.93, 0.69, 0.13],
                velocity: [0, 0, -4],
                array: { count: [10, 10, 1], spacing: [0.2, 0.2, 0], jitter: { position: 0.01, degrees: 45, seed: 3 } } });
  write("hybrid", {
    name: "hybrid",
    description: "The paper's Hybrid (sections 3.5 and 4): 100 wooden cubes of 10 cm thrown down at 4 m/s from 2.5 m onto 15 thin walls 2 cm thick and 12 cm apart; they arrive at about 8 m/s, more than their own size per frame, so each pair may bounce once by retroactive detection (c_max = 1, v_min = 0.5 m/s) before OBA takes over, and they get wedged between the walls.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 1500,
    solver: { hybrid: { c_max: 1, v_min: 0.5 } }, materials: [wood], shapes, bodies });
}

// Hourglass: 1000 frictionless spheres run through a 12-sided hourglass made of
// flat plates (each the convex hull of its inner face and an outer copy).
// The glass of inner apothem R and neck r holds a count^3 grid of spheres.
function hourglass(name = "hourglass", R = 1.0, r = 0.2, count = 10, frames = 2000) {
  const N = 12, thick = 0.05, tn = Math.tan(Math.PI / N);
  const zFloor = 0, zLow = 1.2, zNeck = zLow + (R - r), zHigh = zNeck + (R - r), zTop = zHigh + 1.6;
  // A plate facing +x whose inner face runs from apothem a0 at z0 to a1 at z1.
  const plate = (name, a0, z0, a1, z1) => {
    const d = [a1 - a0, z1 - z0], len = Math.hypot(...d);
    const nOut = [-d[1] / len, d[0] / len];  // outward (away from the axis)
    const nx = z0 > z1 ? nOut : [-nOut[0], -nOut[1]];
    const o = nx[0] >= 0 ? nx : [-nx[0], -nx[1]];
    const pts = [];
    for (const [a, z] of [[a0, z0], [a1, z1]]) for (const s of [-1, 1]) {
      pts.push([a, s * a * tn, z]);
      pts.push([a + thick * o[0], s * (a * tn + thick), z + thick * o[1]]);
    }
    return { name, type: "hull", points: pts.map(vec) };
  };
  const shapes = [
    { name: "ball", type: "sphere", radius: 0.05 },
    plate("lower_wall", R, zFloor, R, zLow), plate("lower_funnel", R, zLow, r, zNeck),
    plate("upper_funnel", r, zNeck, R, zHigh), plate("upper_wall", R, zHigh, R, zTop),
    { name: "base", type: "box", half_extents: [1.4, 1.4, 0.1] }];
  const glass = { name: "glass", friction: 0, restitution: 0.7, density: 800 };
  const bodies = [{ name: "base", kind: "static", shape: "base", material: "glass", position: [0, 0, -0.1], color: grey }];
  for (const part of ["lower_wall", "lower_funnel", "upper_funnel", "upper_wall"]) for (let i = 0; i < N; ++i) {
    bodies.push({ name: `${part}${i}`, kind: "static", shape: part, material: "glass", position: [0, 0, 0],
                  orientation: { axis: [0, 0, 1], degrees: r6((360 * i) / N) }, color: [0.7, 0.8, 0.9] });
  }
  const corner = r6(-0.06 * (count - 1));
  bodies.push({ name: "ball", shape: "ball", material: "glass", position: [corner, corner, zHigh + 0.2],
                color: [0.93, 0.69, 0.13],
                array: { count: [count, count, count], spacing: [0.12, 0.12, 0.12], jitter: { position: 0.005, seed: 1 } } });
  const description = name === "hourglass"
    ? `The paper's Hourglass (section 4): 1000 frictionless spheres of 10 cm (epsilon = 0.7, mu = 0) start in a 10 x 10 x 10 grid in the upper chamber of a 12-sided glass (inner apothem ${R} m, neck ${r} m, 45 degree funnels, 48 static plates) and run through the neck into the lower chamber.`
    : `A small Hourglass, the benchmark of the position loop on pressed sphere piles (docs/position-update.md): ${count ** 3} frictionless spheres of 10 cm (epsilon = 0.7, mu = 0) start in a ${count} x ${count} x ${count} grid in the upper chamber of a 12-sided glass (inner apothem ${R} m, neck ${r} m, 45 degree funnels, 48 static plates), land on the funnel together and pile up in it.`;
  write(name, {
    name, description,
    gravity: [0, 0, -10], frame_time: FRAME, frames, materials: [glass], shapes, bodies });
}

// Robot: a pool of 300 convex and non-convex bodies in a bin, and an animated
// arm (turning base, upper arm, forearm) with a claw (palm, two fingers) on
// keyframed paths computed here by inverse kinematics from wrist waypoints.
function robot() {
  const L1 = 3.2, L2 = 3.2, base = [-4.6, 0, 0], shoulder = [-4.6, 0, 1.4];
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.17, 0.17, 0.17] },
    { name: "jack", type: "compound", parts: [
      { type: "box", half_extents: [0.26, 0.05, 0.05] }, { type: "box", half_extents: [0.05, 0.26, 0.05] },
      { type: "box", half_extents: [0.05, 0.05, 0.26] }] },
    { name: "ell", type: "compound", parts: [
      { type: "box", half_extents: [0.2, 0.08, 0.06], position: [0, -0.08, 0] },
      { type: "box", half_extents: [0.06, 0.08, 0.18], position: [-0.14, -0.08, 0.1] }] },
    { name: "nut", type: "prism", sides: 6, radius: 0.24, half_height: 0.12 },
    { name: "ground", type: "box", half_extents: [8, 6, 0.5] },
    { name: "bin_x", type: "box", half_extents: [0.1, 3.3, 0.6] },
    { name: "bin_y", type: "box", half_extents: [3.2, 0.1, 0.6] },
    { name: "column", type: "box", half_extents: [0.3, 0.3, 0.65] },
    { name: "upper_arm", type: "box", half_extents: [L1 / 2, 0.15, 0.15] },
    { name: "forearm", type: "box", half_extents: [L2 / 2, 0.12, 0.12] },
    { name: "palm", type: "box", half_extents: [0.12, 0.35, 0.05] },
    { name: "finger", type: "box", half_extents: [0.04, 0.3, 0.3] }];
  const steel = { name: "steel", friction: 0.3, restitution: 0.3, density: 800 };
  const bodies = [
    staticBox("ground", "ground", [-1, 0, -0.5]),
    staticBox("bin_west", "bin_x", [-3.2, 0, 0.6]), staticBox("bin_east", "bin_x", [3.2, 0, 0.6]),
    staticBox("bin_south", "bin_y", [0, -3.2, 0.6]), staticBox("bin_north", "bin_y", [0, 3.2, 0.6])];
  // Four interleaved 5 x 5 x 3 arrays fill a 10 x 10 x 3 grid 0.6 m apart.
  [["cube", [0, 0]], ["jack", [0.6, 0]], ["ell", [0, 0.6]], ["nut", [0.6, 0.6]]].forEach(([shape, [dx, dy]], i) => {
    bodies.push({ name: shape, shape, material: "wood", position: [-2.7 + dx, -2.7 + dy, 0.32],
                  color: palette[i * 2], array: { count: [5, 5, 3], spacing: [1.2, 1.2, 0.6],
                                                  jitter: { degrees: 30, seed: 11 + i } } });
  });
  // Wrist waypoints (time s, position, claw opening 0..1), as an animator would set them.
  const way = [
    [0, [-2.6, 0, 3.6], 1], [2, [-1.2, -1.0, 2.6], 1], [4, [-0.6, -1.0, 1.0], 1], [6, [1.0, 0.4, 1.0], 1],
    [7, [1.0, 0.4, 1.0], 0], [9, [0.4, 0.6, 3.4], 0], [11, [-1.4, 1.8, 3.0], 0], [12, [-1.4, 1.8, 3.0], 1],
    [14, [0.4, 1.4, 1.0], 1], [16, [1.2, -1.4, 1.0], 1], [17.5, [-1.0, 0, 3.4], 1], [19.4, [-2.6, 0, 3.6], 1]];
  const smooth = (u) => u * u * (3 - 2 * u);
  const at = (t) => {
    let i = 0;
    while (i + 1 < way.length - 1 && way[i + 1][0] <= t) ++i;
    const [t0, p0, o0] = way[i], [t1, p1, o1] = way[i + 1];
    const u = smooth(Math.min(1, Math.max(0, (t - t0) / (t1 - t0))));
    return [p0.map((v, k) => v + u * (p1[k] - v)), o0 + u * (o1 - o0)];
  };
  const poses = (t) => {
    const [w, open] = at(t);
    const psi = Math.atan2(w[1] - shoulder[1], w[0] - shoulder[0]);
    const D = Math.hypot(w[0] - shoulder[0], w[1] - shoulder[1]), H = w[2] - shoulder[2];
    const c2 = Math.max(-1, Math.min(1, (D * D + H * H - L1 * L1 - L2 * L2) / (2 * L1 * L2)));
    const th2 = -Math.acos(c2);  // elbow up
    const th1 = Math.atan2(H, D) - Math.atan2(L2 * Math.sin(th2), L1 + L2 * Math.cos(th2));
    const yaw = qAxis([0, 0, 1], psi);
    const link = (from, len, elev) => {
      const dir = qRot(yaw, [Math.cos(elev), 0, Math.sin(elev)]);
      return [add(from, scale(dir, len / 2)), qMul(yaw, qAxis([0, 1, 0], -elev)), add(from, scale(dir, len))];
    };
    const [c1, q1, elbow] = link(shoulder, L1, th1);
    const [cf, qf, wrist] = link(elbow, L2, th1 + th2);
    const gap = 0.08 + 0.22 * open;
    return {
      column: [add(base, [0, 0, 0.65]), yaw], upper_arm: [c1, q1], forearm: [cf, qf],
      palm: [add(wrist, [0, 0, -0.05]), yaw],
      finger_a: [add(add(wrist, [0, 0, -0.4]), qRot(yaw, [gap + 0.04, 0, 0])), yaw],
      finger_b: [add(add(wrist, [0, 0, -0.4]), qRot(yaw, [-gap - 0.04, 0, 0])), yaw]};
  };
  const names = ["column", "upper_arm", "forearm", "palm", "finger_a", "finger_b"];
  const paths = names.map((n) => ({ name: n, interpolation: "catmull-rom", keyframes: [] }));
  for (let t = 0; t <= 19.4 + 1e-9; t += 0.2) {
    const p = poses(t);
    names.forEach((n, i) => paths[i].keyframes.push({ time: r6(t), position: vec(p[n][0]), orientation: vec(p[n][1]) }));
  }
  const shapeOf = { column: "column", upper_arm: "upper_arm", forearm: "forearm", palm: "palm", finger_a: "finger", finger_b: "finger" };
  names.forEach((n) => bodies.push({ name: n, kind: "animated", shape: shapeOf[n], material: "steel", path: n,
                                     color: [0.25, 0.27, 0.32] }));
  write("robot", {
    name: "robot",
    description: "The paper's Robot (section 4): a bin holds a pool of 300 wooden bodies (75 cubes, 75 hexagonal nuts, 75 non-convex jacks of three boxes and 75 non-convex L-blocks of two); an animated robot arm (a turning column, an upper arm and a forearm of 3.2 m) and a claw (a palm and two fingers) follow keyframed paths, computed by tools/scenes/generate.mjs from an animator's wrist waypoints, that plunge into the pool, sweep through it, grab, lift, carry and drop, twice. 306 bodies.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 580, materials: [wood, steel], shapes, paths, bodies });
}

// The efficiency experiment (section 4, Figure 9): 200 cubes, 9 per package.
// The scene holds the shaft and all 200 cubes at their package's place in a
// 3 x 3 layer; bench/scenes/efficiency_experiment.cpp releases them.
function efficiency() {
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.5, 0.5, 0.5] },
    { name: "floor", type: "box", half_extents: [3, 3, 0.25] },
    { name: "wall_x", type: "box", half_extents: [0.1, 1.9, 30] },
    { name: "wall_y", type: "box", half_extents: [1.8, 0.1, 30] }];
  const bodies = [staticBox("floor", "floor", [0, 0, -0.25]),
    staticBox("wall_west", "wall_x", [-1.8, 0, 30]), staticBox("wall_east", "wall_x", [1.8, 0, 30]),
    staticBox("wall_south", "wall_y", [0, -1.8, 30]), staticBox("wall_north", "wall_y", [0, 1.8, 30])];
  for (let k = 0; k < 200; ++k) {
    const pkg = Math.floor(k / 9), j = k % 9;
    bodies.push({ name: `cube${k}`, shape: "cube", material: "wood",
                  position: vec([-1.12 + 1.12 * (j % 3) + 0.02 * ((k * 7) % 3 - 1), -1.12 + 1.12 * Math.floor(j / 3),
                                 1.2 + 1.6 * pkg]),
                  orientation: { axis: [1 + (k % 3), 2, 3 + (k % 5)], degrees: ((k * 13) % 9) - 4 },
                  color: palette[pkg % palette.length] });
  }
  write("efficiency", {
    name: "efficiency",
    description: "The efficiency experiment of section 4 (Figure 9): 200 wooden cubes of 1 m in 23 packages of nine (the last of two), 3 x 3 per package, over a shaft 3.4 m wide. Run as a scene, all fall at once; bench/scenes/efficiency_experiment.cpp releases package k at frame 10 k, 1.2 m above the highest cube, as the paper did.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 300, materials: [wood], shapes, bodies });
}

// Pile-1000: 1000 cubes of 0.5 m dropped into a box, the crowded scene of
// issue #18 (docs/results.md). A 10 x 10 x 10 block, every second layer
// shifted by 0.1 m and each cube tilted a little so that the layers do not
// land as columns, falls into a box 7.2 m wide with walls 4 m tall.
// src/cli/pile_scene.cpp makes the same recipe at any number of cubes
// (`oba bench pile --cubes N`): tests/cli/pile_scene_test.cpp checks that
// at 1000 it writes this scene's file byte for byte, so change both.
function pile1000() {
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.25, 0.25, 0.25] },
    { name: "ground", type: "box", half_extents: [4, 4, 0.5] },
    { name: "wall_x", type: "box", half_extents: [0.1, 3.8, 2] },
    { name: "wall_y", type: "box", half_extents: [3.7, 0.1, 2] }];
  const bodies = [
    staticBox("ground", "ground", [0, 0, -0.5]),
    staticBox("wall_west", "wall_x", [-3.7, 0, 2]), staticBox("wall_east", "wall_x", [3.7, 0, 2]),
    staticBox("wall_south", "wall_y", [0, -3.7, 2]), staticBox("wall_north", "wall_y", [0, 3.7, 2])];
  let k = 0;
  for (let iz = 0; iz < 10; ++iz) for (let iy = 0; iy < 10; ++iy) for (let ix = 0; ix < 10; ++ix) {
    const shift = iz % 2 ? 0.1 : -0.1;
    const x = -2.925 + 0.65 * ix + shift, y = -2.925 + 0.65 * iy + shift, z = 0.6 + 0.65 * iz;
    bodies.push({ name: `cube${k}`, shape: "cube", material: "wood", position: vec([x, y, z]),
                  orientation: { axis: [ix + 1, iy + 2, iz + 3], degrees: ((k * 37) % 11) - 5 },
                  color: palette[k % palette.length] });
    ++k;
  }
  write("pile-1000", {
    name: "pile-1000",
    description: "A crowded pile (issue #18): 1000 wooden cubes of 0.5 m in a 10 x 10 x 10 block, every second layer shifted by 0.1 m and each cube tilted by up to 5 degrees, are dropped from 0.35 m up into a box 7.2 m wide with walls 4 m tall, where they pile up and come to rest.",
    gravity: [0, 0, -10], frame_time: FRAME, frames: 600, materials: [wood], shapes, bodies });
}

// Piles: small piles of 10 mixed bodies (cubes, slabs, hexagonal and triangular prisms) on
// one floor, 4 m apart on a grid, each stacked with 2 cm gaps so that it
// settles within two seconds: the benchmark of islands and sleeping
// (docs/frame-loop.md). One pile alone is its counterpart.
function piles(name, nx, ny) {
  const shapes = [
    { name: "cube", type: "box", half_extents: [0.2, 0.2, 0.2] },
    { name: "slab", type: "box", half_extents: [0.35, 0.15, 0.08] },
    { name: "wedge", type: "prism", sides: 3, radius: 0.22, half_height: 0.1 },
    { name: "prism", type: "prism", sides: 6, radius: 0.2, half_height: 0.12 },
    { name: "floor", type: "box", half_extents: [2 * nx + 1, 2 * ny + 1, 0.25] }];
  const bodies = [staticBox("floor", "floor", [0, 0, -0.25])];
  // One pile, 2 cm between layers: four cubes, two slabs across them, then
  // a hexagonal prism, a cube, a triangular prism and a hexagonal prism.
  // The cubes stand 4 cm apart, so that turned by up to 3 degrees (their
  // corners reach 0.2 (cos 3° + sin 3°) = 0.2102 m out) they start apart:
  // the loader refuses any overlap at the start (docs/scene-format.md).
  const layout = [["cube", -0.22, -0.22, 0.21], ["cube", 0.22, -0.22, 0.21], ["cube", -0.22, 0.22, 0.21],
                  ["cube", 0.22, 0.22, 0.21], ["slab", 0.0, -0.22, 0.5], ["slab", 0.0, 0.22, 0.5],
                  ["prism", 0.0, 0.0, 0.72], ["cube", 0.0, 0.0, 1.06], ["wedge", 0.0, 0.0, 1.38],
                  ["prism", 0.0, 0.0, 1.62]];
  for (let py = 0; py < ny; ++py) {
    for (let px = 0; px < nx; ++px) {
      const pile = py * nx + px, cx = 4 * (px - (nx - 1) / 2), cy = 4 * (py - (ny - 1) / 2);
      layout.forEach(([shape, x, y, z], k) => {
        bodies.push({ name: `pile${pile}_${k}`, shape, material: "wood", position: vec([cx + x, cy + y, z + 0.03]),
                      orientation: { axis: [0, 0, 1], degrees: ((k * 17 + pile * 7) % 7) - 3 },
                      color: palette[(pile + k) % palette.length] });
      });
    }
  }
  const count = nx * ny;
  write(name, {
    name,
    description: count === 1
      ? "One pile of the Many-piles scene alone: 10 mixed wooden bodies (cubes, slabs, hexagonal and triangular prisms) stacked 2 cm apart on a floor, where they settle and sleep."
      : `${count} separate piles of 10 mixed wooden bodies (cubes, slabs, hexagonal and triangular prisms), 4 m apart on a ${nx} x ${ny} grid on one floor: each pile is an island of its own, solved apart (in parallel) and put to sleep once at rest.`,
    gravity: [0, 0, -10], frame_time: FRAME, frames: 150, materials: [wood], shapes, bodies });
}

cubejam(); wall(); jacks(); pendulum(); hybrid(); hourglass(); hourglass("sphere-funnel", 0.5, 0.1, 6, 60); robot(); efficiency(); pile1000();
piles("many-piles", 5, 4); piles("one-pile", 1, 1);
