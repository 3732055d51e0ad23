// kine beside three.js's SkeletonUtils.retargetClip, on the same inputs, read by three.js
// (issue 21, item 8): Blender's mocap-style walk (walk_blender.bvh) onto the Mixamo character
// as Blender exports it (mixamo_blender.glb: armature scaled 0.01 and turned 90 degrees).
//
//   node tests/data/foreign/compare_retarget.mjs KINE [--dir FOLDER] [--out WORK] [--json]
//
// Rows:
// - kine: `KINE retarget walk_blender.bvh --to mixamo_blender.glb [--contacts] -o WORK/kine.glb`,
//   the output read by three.js's GLTFLoader and played by its AnimationMixer.
// - three.js: the character loaded by GLTFLoader, the walk by BVHLoader, retargeted by
//   SkeletonUtils.retargetClip onto the character's SkinnedMesh and played by an AnimationMixer
//   on that mesh: first as a web developer first calls it (a bone-name map and the source's hip
//   bone), then with the three fixes this rig needs (the BVH's position channels replacing
//   OFFSET, as Blender wrote them; localOffsets from the character's rest; Skeleton.pose kept
//   to the loaded rest), then with `scale` as well (the ratio of hip heights).
// Both are measured the same way, with three.js as the reader (see measureClip):
//   slide: the largest drift of a foot joint during each of the source's stances (Blender's
//          truth, walk_blender.truth.json: the frames the foot is still), from its first frame;
//   foot lift: the planted foot joint's height off its rest height, worst over the stances;
//   hips: the hips' height through the walk against the source's scaled to the character
//         (source hips x the character's standing hip height / the source's), worst difference;
//   mesh: the skinned mesh's height as drawn (SkinnedMesh.applyBoneTransform over every vertex)
//         at rest against the input's, and the tallest it is drawn in the walk;
//   travel: the hips' horizontal travel, first to last frame, against the source's scaled by
//           the ratio of leg lengths (thigh joint to ankle joint at rest, each rig as three.js
//           reads it);
//   rotations: each mapped joint's world rotation off its rest against the source joint's, the
//              largest angle over the walk.
// It checks kine's promises (exit 0; mesh height within 1% at rest, and in the walk within 1% of
// three.js's set-up retargetClip; planted feet within 1 cm; travel within 3% of the scaled
// source's; on this walk, whose proportions scale alike, no joint turned more than 1 degree off
// the source's), prints the table, and exits 1 when one is missed; 77 (ctest's skip) when
// three.js is not installed; 2 for bad arguments or unreadable inputs.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const SKIP = 77;

function usage(msg) {
  if (msg) process.stderr.write('compare_retarget: ' + msg + '\n');
  process.stderr.write('usage: node compare_retarget.mjs KINE [--dir FOLDER] [--out WORK] [--json]\n');
  process.exit(2);
}

const args = { kine: null, dir: here, out: null, json: false };
{
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--dir' || a === '--out') { if (i + 1 >= argv.length) usage(a + ' needs a value'); args[a.slice(2)] = argv[++i]; }
    else if (a === '--json') args.json = true;
    else if (a === '-h' || a === '--help') usage();
    else if (a.startsWith('--')) usage('unknown option ' + a);
    else if (args.kine === null) args.kine = a;
    else usage('one kine binary only');
  }
  if (args.kine === null) usage('no kine binary');
}

let measureModule;
try {
  measureModule = await import('./measure_three.mjs');
  measureModule.threeDir();
} catch (e) {
  process.stdout.write('compare_retarget: skipped: ' + (e && e.message ? e.message : String(e)) + '\n');
  process.exit(SKIP);
}
const { loadGltf, loadThree, threeDir } = measureModule;
const { THREE } = await loadThree();
const { BVHLoader } = await import(pathToFileURL(path.join(threeDir(), 'examples/jsm/loaders/BVHLoader.js')).href);
const SkeletonUtils = await import(pathToFileURL(path.join(threeDir(), 'examples/jsm/utils/SkeletonUtils.js')).href);

