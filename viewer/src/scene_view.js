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

    // Static bodies are the ones the animation does not move. Their materials
    // are their own copies (glTF materials are shared by colour), so that
    // making them see-through leaves moving bodies of the same colour alone.
    const moved = new Set((clip?.tracks ?? []).map((t) => t.name.split('.')[0]));
    this.staticMaterials = [];
    for (const body of this.model.children) {
      if (moved.has(body.name)) continue;
      body.traverse((o) => {
        if (!o.isMesh) return;
        o.material = o.material.clone();
        this.staticMaterials.push(o.material);
      });
    }
    this.setStaticSeeThrough(this.staticSeeThrough ?? false);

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
    this.render();
  }

  // Poses the bodies at key k: the recorded pose itself (an interpolant
  // evaluated at a key time returns that key's value).
  setPose(k) {
    if (!this.mixer) return;
    this.action.time = this.keyTimes[k];
    this.mixer.update(0);
  }

  // The bodies' bounding box at key k.
  boundsAt(k) {
    this.setPose(k);
    this.model.updateMatrixWorld(true);
    return new THREE.Box3().expandByObject(this.model);
  }

  // Camera, grid and shadow box sized to the bodies at the first and last
  // frames, or at the first alone when the last is much larger (bodies flung
  // far away): the scene as set up should not shrink to a few pixels.
  frameCamera() {
    const first = this.boundsAt(0);
    const both = first.clone().union(this.boundsAt(this.keyTimes.length - 1));
    const radius0 = first.getSize(new THREE.Vector3()).length();
    const box = both.getSize(new THREE.Vector3()).length() <= 2 * radius0 ? both : first;
    this.setPose(this.frameIndex);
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

    // Looking from the front right, above: scene direction (1, -1.6, 0.9).
    const dir = new THREE.Vector3(1, 0.9, 1.6).normalize();
    // A sphere fit, a little closer: the bounding sphere of a box is loose.
    const distance = (0.8 * radius) / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2));
    this.camera.position.copy(center).addScaledVector(dir, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 10;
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
    this.render();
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

  // Draws static bodies (floors, walls, a shaft) faintly, to see what they hide.
  setStaticSeeThrough(on) {
    this.staticSeeThrough = on;
    for (const m of this.staticMaterials ?? []) {
      m.transparent = on;
      m.opacity = on ? 0.2 : 1;
      m.depthWrite = !on;
      m.needsUpdate = true;
    }
    this.render();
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
