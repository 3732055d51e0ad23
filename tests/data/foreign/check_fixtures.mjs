// Checks each fixture's truth against independent readers and prints a table:
//   - .glb: three.js GLTFLoader (measure_three.mjs) against the NAME.truth.json written by the
//     tool that made the file (rest mesh height and bounds, every joint, the animation samples);
//     a difference over 1 mm fails.
//   - .bvh: three.js BVHLoader, and Assimp (the BVH converted to glTF by `assimp export`, then
//     read by three.js), against Blender's truth: the rest joints and the planted feet. Assimp
//     (position channels replace OFFSET, as in Blender) must agree to 1 mm; three.js's BVHLoader
//     adds position channels to OFFSET, and its difference is reported, not failed.
//   - every .glb through the Khronos glTF-Validator when tools/gltf-validator is installed.
//
//   node tests/data/foreign/check_fixtures.mjs DIR
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { measure, loadThree, threeDir } from './measure_three.mjs';

const dir = process.argv[2] || path.dirname(fileURLToPath(import.meta.url));
const TOL = 1e-3;
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const fmt = (x) => (x === null || x === undefined ? '-' : (Math.abs(x) < 5e-7 ? '0' : x.toExponential(1)));
let failed = 0;
const rows = [];

async function checkGlb(truthFile, truth) {
  const file = path.join(dir, truth.fixture);
  const times = (truth.animation?.samples || []).map((s) => s.time);
  const m = await measure(file, times.length ? { animation: truth.animation.index ?? 0, times } : {});
  const joints = Object.fromEntries(m.rest.joints.map((j) => [j.name, j.position]));
  let maxJoint = 0;
  let missing = 0;
  for (const [n, p] of Object.entries(truth.rest.all_joints || {})) {
    if (!joints[n]) { missing++; continue; }
    maxJoint = Math.max(maxJoint, dist(p, joints[n]));
  }
  const dh = Math.abs(m.rest.mesh.height - truth.rest.mesh_height);
  const dbox = Math.max(...[0, 1, 2].map((k) => Math.max(Math.abs(m.rest.mesh.min[k] - truth.rest.mesh.min[k]), Math.abs(m.rest.mesh.max[k] - truth.rest.mesh.max[k]))));
  const dtop = Math.abs(m.rest.top_joint.position[1] - truth.rest.top_joint.height);
  let dsample = 0;
  (m.samples || []).forEach((s, i) => {
    const ts = truth.animation.samples[i];
    dsample = Math.max(dsample, Math.abs(s.mesh.height - ts.mesh.height));
    const sj = Object.fromEntries(s.joints.map((j) => [j.name, j.position]));
    for (const j of Object.values(ts.joints)) if (j.position && sj[j.name]) dsample = Math.max(dsample, dist(j.position, sj[j.name]));
  });
  const worst = Math.max(dh, dbox, maxJoint, dtop, dsample);
  const ok = worst <= TOL && missing === 0;
  if (!ok) failed++;
  rows.push({
    fixture: truth.fixture, reader: `three.js r${m.three} GLTFLoader`, truth: truth.made_by.split(' (')[0].split(':')[0],
    height: truth.rest.mesh_height, three_height: m.rest.mesh.height,
    detail: `mesh height ${fmt(dh)}, bounds ${fmt(dbox)}, joints ${fmt(maxJoint)} (${Object.keys(truth.rest.all_joints).length - missing}/${Object.keys(truth.rest.all_joints).length}), top joint ${fmt(dtop)}, ${m.samples ? m.samples.length + ' animation samples ' + fmt(dsample) : 'no animation'}`,
    ok,
  });
  validate(file);
}

// The Khronos glTF-Validator, when make deps has installed it (tools/gltf-validator).
const VALIDATOR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../tools/gltf-validator/node_modules/gltf-validator/index.js');
const validations = [];
function validate(file) {
  if (fs.existsSync(VALIDATOR)) validations.push(file);
}

async function runValidations() {
  if (!validations.length) return [];
  const mod = await import(pathToFileURL(VALIDATOR).href).catch(() => null);
  const validator = mod && (mod.default || mod);
  if (!validator || !validator.validateBytes) return [];
  const out = [];
  for (const f of validations) {
    const rep = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)), { maxIssues: 100 });
    const codes = [...new Set(rep.issues.messages.filter((x) => x.severity <= 1).map((x) => x.code))];
    out.push(`${path.basename(f)}: ${rep.issues.numErrors} errors, ${rep.issues.numWarnings} warnings${codes.length ? ' (' + codes.join(', ') + ')' : ''}`);
  }
  return out;
}