const CHARACTER = 'mixamo_blender';
const WALK = 'walk_blender';
const characterFile = path.join(args.dir, CHARACTER + '.glb');
const walkFile = path.join(args.dir, WALK + '.bvh');
const readJson = (f) => {
  try { return JSON.parse(fs.readFileSync(f, 'utf8')); } catch (e) { process.stderr.write(`compare_retarget: ${f}: ${e.message}\n`); process.exit(2); }
};
const characterTruth = readJson(path.join(args.dir, CHARACTER + '.truth.json'));
const walkTruth = readJson(path.join(args.dir, WALK + '.truth.json'));

// The source's joint name -> the character's (three.js's sanitised names: "mixamorig:Hips"
// loads as "mixamorigHips"), the map a web developer writes for a Mixamo character.
const SOURCE_OF = {};
for (const n of ['Hips', 'Spine', 'Spine1', 'Spine2', 'Neck', 'Head']) SOURCE_OF['mixamorig' + n] = n;
for (const side of ['Left', 'Right']) {
  for (const n of ['Shoulder', 'Arm', 'ForeArm', 'Hand', 'UpLeg', 'Leg', 'Foot', 'ToeBase']) SOURCE_OF['mixamorig' + side + n] = side + n;
}
const HIPS = 'mixamorigHips';
const FEET = { left: 'mixamorigLeftFoot', right: 'mixamorigRightFoot' };
const THIGHS = { left: 'mixamorigLeftUpLeg', right: 'mixamorigRightUpLeg' };

const v = new THREE.Vector3();
const worldOf = (o) => o.getWorldPosition(v).toArray();
const worldTurnOf = (o) => { const q = new THREE.Quaternion(); o.matrixWorld.decompose(new THREE.Vector3(), q, new THREE.Vector3()); return q; };
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// The skinned meshes' vertical extent as three.js draws them.
function meshBounds(root) {
  let lo = Infinity, hi = -Infinity;
  root.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    const pos = o.geometry.attributes.position;
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i);
      o.applyBoneTransform(i, v);
      v.applyMatrix4(o.matrixWorld);
      lo = Math.min(lo, v.y); hi = Math.max(hi, v.y);
    }
  });
  return { min: lo, max: hi, height: hi - lo };
}

function boneNamed(root, name) {
  let found = null;
  root.traverse((o) => { if (!found && o.isBone && o.name === name) found = o; });
  if (!found) throw new Error(`no bone ${name}`);
  return found;
}

// The walk as three.js's BVHLoader reads it, with one correction: BVHLoader adds position
// channels to OFFSET, Blender (which wrote the file) and Assimp replace OFFSET with them
// (README.md, "Agreement of the readers"). Read as three.js reads it, the hips walk 1.9 m up.
function loadWalk({ replaceOffset }) {
  const res = new BVHLoader().parse(fs.readFileSync(walkFile, 'utf8'));
  if (replaceOffset) {
    for (const track of res.clip.tracks) {
      if (!track.name.endsWith('.position')) continue;
      const bone = res.skeleton.getBoneByName(track.name.slice(0, -'.position'.length));
      for (let i = 0; i < track.values.length; i += 3) {
        track.values[i] -= bone.position.x; track.values[i + 1] -= bone.position.y; track.values[i + 2] -= bone.position.z;
      }
    }
  }
  return res;
}

// The source walk's own figures, played by three.js: hips per frame, legs at rest.
function sourceFigures() {
  const res = loadWalk({ replaceOffset: true });
  const root = new THREE.Group();
  root.add(res.skeleton.bones[0]);
  root.updateMatrixWorld(true);
  const b = (n) => res.skeleton.getBoneByName(n);
  const leg = (dist(worldOf(b('LeftUpLeg')), worldOf(b('LeftFoot'))) + dist(worldOf(b('RightUpLeg')), worldOf(b('RightFoot')))) / 2;
  const restHips = worldOf(b('Hips'));
  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(res.clip);
  action.play();
  const frames = walkTruth.frames;
  const hips = [];
  const feet = { left: [], right: [] };
  const turns = [];  // per frame: source joint name -> world rotation times the inverse of its rest's
  const restTurn = Object.fromEntries(Object.values(SOURCE_OF).map((n) => [n, worldTurnOf(b(n)).invert()]));
  for (let f = 0; f < frames; f++) {
    mixer.setTime(f * walkTruth.frame_time);
    root.updateMatrixWorld(true);
    turns.push(Object.fromEntries(Object.values(SOURCE_OF).map((n) => [n, worldTurnOf(b(n)).multiply(restTurn[n])])));
    hips.push(worldOf(b('Hips')));
    feet.left.push(worldOf(b('LeftFoot')));
    feet.right.push(worldOf(b('RightFoot')));
  }
  return { leg, restHips, hips, feet, frames, turns };
}

