// A humanoid made in three.js and written by three's own GLTFExporter, as a web developer's
// character comes out of a three.js editor: THREE.Bone joints named by their UUIDs (names
// that say nothing), many SkinnedMeshes (one per body piece), each with its own Skeleton and
// so its own glTF skin, most over all 18 bones, some over the few bones of one limb; every
// mesh object placed at its piece (a node transform a glTF reader must ignore for a skinned
// mesh). A short clip "Wave". Writes three_uuid.glb and three_uuid.truth.json (what three.js
// itself computes from the objects it exported).
//
//   node tests/data/foreign/make_three_rig.mjs OUTDIR
//
// Deterministic: Math.random (used by three's UUIDs) is a fixed-seed generator here.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { threeDir } from './measure_three.mjs';

let seed = 0x6b696e65; // 'kine'
Math.random = function mulberry32() {
  seed = (seed + 0x6d2b79f5) | 0;
  let t = seed;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};

// GLTFExporter's binary path reads its Blob with FileReader, which node lacks.
if (typeof globalThis.FileReader === 'undefined') {
  globalThis.FileReader = class FileReader {
    constructor() { this.result = null; this.onloadend = null; this.onload = null; this.onerror = null; }
    _done(result) {
      this.result = result;
      if (this.onload) this.onload({ target: this });
      if (this.onloadend) this.onloadend({ target: this });
    }
    readAsArrayBuffer(blob) {
      blob.arrayBuffer().then((ab) => this._done(ab), (e) => this.onerror && this.onerror(e));
    }
    readAsDataURL(blob) {
      blob.arrayBuffer().then((ab) => this._done('data:' + (blob.type || 'application/octet-stream') + ';base64,' + Buffer.from(ab).toString('base64')),
        (e) => this.onerror && this.onerror(e));
    }
  };
}

const outDir = process.argv[2];
if (!outDir) {
  process.stderr.write('usage: node make_three_rig.mjs OUTDIR\n');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });

const dir = threeDir();
const THREE = await import(pathToFileURL(path.join(dir, 'build/three.module.js')).href);
const { GLTFExporter } = await import(pathToFileURL(path.join(dir, 'examples/jsm/exporters/GLTFExporter.js')).href);

const HEIGHT = 1.75;
// three.js frame: Y up, the character faces +Z, its left is +X. Joint world positions at rest:
const J = {
  root: [0, 0, 0], hips: [0, 1.0, 0], spine: [0, 1.12, 0], chest: [0, 1.30, 0], neck: [0, 1.50, 0], head: [0, 1.60, 0],
  l_upperarm: [0.18, 1.45, 0], l_forearm: [0.46, 1.45, 0], l_hand: [0.72, 1.45, 0],
  r_upperarm: [-0.18, 1.45, 0], r_forearm: [-0.46, 1.45, 0], r_hand: [-0.72, 1.45, 0],
  l_thigh: [0.09, 0.95, 0], l_shin: [0.09, 0.52, 0], l_foot: [0.09, 0.09, 0],
  r_thigh: [-0.09, 0.95, 0], r_shin: [-0.09, 0.52, 0], r_foot: [-0.09, 0.09, 0],
};
const PARENT = {
  root: null, hips: 'root', spine: 'hips', chest: 'spine', neck: 'chest', head: 'neck',
  l_upperarm: 'chest', l_forearm: 'l_upperarm', l_hand: 'l_forearm',
  r_upperarm: 'chest', r_forearm: 'r_upperarm', r_hand: 'r_forearm',
  l_thigh: 'hips', l_shin: 'l_thigh', l_foot: 'l_shin',
  r_thigh: 'hips', r_shin: 'r_thigh', r_foot: 'r_shin',
};
const ORDER = Object.keys(J);