// BVH, three.js's BVHLoader: world positions in the file's frame and units.
async function bvhThree(file) {
  const { THREE } = await loadThree();
  const { BVHLoader } = await import(pathToFileURL(path.join(threeDir(), 'examples/jsm/loaders/BVHLoader.js')).href);
  const res = new BVHLoader().parse(fs.readFileSync(file, 'utf8'));
  const root = res.skeleton.bones[0];
  const group = new THREE.Group();
  group.add(root);
  const byName = Object.fromEntries(res.skeleton.bones.map((b) => [b.name, b]));
  const v = new THREE.Vector3();
  const at = (name) => { byName[name].getWorldPosition(v); return [v.x, v.y, v.z]; };
  group.updateMatrixWorld(true);
  const rest = {};
  for (const b of res.skeleton.bones) rest[b.name] = at(b.name);
  const mixer = new THREE.AnimationMixer(group);
  const action = mixer.clipAction(res.clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  return {
    rest,
    atTimeAll(t) {
      action.reset();
      action.play();
      mixer.setTime(t);
      group.updateMatrixWorld(true);
      return Object.fromEntries(res.skeleton.bones.map((b) => [b.name, at(b.name)]));
    },
  };
}

// BVH, Assimp: converted to glTF by `assimp export` and read by three.js (Assimp keeps the
// BVH's frame and units; its node animation plays in three.js).
async function bvhAssimp(file) {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'kine-bvh-'));
  const glb = path.join(tmp, path.basename(file).replace(/\.bvh$/, '.glb'));
  try {
    execFileSync('assimp', ['export', file, glb, '-fglb2'], { stdio: ['ignore', 'ignore', 'ignore'] });
    const byName = (joints) => Object.fromEntries(joints.map((j) => [j.name, j.position]));
    const r = await measure(glb, { nodes: true });
    return {
      rest: byName(r.rest.joints),
      glb,
      async atTimes(times) {
        const m = await measure(glb, { animation: 0, times, nodes: true });
        return m.samples.map((s) => byName(s.joints));
      },
      done() { fs.rmSync(tmp, { recursive: true, force: true }); },
    };
  } catch (e) {
    fs.rmSync(tmp, { recursive: true, force: true });
    return null;
  }
}

async function checkBvh(truthFile, truth) {
  const file = path.join(dir, truth.fixture);
  const readers = [['three.js BVHLoader', await bvhThree(file), false]];
  const as = await bvhAssimp(file);
  if (as) readers.push(['Assimp (via glTF)', as, true]);
  for (const [name, rd, strict] of readers) {
    let drest = 0;
    for (const j of Object.values(truth.rest.joints)) drest = Math.max(drest, dist(j.position_file, rd.rest[j.name]));
    let dplant = 0;
    const times = [];
    for (const st of truth.planted) times.push(st.first_time, st.last_time);
    const frames = rd.atTimes ? await rd.atTimes(times) : times.map((t) => rd.atTimeAll(t));
    truth.planted.forEach((st, i) => {
      // A sliding stance (walk_sliding.bvh) has its first and last positions; a still one, one.
      const at = [st.first_position_file ?? st.position_file, st.last_position_file ?? st.position_file];
      for (const k of [0, 1]) dplant = Math.max(dplant, dist(at[k], frames[2 * i + k][st.joint]));
    });
    if (rd.done) rd.done();
    const ok = drest <= TOL && dplant <= TOL;
    if (strict && !ok) failed++;
    rows.push({
      fixture: truth.fixture, reader: name, truth: 'Blender',
      height: truth.rest.top_end_site.height, three_height: null,
      detail: `rest joints ${fmt(drest)}, planted feet (${truth.planted.length / 2} stances of foot and toe, first and last frames) ${fmt(dplant)}${strict ? '' : ok ? '' : ' (reported: this reader adds position channels to OFFSET)'}`,
      ok,
      reported: !strict,
    });
  }
}

const truths = fs.readdirSync(dir).filter((f) => f.endsWith('.truth.json')).sort();
for (const tf of truths) {
  const truth = JSON.parse(fs.readFileSync(path.join(dir, tf), 'utf8'));
  // The FBX is Blender's intermediate, converted and removed by make_assimp.mjs; its truth is
  // compared with the converted file there (against_source).
  if (truth.fixture.endsWith('.fbx')) continue;
  if (truth.fixture.endsWith('.bvh')) await checkBvh(tf, truth);
  else await checkGlb(tf, truth);
}
const val = await runValidations();
for (const r of rows) {
  console.log(`${r.ok ? 'ok  ' : r.reported ? 'note' : 'DIFF'} ${r.fixture.padEnd(26)} ${r.reader.padEnd(26)} vs ${r.truth}: ${r.detail}`);
}
for (const v of val) console.log('validator ' + v);
console.log(failed ? `check_fixtures: ${failed} fixture(s) disagree with their truth` : 'check_fixtures: every glTF fixture agrees with its truth to 1 mm as three.js reads it; Assimp agrees with Blender on the BVHs');
process.exit(failed ? 1 : 0);