// The stances the source plants (Blender's truth), long enough to slide: frames inside each.
function stances() {
  const out = [];
  for (const p of walkTruth.planted) {
    if (p.joint !== 'LeftFoot' && p.joint !== 'RightFoot') continue;
    if (p.last_frame - p.first_frame < 6) continue;  // cut by the clip's start or end
    out.push({ foot: p.foot, first: p.first_frame + 1, last: p.last_frame - 1 });
  }
  return out;
}

// Plays CLIP on MIXER_ROOT frame by frame (frame f at f / fps) and measures the character in SCENE.
function measureClip(scene, mixerRoot, clip, source, restCharacter) {
  const mixer = new THREE.AnimationMixer(mixerRoot);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const hips = boneNamed(scene, HIPS);
  const feet = { left: boneNamed(scene, FEET.left), right: boneNamed(scene, FEET.right) };
  const track = { hips: [], left: [], right: [], meshMin: [], meshHeight: [] };
  const mapped = Object.keys(SOURCE_OF).map((n) => boneNamed(scene, n));
  let turnOff = 0, turnOffBone = null;
  for (let f = 0; f < source.frames; f++) {
    mixer.setTime(f * walkTruth.frame_time);
    scene.updateMatrixWorld(true);
    for (const bone of mapped) {
      const q = worldTurnOf(bone).multiply(restCharacter.restTurnInverse[bone.name]);
      const angle = q.angleTo(source.turns[f][SOURCE_OF[bone.name]]);
      if (angle > turnOff) { turnOff = angle; turnOffBone = bone.name; }
    }
    track.hips.push(worldOf(hips));
    track.left.push(worldOf(feet.left));
    track.right.push(worldOf(feet.right));
    const drawn = meshBounds(scene);
    track.meshMin.push(drawn.min);
    track.meshHeight.push(drawn.height);
  }
  let slide = 0, lift = 0;
  for (const s of stances()) {
    const p = track[s.foot];
    for (let f = s.first; f <= s.last; f++) {
      slide = Math.max(slide, dist(p[f], p[s.first]));
      lift = Math.max(lift, Math.abs(p[f][1] - restCharacter.feet[s.foot][1]));
    }
  }
  const hipRatio = restCharacter.hips[1] / source.restHips[1];
  let hipsOff = 0;
  for (let f = 0; f < source.frames; f++) hipsOff = Math.max(hipsOff, Math.abs(track.hips[f][1] - source.hips[f][1] * hipRatio));
  const horizontal = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);
  const travel = horizontal(track.hips[source.frames - 1], track.hips[0]);
  const sourceTravel = horizontal(source.hips[source.frames - 1], source.hips[0]);
  const expectedTravel = sourceTravel * restCharacter.leg / source.leg;
  return {
    slide_m: slide,
    foot_lift_m: lift,
    hips_off_m: hipsOff,
    hips_walk_first_m: track.hips[0][1],
    hips_expected_first_m: source.hips[0][1] * hipRatio,
    travel_m: travel,
    travel_expected_m: expectedTravel,
    travel_off: travel / expectedTravel - 1,
    lowest_vertex_m: Math.min(...track.meshMin),
    walk_mesh_height_m: Math.max(...track.meshHeight),
    turn_off_degrees: turnOff * 180 / Math.PI,
    turn_off_joint: turnOffBone,
  };
}

// The character at rest as three.js reads the input file.
async function restOf(file) {
  const { gltf } = await loadGltf(file);
  const s = gltf.scene;
  const w = (n) => worldOf(boneNamed(s, n));
  const leg = (dist(w(THIGHS.left), w(FEET.left)) + dist(w(THIGHS.right), w(FEET.right))) / 2;
  const restTurnInverse = Object.fromEntries(Object.keys(SOURCE_OF).map((n) => [n, worldTurnOf(boneNamed(s, n)).invert()]));
  return { hips: w(HIPS), feet: { left: w(FEET.left), right: w(FEET.right) }, leg, mesh: meshBounds(s), restTurnInverse };
}