const character = new THREE.Group();   // no name, as an editor leaves it
const bones = {};
for (const key of ORDER) {
  const b = new THREE.Bone();
  b.name = b.uuid;                      // names that say nothing
  const p = J[key];
  const q = PARENT[key] ? J[PARENT[key]] : [0, 0, 0];
  b.position.set(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
  bones[key] = b;
  if (PARENT[key]) bones[PARENT[key]].add(b); else character.add(b);
}
character.updateMatrixWorld(true);

// Body pieces: [bones of the piece (weights), box min, box max, skeleton: 'all' | list of keys].
// Several pieces per body part, as a modelled character has (sleeves, shoes, belt, hair...).
const PIECES = [];
const piece = (w, min, max, skel = 'all') => PIECES.push({ w, min, max, skel });
piece({ hips: 1 }, [-0.15, 0.90, -0.10], [0.15, 1.06, 0.10]);
piece({ hips: 1 }, [-0.16, 1.02, -0.11], [0.16, 1.06, 0.11]);               // belt
piece({ spine: 1 }, [-0.14, 1.06, -0.09], [0.14, 1.30, 0.09]);
piece({ chest: 1 }, [-0.17, 1.30, -0.11], [0.17, 1.50, 0.11]);
piece({ neck: 1 }, [-0.05, 1.50, -0.05], [0.05, 1.60, 0.05]);
piece({ head: 1 }, [-0.09, 1.60, -0.10], [0.09, 1.72, 0.11]);
piece({ head: 1 }, [-0.095, 1.68, -0.11], [0.095, HEIGHT, 0.09]);            // hair
piece({ head: 1 }, [-0.02, 1.64, 0.10], [0.02, 1.67, 0.13]);                 // nose
for (const [s, sx] of [['l', 1], ['r', -1]]) {
  const X = (a, b) => (sx > 0 ? [a, b] : [-b, -a]);
  const box = (x, y, z) => [[x[0], y[0], z[0]], [x[1], y[1], z[1]]];
  const arm = [`chest`, `${s}_upperarm`, `${s}_forearm`, `${s}_hand`];
  let [mn, mx] = box(X(0.15, 0.46), [1.40, 1.50], [-0.05, 0.05]);
  piece({ [`${s}_upperarm`]: 1 }, mn, mx);
  [mn, mx] = box(X(0.16, 0.30), [1.39, 1.51], [-0.06, 0.06]);                 // sleeve, own 4-joint skeleton
  piece({ [`${s}_upperarm`]: 1 }, mn, mx, arm);
  [mn, mx] = box(X(0.46, 0.72), [1.41, 1.49], [-0.04, 0.04]);
  piece({ [`${s}_forearm`]: 1 }, mn, mx);
  [mn, mx] = box(X(0.44, 0.48), [1.40, 1.50], [-0.05, 0.05]);                 // elbow, blended
  piece({ [`${s}_upperarm`]: 0.5, [`${s}_forearm`]: 0.5 }, mn, mx, arm);
  [mn, mx] = box(X(0.72, 0.90), [1.43, 1.47], [-0.05, 0.05]);
  piece({ [`${s}_hand`]: 1 }, mn, mx, arm);
  [mn, mx] = box(X(0.01, 0.17), [0.52, 0.95], [-0.08, 0.08]);
  piece({ [`${s}_thigh`]: 1 }, mn, mx);
  [mn, mx] = box(X(0.03, 0.15), [0.09, 0.52], [-0.06, 0.06]);
  piece({ [`${s}_shin`]: 1 }, mn, mx);
  [mn, mx] = box(X(0.04, 0.14), [0.0, 0.10], [-0.05, 0.20]);
  piece({ [`${s}_foot`]: 1 }, mn, mx);
  [mn, mx] = box(X(0.035, 0.145), [0.0, 0.03], [-0.06, 0.21]);               // sole
  piece({ [`${s}_foot`]: 1 }, mn, mx);
}

const meshes = [];
PIECES.forEach((pc) => {
  const size = [0, 1, 2].map((k) => pc.max[k] - pc.min[k]);
  const centre = [0, 1, 2].map((k) => (pc.max[k] + pc.min[k]) / 2);
  const geo = new THREE.BoxGeometry(size[0], size[1], size[2]);
  geo.deleteAttribute('uv');
  const skelKeys = pc.skel === 'all' ? ORDER : pc.skel;
  const n = geo.attributes.position.count;
  const si = new Uint16Array(n * 4);
  const sw = new Float32Array(n * 4);
  const entries = Object.entries(pc.w);
  for (let v = 0; v < n; v++) {
    entries.forEach(([key, w], k) => { si[v * 4 + k] = skelKeys.indexOf(key); sw[v * 4 + k] = w; });
  }
  geo.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(si, 4));
  geo.setAttribute('skinWeight', new THREE.Float32BufferAttribute(sw, 4));
  const mat = new THREE.MeshStandardMaterial({ color: 0x8899aa });
  const mesh = new THREE.SkinnedMesh(geo, mat);
  mesh.position.set(centre[0], centre[1], centre[2]);  // the piece's object sits at the piece
  mesh.name = '';
  character.add(mesh);
  meshes.push({ mesh, skelKeys });
});
character.updateMatrixWorld(true);
for (const { mesh, skelKeys } of meshes) {
  mesh.bind(new THREE.Skeleton(skelKeys.map((k) => bones[k])));   // inverses from the rest pose
}
const scene = new THREE.Scene();
scene.add(character);
scene.updateMatrixWorld(true);

