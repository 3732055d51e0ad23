// How three.js reads a glTF 2.0 file (.glb or .gltf; a .bvh with its BVHLoader): loads it with three's GLTFLoader in node
// and prints JSON with the skinned meshes as three.js draws them and every joint's world
// position. An independent reader for kine's tests (issue 21); it uses no kine code.
//
//   node tests/data/foreign/measure_three.mjs FILE [--animation N|NAME] [--times t1,t2,...]
//                                                  [--nodes] [--vertices]
//
// The output schema is in tests/data/foreign/README.md ("measure_three.mjs"). Positions are
// world space in the file's units (glTF: metres, Y up). three.js is looked for in
// $KINE_THREE_DIR, then tools/view/node_modules/three (make deps installs it there).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

export function threeDir() {
  const candidates = [];
  if (process.env.KINE_THREE_DIR) candidates.push(process.env.KINE_THREE_DIR);
  candidates.push(path.resolve(here, '../../../tools/view/node_modules/three'));
  for (const c of candidates) {
    if (fs.existsSync(path.join(c, 'build/three.module.js'))) return c;
  }
  throw new Error('measure_three: three.js not found (set KINE_THREE_DIR or run npm ci --prefix tools/view); looked in ' + candidates.join(', '));
}

let THREE = null;
let GLTFLoader = null;

export async function loadThree() {
  if (THREE) return { THREE, GLTFLoader };
  const dir = threeDir();
  THREE = await import(pathToFileURL(path.join(dir, 'build/three.module.js')).href);
  ({ GLTFLoader } = await import(pathToFileURL(path.join(dir, 'examples/jsm/loaders/GLTFLoader.js')).href));
  return { THREE, GLTFLoader };
}

const GLB_MAGIC = 0x46546c67;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

// Reads .glb or .gltf (+ external buffers, data URIs) into { json, bin }, one binary buffer.
function readGltf(file) {
  const bytes = fs.readFileSync(file);
  let json;
  const buffers = [];
  if (bytes.length >= 12 && bytes.readUInt32LE(0) === GLB_MAGIC) {
    const total = bytes.readUInt32LE(8);
    if (total > bytes.length) throw new Error(`${file}: GLB length ${total} beyond the file's ${bytes.length} bytes`);
    let off = 12;
    let glbBin = null;
    while (off + 8 <= total) {
      const len = bytes.readUInt32LE(off);
      const type = bytes.readUInt32LE(off + 4);
      const data = bytes.subarray(off + 8, off + 8 + len);
      if (type === CHUNK_JSON && json === undefined) json = JSON.parse(new TextDecoder().decode(data));
      else if (type === CHUNK_BIN && glbBin === null) glbBin = data;
      off += 8 + len;
    }
    if (json === undefined) throw new Error(`${file}: GLB without a JSON chunk`);
    (json.buffers || []).forEach((b, i) => {
      if (b.uri === undefined) {
        if (i !== 0 || glbBin === null) throw new Error(`${file}: buffer ${i} has no uri and is not the GLB's BIN chunk`);
        buffers.push(glbBin);
      } else buffers.push(readUri(file, b.uri));
    });
  } else {
    json = JSON.parse(bytes.toString('utf8'));
    for (const b of json.buffers || []) {
      if (b.uri === undefined) throw new Error(`${file}: a .gltf buffer without a uri`);
      buffers.push(readUri(file, b.uri));
    }
  }
  // One buffer: concatenate, 8-byte aligned, and move the buffer views onto it.
  const starts = [];
  let size = 0;
  for (const b of buffers) { starts.push(size); size += Math.ceil(b.length / 8) * 8; }
  const bin = Buffer.alloc(size);
  buffers.forEach((b, i) => b.copy(bin, starts[i]));
  for (const bv of json.bufferViews || []) {
    const i = bv.buffer;
    if (!(i >= 0 && i < buffers.length)) throw new Error(`${file}: bufferView names buffer ${i} of ${buffers.length}`);
    bv.byteOffset = (bv.byteOffset || 0) + starts[i];
    bv.buffer = 0;
  }
  json.buffers = buffers.length ? [{ byteLength: size }] : [];
  return { json, bin };
}

function readUri(file, uri) {
  const m = /^data:[^;,]*(;base64)?,(.*)$/s.exec(uri);
  if (m) return m[1] ? Buffer.from(m[2], 'base64') : Buffer.from(decodeURIComponent(m[2]), 'latin1');
  return fs.readFileSync(path.resolve(path.dirname(file), decodeURIComponent(uri)));
}