// three.js: retargetClip onto the character's first SkinnedMesh (its two meshes share the bones).
async function threeRetarget(source, restCharacter, { replaceOffset, localOffsets, keepRest, scale }) {
  const { gltf } = await loadGltf(characterFile);
  const scene = gltf.scene;
  let mesh = null;
  scene.traverse((o) => { if (!mesh && o.isSkinnedMesh) mesh = o; });
  if (keepRest) {
    // retarget() starts from Skeleton.pose(), which rebuilds each bone from its inverse bind
    // matrix as if a bone without a bone parent had no transform above it; here the
    // armature node (0.01, 90 degrees) is above the hips, so pose() leaves the hips with the
    // bind pose's world as their local (the character 1e-4 times its size once played).
    // Kept: pose() puts back the bones' rest as loaded.
    const rest = mesh.skeleton.bones.map((b) => [b.position.clone(), b.quaternion.clone(), b.scale.clone()]);
    mesh.skeleton.pose = function pose() {
      this.bones.forEach((b, i) => { b.position.copy(rest[i][0]); b.quaternion.copy(rest[i][1]); b.scale.copy(rest[i][2]); });
      scene.updateMatrixWorld(true);
    };
  }
  const walk = loadWalk({ replaceOffset });
  const options = { names: SOURCE_OF, hip: 'Hips' };
  if (scale !== undefined) options.scale = scale;  // multiplies the hips' position
  if (localOffsets) {
    // The BVH's rest has every joint's world rotation the identity; the character's bones
    // (Blender's: Y along the bone) do not, so each keeps its rest world rotation on top of
    // the source's: three.js's localOffsets, keyed by the character's bone names.
    const q = new THREE.Quaternion(), p = new THREE.Vector3(), s = new THREE.Vector3();
    options.localOffsets = {};
    for (const b of mesh.skeleton.bones) {
      if (!SOURCE_OF[b.name]) continue;
      b.matrixWorld.decompose(p, q, s);
      options.localOffsets[b.name] = new THREE.Matrix4().makeRotationFromQuaternion(q);
    }
  }
  const clip = SkeletonUtils.retargetClip(mesh, walk.skeleton, walk.clip, options);
  mesh.skeleton.pose();
  const rest = meshBounds(scene);
  return { ...measureClip(scene, mesh, clip, source, restCharacter), mesh_height_m: rest.height };
}