// A 1 s wave: the right arm up, the forearm waving (times from 0, 11 keys).
const times = [];
const upper = [];
const fore = [];
const qa = new THREE.Quaternion();
for (let i = 0; i <= 10; i++) {
  const t = i / 10;
  times.push(t);
  const ramp = Math.min(1, t / 0.3);
  qa.setFromAxisAngle(new THREE.Vector3(0, 0, 1), -THREE.MathUtils.degToRad(60 * ramp)); // about +Z, negative: -X turns up
  upper.push(...qa.toArray());
  qa.setFromAxisAngle(new THREE.Vector3(0, 0, 1), -THREE.MathUtils.degToRad(ramp * (40 + 25 * Math.sin(4 * Math.PI * t))));
  fore.push(...qa.toArray());
}
const clip = new THREE.AnimationClip('Wave', -1, [
  new THREE.QuaternionKeyframeTrack(`${bones.r_upperarm.name}.quaternion`, times, upper),
  new THREE.QuaternionKeyframeTrack(`${bones.r_forearm.name}.quaternion`, times, fore),
]);

// ---- truth, computed by three.js from the objects it exports ----
const r6 = (x) => Math.round(x * 1e6) / 1e6;
function measureScene() {
  scene.updateMatrixWorld(true);
  const v = new THREE.Vector3();
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  let count = 0;
  for (const { mesh } of meshes) {
    const pos = mesh.geometry.attributes.position;
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i);
      mesh.applyBoneTransform(i, v);
      v.applyMatrix4(mesh.matrixWorld);
      const a = [v.x, v.y, v.z];
      for (let k = 0; k < 3; k++) { min[k] = Math.min(min[k], a[k]); max[k] = Math.max(max[k], a[k]); }
      count++;
    }
  }
  const joints = {};
  for (const key of ORDER) {
    bones[key].getWorldPosition(v);
    joints[key] = { name: bones[key].name, position: [r6(v.x), r6(v.y), r6(v.z)] };
  }
  return { mesh: { min: min.map(r6), max: max.map(r6), height: r6(max[1] - min[1]), vertices: count }, joints };
}
const NAMED = { hips: 'hips', head: 'head', left_hand: 'l_hand', right_hand: 'r_hand', left_foot: 'l_foot', right_foot: 'r_foot' };
const named = (joints) => Object.fromEntries(Object.entries(NAMED).map(([k, role]) => [k, joints[role]]));

const rest = measureScene();
const top = Object.values(rest.joints).reduce((a, b) => (b.position[1] > a.position[1] ? b : a));
const mixer = new THREE.AnimationMixer(scene);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);
action.clampWhenFinished = true;
action.play();
const samples = [0, 0.5, 1.0].map((t) => {
  action.reset();
  action.play();
  mixer.setTime(t);
  const m = measureScene();
  return { time: t, mesh: m.mesh, joints: named(m.joints) };
});
mixer.stopAllAction();
mixer.uncacheRoot(scene);
for (const b of Object.values(bones)) b.quaternion.identity();
scene.updateMatrixWorld(true);

const exporter = new GLTFExporter();
const glb = await exporter.parseAsync(scene, { binary: true, animations: [clip] });
const file = path.join(outDir, 'three_uuid.glb');
fs.writeFileSync(file, Buffer.from(glb));

const pkg = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8'));
const truth = {
  fixture: 'three_uuid.glb',
  made_by: `three.js ${pkg.version} (r${THREE.REVISION}) GLTFExporter, binary, node ${process.version}`,
  generator: 'THREE.GLTFExporter r' + THREE.REVISION,
  convention: `three.js scene: ${ORDER.length} THREE.Bone joints named by their UUIDs, ${meshes.length} SkinnedMeshes each with its own Skeleton (so ${meshes.length} skins: ${meshes.filter((m) => m.skelKeys.length === ORDER.length).length} over all ${ORDER.length} joints, the rest over 4), every mesh node placed at its piece (ignored for skinned meshes), metres, Y up, facing +Z`,
  frame: 'glTF: Y up, +Z forward, metres; every position below is world space',
  roles_by_key: Object.fromEntries(ORDER.map((k) => [k, bones[k].name])),
  rest: {
    mesh: rest.mesh,
    mesh_height: rest.mesh.height,
    top_joint: { name: top.name, height: top.position[1] },
    hip_height: rest.joints.hips.position[1],
    joints: named(rest.joints),
    all_joints: Object.fromEntries(ORDER.map((k) => [rest.joints[k].name, rest.joints[k].position])),
  },
  animation: { index: 0, name: clip.name, samples },
};
fs.writeFileSync(path.join(outDir, 'three_uuid.truth.json'), JSON.stringify(truth, null, 1) + '\n');
console.log(`wrote ${file}: ${meshes.length} skinned meshes, mesh height ${rest.mesh.height} m, hips ${truth.rest.hip_height} m`);