// Textures need a DOM in three.js: geometry, skins and animations do not, so the images go.
function stripImages(json) {
  delete json.images;
  delete json.textures;
  delete json.samplers;
  if (json.materials) {
    json.materials = json.materials.map((m) => {
      const out = { name: m.name };
      const pbr = m.pbrMetallicRoughness;
      if (pbr && pbr.baseColorFactor) out.pbrMetallicRoughness = { baseColorFactor: pbr.baseColorFactor };
      return out;
    });
  }
  const unsupported = (json.extensionsRequired || []).filter((e) => /draco|meshopt|KHR_mesh_quantization_never/i.test(e));
  if (unsupported.length) throw new Error('measure_three: the file requires ' + unsupported.join(', ') + ', which this script does not decode');
  json.extensionsRequired = (json.extensionsRequired || []).filter((e) => e === 'KHR_mesh_quantization');
  json.extensionsUsed = (json.extensionsUsed || []).filter((e) => !/texture|KHR_materials/.test(e));
  if (!json.extensionsRequired.length) delete json.extensionsRequired;
}

function packGlb(json, bin) {
  const enc = new TextEncoder().encode(JSON.stringify(json));
  const jlen = Math.ceil(enc.length / 4) * 4;
  const blen = Math.ceil(bin.length / 4) * 4;
  const total = 12 + 8 + jlen + (bin.length ? 8 + blen : 0);
  const out = Buffer.alloc(total, 0);
  out.writeUInt32LE(GLB_MAGIC, 0); out.writeUInt32LE(2, 4); out.writeUInt32LE(total, 8);
  out.writeUInt32LE(jlen, 12); out.writeUInt32LE(CHUNK_JSON, 16);
  out.set(enc, 20); out.fill(0x20, 20 + enc.length, 20 + jlen);
  if (bin.length) {
    out.writeUInt32LE(blen, 20 + jlen); out.writeUInt32LE(CHUNK_BIN, 24 + jlen);
    bin.copy(out, 28 + jlen);
  }
  return out.buffer.slice(out.byteOffset, out.byteOffset + out.byteLength);
}

// Loads FILE with GLTFLoader: { gltf, json, nodeObjects: Map(node index -> Object3D) }.
export async function loadGltf(file) {
  const { GLTFLoader } = await loadThree();
  const { json, bin } = readGltf(file);
  stripImages(json);
  const glb = packGlb(json, bin);
  const loader = new GLTFLoader();
  const gltf = await new Promise((resolve, reject) => loader.parse(glb, '', resolve, reject));
  const nodeObjects = new Map();
  gltf.scene.traverse((o) => {
    const a = gltf.parser.associations.get(o);
    if (a && a.nodes !== undefined && !nodeObjects.has(a.nodes)) nodeObjects.set(a.nodes, o);
  });
  gltf.scene.updateMatrixWorld(true);
  return { gltf, json, nodeObjects };
}

const r = (x) => Math.round(x * 1e9) / 1e9;
const v3 = (v) => [r(v.x), r(v.y), r(v.z)];

function nodeIndexOf(o, gltf) {
  for (let p = o; p; p = p.parent) {
    const a = gltf.parser.associations.get(p);
    if (a && a.nodes !== undefined) return a.nodes;
  }
  return null;
}

// The skinned meshes as three.js draws them: applyBoneTransform (skinning, bind matrix) then
// matrixWorld, for every vertex; rigid meshes: matrixWorld.
function measureMeshes(loaded, withVertices) {
  const { gltf } = loaded;
  const skinned = [];
  const rigid = [];
  const all = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity], vertices: 0 };
  const v = new THREE.Vector3();
  gltf.scene.traverse((o) => {
    if (!o.isMesh || !o.geometry || !o.geometry.attributes.position) return;
    const pos = o.geometry.attributes.position;
    const min = [Infinity, Infinity, Infinity];
    const max = [-Infinity, -Infinity, -Infinity];
    const verts = withVertices ? [] : null;
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i);
      if (o.isSkinnedMesh) o.applyBoneTransform(i, v);
      v.applyMatrix4(o.matrixWorld);
      const a = [v.x, v.y, v.z];
      for (let k = 0; k < 3; k++) { min[k] = Math.min(min[k], a[k]); max[k] = Math.max(max[k], a[k]); }
      if (verts) verts.push(v3(v));
    }
    const rec = {
      node: nodeIndexOf(o, gltf), name: o.name, vertices: pos.count,
      min: min.map(r), max: max.map(r), height: r(max[1] - min[1]),
    };
    if (o.isSkinnedMesh) {
      rec.joints = o.skeleton.bones.length;
      rec.skin = skinIndexOf(loaded, rec.node);
      for (let k = 0; k < 3; k++) { all.min[k] = Math.min(all.min[k], min[k]); all.max[k] = Math.max(all.max[k], max[k]); }
      all.vertices += pos.count;
    }
    if (verts) rec.positions = verts;
    (o.isSkinnedMesh ? skinned : rigid).push(rec);
  });
  const mesh = all.vertices
    ? { min: all.min.map(r), max: all.max.map(r), height: r(all.max[1] - all.min[1]), vertices: all.vertices }
    : null;
  return { mesh, skinned_meshes: skinned, rigid_meshes: rigid };
}