async function kineRetarget(source, restCharacter, options) {
  const work = args.out ?? fs.mkdtempSync(path.join(os.tmpdir(), 'kine-compare-'));
  fs.mkdirSync(work, { recursive: true });
  const out = path.join(work, options.length ? 'kine-contacts.glb' : 'kine.glb');
  const argv = ['retarget', walkFile, '--to', characterFile, ...options, '-o', out];
  let said;
  try {
    said = execFileSync(args.kine, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  } catch (e) {
    process.stderr.write(`compare_retarget: kine ${argv.join(' ')} exited ${e.status}:\n${e.stdout ?? ''}${e.stderr ?? ''}`);
    return { failed: `kine retarget exited ${e.status}` };
  }
  const { gltf } = await loadGltf(out);
  const clip = gltf.animations.find((c) => c.name === WALK);
  if (!clip) return { failed: `${out} has no animation ${WALK} (it has ${gltf.animations.map((c) => c.name).join(', ')})` };
  const rest = meshBounds(gltf.scene);
  const result = { ...measureClip(gltf.scene, gltf.scene, clip, source, restCharacter), mesh_height_m: rest.height, said: said.trim() };
  if (!args.out) fs.rmSync(work, { recursive: true, force: true });
  return result;
}

const source = sourceFigures();
const restCharacter = await restOf(characterFile);
const truthHeight = characterTruth.rest.mesh_height;
const hipRatio = restCharacter.hips[1] / source.restHips[1];
const legRatio = restCharacter.leg / source.leg;
const threeSetUp = { replaceOffset: true, localOffsets: true, keepRest: true };
const rows = [
  { who: 'kine retarget --contacts', ...(await kineRetarget(source, restCharacter, ['--contacts'])) },
  { who: 'kine retarget', ...(await kineRetarget(source, restCharacter, [])) },
  { who: 'three.js retargetClip: names, hip', ...(await threeRetarget(source, restCharacter, { replaceOffset: false, localOffsets: false, keepRest: false })) },
  { who: 'three.js retargetClip: names, hip + 3 fixes', ...(await threeRetarget(source, restCharacter, threeSetUp)) },
  { who: `three.js retargetClip: names, hip + 3 fixes, scale ${hipRatio.toFixed(3)}`, ...(await threeRetarget(source, restCharacter, { ...threeSetUp, scale: hipRatio })) },
];

const cm = (x) => (x * 100).toFixed(1) + ' cm';
const pct = (x) => { const v = Math.round(x * 1000) / 10 + 0; return (v >= 0 ? '+' : '') + v.toFixed(1) + '%'; };
const lines = [];
lines.push(`${WALK}.bvh (hips ${source.restHips[1].toFixed(3)} m, legs ${source.leg.toFixed(3)} m) onto ${CHARACTER}.glb ` +
  `(mesh ${truthHeight.toFixed(3)} m, hips ${restCharacter.hips[1].toFixed(3)} m, legs ${restCharacter.leg.toFixed(3)} m), read by three.js r${THREE.REVISION}:`);
lines.push('');
lines.push('| retarget | foot slide in stances (max) | planted foot off its rest height (max) | hips off the source\'s x ' + hipRatio.toFixed(3) + ' (max) | ' +
  'mesh height as drawn: rest, tallest in the walk | root travel vs the source\'s x ' + legRatio.toFixed(3) + ' (legs) | joint rotations off the source\'s (max) |');
lines.push('|---|---|---|---|---|---|---|');
for (const r of rows) {
  if (r.failed) { lines.push(`| ${r.who} | ${r.failed} | | | | | |`); continue; }
  lines.push(`| ${r.who} | ${cm(r.slide_m)} | ${cm(r.foot_lift_m)} | ${cm(r.hips_off_m)} | ${r.mesh_height_m.toFixed(3)} m (${pct(r.mesh_height_m / truthHeight - 1)}), ${r.walk_mesh_height_m.toFixed(3)} m | ` +
    `${r.travel_m.toFixed(3)} m of ${r.travel_expected_m.toFixed(3)} m (${pct(r.travel_off)}) | ${r.turn_off_degrees.toFixed(1)} deg${r.turn_off_degrees >= 0.05 ? ' (' + r.turn_off_joint + ')' : ''} |`);
}

// kine's promises (issue 21): mesh within 1%, planted feet within 1 cm, travel scaled by the legs.
const k = rows[0];
const misses = [];
if (k.failed) misses.push(k.failed);
else {
  if (Math.abs(k.mesh_height_m / truthHeight - 1) > 0.01) misses.push(`mesh height ${k.mesh_height_m.toFixed(4)} m, not within 1% of ${truthHeight} m`);
  if (k.slide_m > 0.01) misses.push(`a planted foot slides ${cm(k.slide_m)} (promise: at most 1 cm)`);
  const three = rows[3];
  if (!three.failed && Math.abs(k.walk_mesh_height_m / three.walk_mesh_height_m - 1) > 0.01) {
    misses.push(`the mesh in the walk at most ${k.walk_mesh_height_m.toFixed(4)} m tall, not within 1% of three.js retargetClip's ${three.walk_mesh_height_m.toFixed(4)} m`);
  }
  if (k.turn_off_degrees > 1) misses.push(`${k.turn_off_joint} turned ${k.turn_off_degrees.toFixed(1)} degrees off the source's (this walk needs no correction on this character: at most 1 degree)`);
  if (Math.abs(k.travel_off) > 0.03) misses.push(`travel ${k.travel_m.toFixed(3)} m, ${pct(k.travel_off)} off ${k.travel_expected_m.toFixed(3)} m (promise: within 3%)`);
}

if (args.json) process.stdout.write(JSON.stringify({ source: { hips_m: source.restHips[1], leg_m: source.leg }, character: { mesh_height_m: truthHeight, hips_m: restCharacter.hips[1], leg_m: restCharacter.leg }, rows, misses }, null, 1) + '\n');
else process.stdout.write(lines.join('\n') + '\n' + (k.said ? '\nkine said:\n' + k.said + '\n' : ''));
for (const m of misses) process.stderr.write('compare_retarget: kine misses its promise: ' + m + '\n');
process.exit(misses.length ? 1 : 0);
