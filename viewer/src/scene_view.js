// The 3D view: the bodies of animation.glb posed at one frame, lit, over a
// ground grid, with the frame's contact points and normals on request.
//
// Coordinates. The scene is z-up; glTF and three.js are y-up. The .glb is
// written in glTF's axes, (x, y, z) -> (x, z, -y) (docs/outputs.md), so the
// loaded scene is upright here as it is. What the viewer adds in scene
// coordinates (the grid on the plane z = 0, the contacts of contacts.csv) goes
// into `sceneFrame`, a group that makes the same change of axes.
//
// Frames. The animation has one key per frame at t = frame · frame_time with
// LINEAR samplers; the view only ever shows key times, so what it draws at a
// frame is exactly the recorded pose, never an interpolation.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export class SceneView {
  // Throws when the browser cannot create a WebGL context.
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe8ecf0);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
    this.camera.up.set(0, 1, 0);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    // Which walls hide the bodies depends on where the camera is.
    this.controls.addEventListener('end', () => {
      if (this.staticMode === 'auto') {
        this.updateStaticLook();
        this.render();
      }
    });

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x606070, 1.6));
    this.sun = new THREE.DirectionalLight(0xffffff, 2.2);
    this.sun.castShadow = true;
    this.sun.shadow.mapSize.set(2048, 2048);
    this.scene.add(this.sun, this.sun.target);

    this.sceneFrame = new THREE.Group();
    this.sceneFrame.rotation.x = -Math.PI / 2;
    this.scene.add(this.sceneFrame);
    this.contacts = null;  // { byFrame: Map(frame -> [row]), points, normals }
    this.showContactPoints = true;
    this.showContactNormals = true;

    this.staticMode = 'auto';  // setStaticMode
    this.layer = 'all';        // setLayer
    this.model = null;
    this.mixer = null;
    this.keyTimes = new Float32Array([0]);
    this.frameRate = 0;
    this.frameNumbers = [0];

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  // Parses a .glb and shows it at its first frame. Throws an Error with a
  // message for people on anything that is not a usable animation.
  async load(arrayBuffer, fileName) {
    const bytes = new Uint8Array(arrayBuffer);
    const magic = String.fromCharCode(...bytes.subarray(0, 4));
    if (bytes.length < 12 || magic !== 'glTF') {
      throw new Error(`${fileName} is not a glTF binary file (it does not start with "glTF"; ${bytes.length} bytes)`);
    }
    let gltf;
    try {
      gltf = await new GLTFLoader().parseAsync(arrayBuffer, '');
    } catch (e) {
      throw new Error(`${fileName} could not be read as glTF 2.0: ${e.message ?? e}`);
    }
    const meshes = [];
    gltf.scene.traverse((o) => {
      if (o.isMesh) {
        o.castShadow = true;
        o.receiveShadow = true;
        meshes.push(o);
      }
    });
    if (meshes.length === 0) throw new Error(`${fileName} holds no meshes: there is nothing to show`);

    if (this.model) this.scene.remove(this.model);
    this.model = gltf.scene;
    this.scene.add(this.model);
    // A body is a node with a mesh (docs/outputs.md).
    this.bodyCount = (gltf.parser.json.nodes ?? []).filter((n) => n.mesh !== undefined).length;

    // One key per frame. The frame rate is in the asset's extras; without it,
    // the spacing of the keys is the frame time.
    const clip = gltf.animations[0];
    const extras = gltf.asset?.extras ?? {};
    this.mixer = null;
    this.keyTimes = new Float32Array([0]);
    if (clip && clip.tracks.length > 0) {
      this.keyTimes = clip.tracks.reduce((a, t) => (t.times.length > a.length ? t.times : a), clip.tracks[0].times);
      this.mixer = new THREE.AnimationMixer(this.model);
      this.action = this.mixer.clipAction(clip);
      this.action.setLoop(THREE.LoopOnce, 1);
      this.action.clampWhenFinished = true;
      // The view sets the time itself (setPose); the mixer never advances it.
      this.action.paused = true;
      this.action.play();
    }
    const declared = Number(extras.frame_rate ?? extras.oba?.frame_rate);
    this.frameRate = declared > 0 ? declared
      : this.keyTimes.length > 1 ? 1 / (this.keyTimes[1] - this.keyTimes[0]) : 0;
    this.frameNumbers = Array.from(this.keyTimes, (t) => (this.frameRate > 0 ? Math.round(t * this.frameRate) : 0));

    // Moving bodies are the ones the animation moves (dynamic and animated);
    // static bodies are the rest. Static materials are their own copies (glTF
    // materials are shared by colour), so that making a wall see-through
    // leaves moving bodies of the same colour alone.
    const moved = new Set((clip?.tracks ?? []).map((t) => t.name.split('.')[0]));
    const bodies = this.model.children.filter((node) => node.isMesh || node.children.length > 0);
    this.movingBodies = bodies.filter((node) => moved.has(node.name));
    this.staticBodies = bodies.filter((node) => !moved.has(node.name)).map((node) => {
      const meshes = [];
      node.traverse((o) => {
        if (!o.isMesh) return;
        o.material = o.material.clone();
        meshes.push(o);
      });
      return { node, meshes, hides: false };
    });
    this.staticMeshes = this.staticBodies.flatMap((b) => b.meshes);
    this.originalMaterials = new Map();
    this.applyLayer();

    this.showFrame(0);
    this.frameCamera();
    return { frames: this.keyTimes.length, frameRate: this.frameRate, bodies: this.bodyCount };
  }

  get frameCount() {
    return this.keyTimes.length;
  }

  // Scene frame number of the k-th key (frame 0 is the initial state).
  frameNumber(k) {
    return this.frameNumbers[k] ?? 0;
  }

  showFrame(k) {
    this.frameIndex = Math.max(0, Math.min(this.keyTimes.length - 1, k));
    this.setPose(this.frameIndex);
    this.updateContacts();
    if (this.staticMode === 'auto') this.updateStaticLook();
    this.render();
  }

  // Poses the bodies at key k: the recorded pose itself (an interpolant
  // evaluated at a key time returns that key's value).
  setPose(k) {
    if (!this.mixer) return;
    this.action.time = this.keyTimes[k];
    this.mixer.update(0);
  }

  // The bounding box of the moving bodies at key k (of all bodies when none
  // moves, as in a scene of static bodies alone).
  boundsAt(k) {
    this.setPose(k);
    this.model.updateMatrixWorld(true);
    const box = new THREE.Box3();
    for (const node of this.movingBodies.length > 0 ? this.movingBodies : this.model.children) box.expandByObject(node);
    return box;
  }

  // Camera, grid and shadow box fitted to the moving bodies: a floor or a
  // shaft many times their size should not shrink them to a few pixels.
  // With `frame` (a key), to the bodies at that key, as a still wants it;
  // otherwise to where they go over the whole animation (up to 60 keys
  // sampled evenly), or to the first key alone when that is more than twice
  // as large, as when bodies fly off: the scene as set up should stay in view.
  frameCamera(frame) {
    let box;
    if (frame !== undefined) {
      box = this.boundsAt(frame);
    } else {
      const first = this.boundsAt(0);
      const all = first.clone();
      const last = this.keyTimes.length - 1;
      const samples = Math.min(last, 60);
      for (let i = 1; i <= samples; ++i) all.union(this.boundsAt(Math.round((i * last) / samples)));
      const diagonal = (b) => b.getSize(new THREE.Vector3()).length();
      box = diagonal(all) <= 2 * diagonal(first) ? all : first;
    }
    this.setPose(this.frameIndex ?? 0);
    const size = box.getSize(new THREE.Vector3());
    const center = box.getCenter(new THREE.Vector3());
    const radius = Math.max(0.5 * size.length(), 1e-3);

    if (this.grid) this.sceneFrame.remove(this.grid);
    // Cells of a round size: a tenth of the scene's extent, rounded to 10^n.
    const extent = Math.max(size.x, size.z, 1e-3);
    const cell = 10 ** Math.round(Math.log10(extent / 10));
    const cells = 2 * Math.ceil((extent * 0.75) / cell) + 2;
    this.grid = new THREE.GridHelper(cells * cell, cells, 0x707880, 0xb0b8c0);
    // The grid helper lies in y = 0; in the z-up frame that is the plane y = 0,
    // so turn it onto z = 0, lifted a hair so that a floor at z = 0 does not hide it.
    this.grid.rotation.x = Math.PI / 2;
    this.grid.position.set(Math.round(center.x / cell) * cell, -Math.round(center.z / cell) * cell, 1e-3 * extent);
    this.sceneFrame.add(this.grid);

    // Looking from the front right, above: scene direction (1, -1.6, 0.9),
    // from as near as keeps every corner of the box inside the view, with a
    // margin of a tenth of the view on each side.
    const dir = new THREE.Vector3(1, 0.9, 1.6).normalize();
    const distance = this.fitDistance(box, center, dir, 0.8);
    this.camera.position.copy(center).addScaledVector(dir, distance);
    this.camera.near = Math.max(distance - 2 * radius, distance / 100);
    this.camera.far = (distance + radius) * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();

    this.sun.position.copy(center).add(new THREE.Vector3(0.5, 2, 0.8).multiplyScalar(radius * 2));
    this.sun.target.position.copy(center);
    const s = this.sun.shadow.camera;
    s.left = s.bottom = -radius * 1.5;
    s.right = s.top = radius * 1.5;
    s.near = radius * 0.1;
    s.far = radius * 6;
    s.updateProjectionMatrix();
    this.contactScale = radius * 0.08;
    this.updateContacts();
    this.updateStaticLook();
    this.render();
  }

  // The distance along `dir` from `center` at which the camera sees all of
  // `box` within the central `share` of the view, both ways. A corner at
  // offset c from the centre is at depth distance − c·dir; it is in view when
  // its offsets across and up are within depth · tan(half angle) · share.
  fitDistance(box, center, dir, share) {
    const up = new THREE.Vector3(0, 1, 0);
    const right = new THREE.Vector3().crossVectors(up, dir).normalize();
    const across = new THREE.Vector3().crossVectors(dir, right);
    const tanV = Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2)) * share;
    const tanH = tanV * this.camera.aspect;
    let distance = 1e-3;
    for (let i = 0; i < 8; ++i) {
      const corner = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y,
        i & 4 ? box.max.z : box.min.z).sub(center);
      const depth = corner.dot(dir);
      distance = Math.max(distance, Math.abs(corner.dot(right)) / tanH + depth, Math.abs(corner.dot(across)) / tanV + depth);
    }
    return distance;
  }

  // contacts: the parsed contacts.csv table, or null to remove them.
  setContacts(table) {
    if (this.contacts) this.sceneFrame.remove(this.contacts.points, this.contacts.normals);
    this.contacts = null;
    if (table) {
      const frame = table.column('frame');
      const cols = ['px', 'py', 'pz', 'nx', 'ny', 'nz'].map((c) => table.column(c));
      const byFrame = new Map();
      let most = 1;
      for (let i = 0; i < frame.length; ++i) {
        if (!byFrame.has(frame[i])) byFrame.set(frame[i], []);
        const list = byFrame.get(frame[i]);
        list.push(i);
        most = Math.max(most, list.length);
      }
      // Buffers sized for the busiest frame, filled per frame.
      const points = new THREE.Points(
        new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * most), 3)),
        new THREE.PointsMaterial({ color: 0xff2060, size: 8, sizeAttenuation: false, depthTest: false }));
      const normals = new THREE.LineSegments(
        new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * most), 3)),
        new THREE.LineBasicMaterial({ color: 0x10a040, depthTest: false }));
      points.renderOrder = normals.renderOrder = 10;
      points.frustumCulled = normals.frustumCulled = false;
      this.contacts = { byFrame, cols, points, normals };
      this.sceneFrame.add(points, normals);
    }
    this.updateContacts();
    this.render();
  }

  // How static bodies (floors, walls, a shaft) are drawn: 'auto' draws faintly
  // those that hide part of a moving body from the camera, and the others
  // solid; 'see-through' draws all of them faintly, 'opaque' all solid,
  // 'hidden' none.
  setStaticMode(mode) {
    this.staticMode = mode;
    this.updateStaticLook();
    this.render();
  }

  // The static bodies in front of a moving body: rays from the camera to
  // points of each moving body (its centre, and its box's corners pulled half
  // way in) that meet a static body first. Up to 250 moving bodies are looked
  // at, evenly spread, so that a pile of a thousand stays quick.
  findHidingBodies() {
    if (!this.model) return;
    for (const b of this.staticBodies) b.hides = false;
    if (this.staticMeshes.length === 0 || this.movingBodies.length === 0) return;
    this.model.updateMatrixWorld(true);
    this.hideRaycaster ??= new THREE.Raycaster();
    const ray = this.hideRaycaster;
    const eye = this.camera.position;
    const bodyOf = new Map();
    for (const b of this.staticBodies) for (const m of b.meshes) bodyOf.set(m, b);
    const step = Math.max(1, Math.ceil(this.movingBodies.length / 250));
    const box = new THREE.Box3();
    const center = new THREE.Vector3();
    const target = new THREE.Vector3();
    for (let i = 0; i < this.movingBodies.length; i += step) {
      box.setFromObject(this.movingBodies[i]);
      box.getCenter(center);
      for (let k = 0; k < 9; ++k) {
        target.copy(center);
        if (k < 8) {
          target.lerp(new THREE.Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y,
            k & 4 ? box.max.z : box.min.z), 0.5);
        }
        const reach = target.distanceTo(eye);
        ray.set(eye, target.clone().sub(eye).normalize());
        ray.far = reach;
        for (const hit of ray.intersectObjects(this.staticMeshes, false)) bodyOf.get(hit.object).hides = true;
      }
    }
  }

  updateStaticLook() {
    const mode = this.staticMode;
    if (mode === 'auto') this.findHidingBodies();
    for (const b of this.staticBodies ?? []) {
      b.node.visible = mode !== 'hidden' && this.layer !== 'moving-mask';
      const faint = mode === 'see-through' || (mode === 'auto' && b.hides);
      for (const mesh of b.meshes) {
        const m = mesh.material;
        m.transparent = faint;
        m.opacity = faint ? 0.2 : 1;
        m.depthWrite = !faint;
        m.needsUpdate = true;
        // A faint wall casts no shadow: it would darken what it no longer hides.
        mesh.castShadow = !faint;
      }
    }
  }

  // What is drawn, for the tests of framing (tests/viewer/still_coverage.mjs):
  // 'all' (the normal view); 'moving-mask', the moving bodies alone in flat
  // white on black; 'without-moving', everything but the moving bodies.
  setLayer(layer) {
    this.layer = layer;
    this.applyLayer();
    this.render();
  }

  applyLayer() {
    if (!this.model) return;
    const mask = this.layer === 'moving-mask';
    this.scene.background = new THREE.Color(mask ? 0x000000 : 0xe8ecf0);
    this.sceneFrame.visible = !mask;
    this.maskMaterial ??= new THREE.MeshBasicMaterial({ color: 0xffffff });
    for (const node of this.movingBodies) {
      node.visible = this.layer !== 'without-moving';
      node.traverse((o) => {
        if (!o.isMesh) return;
        if (!this.originalMaterials.has(o)) this.originalMaterials.set(o, o.material);
        o.material = mask ? this.maskMaterial : this.originalMaterials.get(o);
      });
    }
    this.updateStaticLook();
  }

  setContactVisibility({ points, normals }) {
    this.showContactPoints = points;
    this.showContactNormals = normals;
    this.updateContacts();
    this.render();
  }

  // Number of contacts drawn at the current frame.
  get contactsShown() {
    return this.contacts ? this.contacts.shown : 0;
  }

  updateContacts() {
    if (!this.contacts) return;
    const { byFrame, cols, points, normals } = this.contacts;
    const rows = byFrame.get(this.frameNumber(this.frameIndex ?? 0)) ?? [];
    const p = points.geometry.attributes.position;
    const n = normals.geometry.attributes.position;
    const len = this.contactScale ?? 0.1;
    rows.forEach((r, i) => {
      const [px, py, pz, nx, ny, nz] = cols.map((c) => c[r]);
      p.setXYZ(i, px, py, pz);
      n.setXYZ(2 * i, px, py, pz);
      n.setXYZ(2 * i + 1, px + len * nx, py + len * ny, pz + len * nz);
    });
    p.needsUpdate = n.needsUpdate = true;
    points.geometry.setDrawRange(0, rows.length);
    normals.geometry.setDrawRange(0, 2 * rows.length);
    points.visible = this.showContactPoints;
    normals.visible = this.showContactNormals;
    this.contacts.shown = rows.length;
  }

  // The body under a point of the canvas (client pixel coordinates), or null:
  // { name, x: [x, y, z] } with x its position in scene coordinates.
  bodyAt(clientX, clientY) {
    if (!this.model) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster ??= new THREE.Raycaster();
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObject(this.model, true)[0];
    if (!hit) return null;
    // A body is a node at the root of the glTF scene (docs/outputs.md).
    let node = hit.object;
    while (node.parent && node.parent !== this.model) node = node.parent;
    const p = node.getWorldPosition(new THREE.Vector3());
    // Back from three.js's y-up to the scene's z-up: (x, y, z) -> (x, -z, y).
    return { name: node.userData.name ?? node.name, x: [p.x, -p.z, p.y] };
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