function skinIndexOf(loaded, node) {
  if (node === null) return null;
  const def = loaded.json.nodes[node];
  return def && def.skin !== undefined ? def.skin : null;
}

function jointIndices(json) {
  const set = new Set();
  for (const s of json.skins || []) for (const j of s.joints || []) set.add(j);
  return [...set].sort((a, b) => a - b);
}

function measureJoints(loaded, allNodes) {
  const { json, nodeObjects } = loaded;
  const list = allNodes ? (json.nodes || []).map((_n, i) => i) : jointIndices(json);
  const v = new THREE.Vector3();
  const out = [];
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  let top = null;
  for (const i of list) {
    const o = nodeObjects.get(i);
    if (!o) continue;
    o.getWorldPosition(v);
    const p = v3(v);
    out.push({ node: i, name: json.nodes[i].name ?? null, three_name: o.name, position: p });
    for (let k = 0; k < 3; k++) { min[k] = Math.min(min[k], p[k]); max[k] = Math.max(max[k], p[k]); }
    if (top === null || p[1] > top.position[1]) top = { node: i, name: json.nodes[i].name ?? null, position: p };
  }
  return {
    joints: out,
    joints_bounds: out.length ? { min, max, height: r(max[1] - min[1]) } : null,
    top_joint: top,
  };
}

// Each skin's bind pose as three.js holds it: joint j's world position when the skin was
// bound, inverse(boneInverses[j]) seen through the mesh's bind matrix (the skin's frame).
function bindPoses(loaded) {
  const { gltf, json } = loaded;
  const out = [];
  const seen = new Set();
  const m = new THREE.Matrix4();
  const v = new THREE.Vector3();
  gltf.scene.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    const node = nodeIndexOf(o, gltf);
    const skin = skinIndexOf(loaded, node);
    if (skin === null || seen.has(skin)) return;
    seen.add(skin);
    const joints = (json.skins[skin].joints || []).map((j, k) => {
      m.copy(o.skeleton.boneInverses[k]).invert().premultiply(o.bindMatrixInverse).premultiply(o.matrixWorld);
      v.setFromMatrixPosition(m);
      return { node: j, name: json.nodes[j]?.name ?? null, position: v3(v) };
    });
    out.push({ skin, name: json.skins[skin].name ?? null, joints });
  });
  return out;
}

// A BVH as three.js's BVHLoader reads it (position channels added to OFFSET, as three.js
// does; Blender and Assimp replace OFFSET with them). No mesh; joints in the file's units.
async function measureBvh(file, opts) {
  const { BVHLoader } = await import(pathToFileURL(path.join(threeDir(), 'examples/jsm/loaders/BVHLoader.js')).href);
  const res = new BVHLoader().parse(fs.readFileSync(file, 'utf8'));
  const group = new THREE.Group();
  group.add(res.skeleton.bones[0]);
  const v = new THREE.Vector3();
  const joints = () => {
    group.updateMatrixWorld(true);
    const list = res.skeleton.bones.map((b, i) => { b.getWorldPosition(v); return { node: i, name: b.name, three_name: b.name, position: v3(v) }; });
    let top = null;
    const min = [Infinity, Infinity, Infinity];
    const max = [-Infinity, -Infinity, -Infinity];
    for (const j of list) {
      for (let k = 0; k < 3; k++) { min[k] = Math.min(min[k], j.position[k]); max[k] = Math.max(max[k], j.position[k]); }
      if (top === null || j.position[1] > top.position[1]) top = { node: j.node, name: j.name, position: j.position };
    }
    return { joints: list, joints_bounds: { min, max, height: r(max[1] - min[1]) }, top_joint: top };
  };
  const clip = res.clip;
  const result = {
    file, three: THREE.REVISION, format: 'bvh',
    note: 'three.js BVHLoader: joint i is the i-th joint of the file, End Sites included (named ENDSITE); position channels are added to OFFSET',
    animations: [{ index: 0, name: clip.name, duration: r(clip.duration), tracks: clip.tracks.length, first_time: 0, last_time: r(clip.duration) }],
    rest: { mesh: null, skinned_meshes: [], rigid_meshes: [], ...joints() },
  };
  if (opts.animation !== undefined && opts.animation !== null) {
    if (String(opts.animation) !== '0') throw new Error(`${file}: a BVH has one animation (0)`);
    const mixer = new THREE.AnimationMixer(group);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    const times = opts.times && opts.times.length ? opts.times : [0];
    result.samples = times.map((t) => {
      action.reset();
      action.play();
      mixer.setTime(t);
      return { time: t, mesh: null, skinned_meshes: [], rigid_meshes: [], ...joints() };
    });
    result.animation = { index: 0, name: clip.name, duration: r(clip.duration) };
  }
  return result;
}

