// A character as Assimp's glTF 2.0 exporter writes it: `assimp export` (Debian's assimp-utils)
// converts Blender's mixamo_blender.glb to assimp_export.glb. Assimp writes no truth of its
// own, so assimp_export.truth.json is three.js's reading of the converted file (GLTFLoader in
// node, measure_three.mjs), with the joints of the source's truth named the same, and the
// differences from the source's Blender truth.
//
//   node tests/data/foreign/make_assimp.mjs OUTDIR     (OUTDIR holds mixamo_blender.glb)
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { measure, loadThree } from './measure_three.mjs';

const outDir = process.argv[2];
if (!outDir) {
  process.stderr.write('usage: node make_assimp.mjs OUTDIR\n');
  process.exit(2);
}
const SOURCE = 'mixamo_blender.glb';
const OUT = 'assimp_export.glb';
const src = path.join(outDir, SOURCE);
const out = path.join(outDir, OUT);
const srcTruth = JSON.parse(fs.readFileSync(path.join(outDir, SOURCE.replace(/\.glb$/, '.truth.json')), 'utf8'));

// glb2 is Assimp's id for binary glTF 2.0 (`assimp listexport`; glb is glTF 1.0).
execFileSync('assimp', ['export', src, out, '-fglb2'], { stdio: ['ignore', 'ignore', 'inherit'] });

// Assimp 5.2 leaves some bytes of the BIN chunk that no bufferView covers uninitialised, so
// two runs differ there. Zero those bytes (and only those) to keep the file reproducible.
function zeroUnreferenced(file) {
  const b = fs.readFileSync(file);
  const jlen = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + jlen).toString('utf8'));
  const binStart = 20 + jlen + 8;
  const binLen = b.readUInt32LE(20 + jlen);
  const covered = new Uint8Array(binLen);
  for (const bv of json.bufferViews || []) covered.fill(1, bv.byteOffset || 0, (bv.byteOffset || 0) + bv.byteLength);
  let zeroed = 0;
  for (let i = 0; i < binLen; i++) if (!covered[i]) { b[binStart + i] = 0; zeroed++; }
  fs.writeFileSync(file, b);
  return zeroed;
}
const zeroed = zeroUnreferenced(out);

const versionText = execFileSync('assimp', ['version'], { encoding: 'utf8' });
const version = (/Version\s+([0-9.]+)/.exec(versionText) || [null, 'unknown'])[1];
let debian = 'unknown';
try { debian = execFileSync('dpkg-query', ['-W', '-f', '${Version}', 'assimp-utils'], { encoding: 'utf8' }).trim(); } catch { /* not Debian */ }

const { THREE } = await loadThree();
const times = srcTruth.animation.samples.map((s) => s.time);
const m = await measure(out, { animation: 0, times });
const r6 = (x) => Math.round(x * 1e6) / 1e6;
const byName = (joints) => Object.fromEntries(joints.map((j) => [j.name, j.position.map(r6)]));
const named = (joints) => {
  const all = byName(joints);
  return Object.fromEntries(Object.entries(srcTruth.rest.joints).map(([k, j]) => [k, { name: j.name, position: all[j.name] ?? null }]));
};
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

const restJoints = named(m.rest.joints);
const restAll = byName(m.rest.joints);
let maxJoint = 0;
for (const [n, p] of Object.entries(srcTruth.rest.all_joints)) if (restAll[n]) maxJoint = Math.max(maxJoint, dist(p, restAll[n]));
const missing = Object.keys(srcTruth.rest.all_joints).filter((n) => !restAll[n]);

const truth = {
  fixture: OUT,
  made_by: `Assimp ${version} (Debian assimp-utils ${debian}): assimp export ${SOURCE} ${OUT} -fglb2; measured by three.js r${THREE.REVISION} GLTFLoader (measure_three.mjs)`,
  generator: m.generator,
  source: SOURCE,
  convention: 'Assimp\'s glTF 2.0 writer: the armature node as a matrix (rotation and 0.01 scale in one 4x4), bone nodes as TRS, both skinned meshes under the armature node, one skin named "skin" without a skeleton root, identical vertices merged, an animation per source animation',
  frame: 'glTF: Y up, +Z forward, metres; every position below is world space as three.js draws it',
  rest: {
    mesh: { min: m.rest.mesh.min.map(r6), max: m.rest.mesh.max.map(r6), height: r6(m.rest.mesh.height), vertices: m.rest.mesh.vertices },
    mesh_height: r6(m.rest.mesh.height),
    top_joint: { name: m.rest.top_joint.name, height: r6(m.rest.top_joint.position[1]) },
    hip_height: restJoints.hips.position ? restJoints.hips.position[1] : null,
    joints: restJoints,
    all_joints: restAll,
  },
  animation: {
    index: 0, name: m.animation.name,
    samples: m.samples.map((s, i) => ({
      frame: srcTruth.animation.samples[i].frame, time: s.time,
      mesh: { min: s.mesh.min.map(r6), max: s.mesh.max.map(r6), height: r6(s.mesh.height), vertices: s.mesh.vertices },
      joints: named(s.joints),
    })),
  },
  against_source: {
    mesh_height_m: r6(m.rest.mesh.height - srcTruth.rest.mesh_height),
    max_joint_distance_m: r6(maxJoint),
    joints_missing: missing,
    skins: m.scene.skins.length,
    unreferenced_bin_bytes_zeroed: zeroed,
    skinned_meshes: m.rest.skinned_meshes.map((s) => ({ name: s.name, vertices: s.vertices, joints: s.joints })),
  },
};
fs.writeFileSync(path.join(outDir, OUT.replace(/\.glb$/, '.truth.json')), JSON.stringify(truth, null, 1) + '\n');
console.log(`wrote ${out}: mesh height ${truth.rest.mesh_height} m (source ${srcTruth.rest.mesh_height}), joints within ${r6(maxJoint)} m of Blender's, ${missing.length} missing`);
