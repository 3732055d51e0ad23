// Characters as Assimp's glTF 2.0 exporter writes them: `assimp export` (Debian's assimp-utils)
// converts
// - Blender's mixamo_blender.glb to assimp_export.glb;
// - Blender's FBX of a two-mesh Mixamo-named rig (fbx_two_skins_blender.fbx, written by
//   make_blender_rigs.py) to fbx_two_skins.glb, the FBX-converted character whose armature node
//   carries the FBX's centimetres (scale 100). The FBX itself is not kept: Blender's FBX
//   exporter writes the time of day and fresh object ids into it, so it differs on every run;
//   its Blender truth (fbx_two_skins_blender.truth.json) is kept.
// Assimp writes no truth of its own, so NAME.truth.json is three.js's reading of the converted
// file (GLTFLoader in node, measure_three.mjs), with the joints of the source's truth named the
// same, and the differences from the source's Blender truth (in the converted file's units).
//
//   node tests/data/foreign/make_assimp.mjs OUTDIR     (after make_blender_rigs.py into OUTDIR)
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { measure, loadThree } from './measure_three.mjs';

const outDir = process.argv[2];
if (!outDir) {
  process.stderr.write('usage: node make_assimp.mjs OUTDIR\n');
  process.exit(2);
}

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

const versionText = execFileSync('assimp', ['version'], { encoding: 'utf8' });
const version = (/Version\s+([0-9.]+)/.exec(versionText) || [null, 'unknown'])[1];
let debian = 'unknown';
try { debian = execFileSync('dpkg-query', ['-W', '-f', '${Version}', 'assimp-utils'], { encoding: 'utf8' }).trim(); } catch { /* not Debian */ }
const { THREE } = await loadThree();
const r6 = (x) => Math.round(x * 1e6) / 1e6;
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// source: the file converted; sourceTruth: its Blender truth (metres); units: metres per unit
// of the converted file's world; keyTime(sample, fps): the converted clip's time of a sample of
// the source's truth.
async function convert({ source, sourceTruth, out, convention, units, frame, keyTime, dropSource }) {
  const src = path.join(outDir, source);
  const dst = path.join(outDir, out);
  const srcTruth = JSON.parse(fs.readFileSync(path.join(outDir, sourceTruth), 'utf8'));
  // glb2 is Assimp's id for binary glTF 2.0 (`assimp listexport`; glb is glTF 1.0).
  execFileSync('assimp', ['export', src, dst, '-fglb2'], { stdio: ['ignore', 'ignore', 'inherit'] });
  const zeroed = zeroUnreferenced(dst);
  if (dropSource) fs.rmSync(src);

  const times = srcTruth.animation.samples.map((s) => keyTime(s, srcTruth.animation.fps));
  const m = await measure(dst, { animation: 0, times });
  const byName = (joints) => Object.fromEntries(joints.map((j) => [j.name, j.position.map(r6)]));
  const named = (joints) => {
    const all = byName(joints);
    return Object.fromEntries(Object.entries(srcTruth.rest.joints).map(([k, j]) => [k, { name: j.name, position: all[j.name] ?? null }]));
  };
  const scaled = (p) => p.map((x) => x / units);
  const restJoints = named(m.rest.joints);
  const restAll = byName(m.rest.joints);
  let maxJoint = 0;
  for (const [n, p] of Object.entries(srcTruth.rest.all_joints)) if (restAll[n]) maxJoint = Math.max(maxJoint, dist(scaled(p), restAll[n]));
  let maxPlayed = 0;
  m.samples.forEach((s, i) => {
    const joints = named(s.joints);
    for (const [k, j] of Object.entries(srcTruth.animation.samples[i].joints)) {
      if (joints[k].position) maxPlayed = Math.max(maxPlayed, dist(scaled(j.position), joints[k].position));
    }
  });
  const missing = Object.keys(srcTruth.rest.all_joints).filter((n) => !restAll[n]);
  const truth = {
    fixture: out,
    made_by: `Assimp ${version} (Debian assimp-utils ${debian}): assimp export ${source} ${out} -fglb2; measured by three.js r${THREE.REVISION} GLTFLoader (measure_three.mjs)`,
    generator: m.generator,
    source,
    source_truth: sourceTruth,
    convention,
    frame,
    units_m: units,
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
      mesh_height_m: r6(m.rest.mesh.height * units - srcTruth.rest.mesh_height),
      max_joint_distance_m: r6(maxJoint * units),
      joints_missing: missing,
      skins: m.scene.skins.length,
      unreferenced_bin_bytes_zeroed: zeroed,
      max_played_joint_distance_m: r6(maxPlayed * units),
      skinned_meshes: m.rest.skinned_meshes.map((s) => ({ name: s.name, vertices: s.vertices, joints: s.joints })),
    },
  };
  if (units === 1) delete truth.units_m;
  if (units === 1) delete truth.source_truth;
  fs.writeFileSync(path.join(outDir, out.replace(/\.glb$/, '.truth.json')), JSON.stringify(truth, null, 1) + '\n');
  console.log(`wrote ${dst}: mesh height ${truth.rest.mesh_height} (${r6(m.rest.mesh.height * units)} m; source ${srcTruth.rest.mesh_height} m), ` +
              `joints within ${truth.against_source.max_joint_distance_m} m of Blender's at rest, ${truth.against_source.max_played_joint_distance_m} m played, ${missing.length} missing`);
}

await convert({
  source: 'mixamo_blender.glb', sourceTruth: 'mixamo_blender.truth.json', out: 'assimp_export.glb', units: 1,
  convention: 'Assimp\'s glTF 2.0 writer: the armature node as a matrix (rotation and 0.01 scale in one 4x4), bone nodes as TRS, both skinned meshes under the armature node, one skin named "skin" without a skeleton root, identical vertices merged, an animation per source animation',
  frame: 'glTF: Y up, +Z forward, metres; every position below is world space as three.js draws it',
  keyTime: (sample) => sample.time,  // Assimp keeps the glTF's times (Blender frame / fps)
});
await convert({
  source: 'fbx_two_skins_blender.fbx', sourceTruth: 'fbx_two_skins_blender.truth.json', out: 'fbx_two_skins.glb', units: 0.01,
  convention: 'an FBX from Blender\'s exporter (centimetres) converted by Assimp: the armature node "Armature" with scale 100 and -90 deg about X under an Assimp "RootNode", the joints in metres below it (so the world is in centimetres: the character is 170 units tall), two skinned meshes ("Body", "Joints") sharing one skin named "skin", FBX end bones added as leaves ("..._end"), the clip "Armature|Wave" from 0 s',
  frame: 'glTF: Y up, +Z forward, centimetres (units_m 0.01: the file\'s world is 100 times Blender\'s metres); every position below is world space as three.js draws it',
  keyTime: (sample, fps) => r6((sample.frame - 1) / fps),  // the FBX clip starts at Blender's frame 1, at 0 s
  dropSource: true,
});