export async function measure(file, opts = {}) {
  const { THREE } = await loadThree();
  if (/\.bvh$/i.test(file)) return measureBvh(file, opts);
  const loaded = await loadGltf(file);
  const { gltf, json } = loaded;
  const result = {
    file,
    three: THREE.REVISION,
    format: 'gltf',
    generator: json.asset?.generator ?? null,
    scene: {
      nodes: (json.nodes || []).length,
      skins: (json.skins || []).map((s, i) => ({ skin: i, name: s.name ?? null, joints: (s.joints || []).length, skeleton: s.skeleton ?? null })),
      roots: (json.scenes?.[json.scene ?? 0]?.nodes || []),
    },
    animations: gltf.animations.map((clip, i) => {
      let first = Infinity;
      let last = -Infinity;
      for (const t of clip.tracks) {
        if (t.times.length) { first = Math.min(first, t.times[0]); last = Math.max(last, t.times[t.times.length - 1]); }
      }
      return { index: i, name: clip.name, duration: r(clip.duration), tracks: clip.tracks.length,
        first_time: Number.isFinite(first) ? r(first) : null, last_time: Number.isFinite(last) ? r(last) : null };
    }),
    rest: {
      ...measureMeshes(loaded, !!opts.vertices),
      ...measureJoints(loaded, !!opts.nodes),
    },
    bind_poses: bindPoses(loaded),
  };
  if (opts.animation !== undefined && opts.animation !== null) {
    let clip = null;
    const a = String(opts.animation);
    if (/^\d+$/.test(a)) clip = gltf.animations[Number(a)] ?? null;
    if (!clip) clip = gltf.animations.find((c) => c.name === a) ?? null;
    if (!clip) throw new Error(`${file}: no animation ${a} (it has ${gltf.animations.length}: ${gltf.animations.map((c) => c.name).join(', ')})`);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const times = opts.times && opts.times.length ? opts.times : [0];
    result.samples = times.map((t) => {
      // reset: a LoopOnce action that reached its end stays paused, whatever time comes next
      action.reset();
      action.play();
      mixer.setTime(t);
      gltf.scene.updateMatrixWorld(true);
      return { time: t, ...measureMeshes(loaded, !!opts.vertices), ...measureJoints(loaded, !!opts.nodes) };
    });
    result.animation = { index: gltf.animations.indexOf(clip), name: clip.name, duration: r(clip.duration) };
  }
  return result;
}

function usage(msg) {
  if (msg) process.stderr.write('measure_three: ' + msg + '\n');
  process.stderr.write('usage: node measure_three.mjs FILE [--animation N|NAME] [--times t1,t2,...] [--nodes] [--vertices]\n');
  process.exit(2);
}

async function main(argv) {
  const opts = {};
  let file = null;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--animation') { if (i + 1 >= argv.length) usage('--animation needs a value'); opts.animation = argv[++i]; }
    else if (a === '--times') {
      if (i + 1 >= argv.length) usage('--times needs a value');
      opts.times = argv[++i].split(',').filter((s) => s !== '').map(Number);
      if (opts.times.some((t) => !Number.isFinite(t))) usage('--times: not a list of numbers');
    } else if (a === '--nodes') opts.nodes = true;
    else if (a === '--vertices') opts.vertices = true;
    else if (a === '-h' || a === '--help') usage();
    else if (a.startsWith('--')) usage('unknown option ' + a);
    else if (file === null) file = a;
    else usage('one file only');
  }
  if (file === null) usage('no file');
  if (opts.times && opts.animation === undefined) opts.animation = 0;
  const result = await measure(file, opts);
  process.stdout.write(JSON.stringify(result, null, 1) + '\n');
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main(process.argv.slice(2)).catch((e) => {
    process.stderr.write('measure_three: ' + (e && e.message ? e.message : String(e)) + '\n');
    process.exit(1);
  });
}
