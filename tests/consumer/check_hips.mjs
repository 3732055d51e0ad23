// Checks the README's program against three.js: node check_hips.mjs FILE METRES_PER_UNIT LINE,
// LINE being the program's output ("frame 10 at T s: NAME at X Y Z m"). three.js reads FILE
// (GLTFLoader, or BVHLoader for a .bvh) at time T; the joint NAME's world position there, in the
// file's units times METRES_PER_UNIT (the fixture's unit, from its README), must be within
// 1 mm of the program's. three.js's BVHLoader adds a root's position channels to its OFFSET;
// Blender, which wrote the BVH fixture, and Assimp replace the OFFSET with them, as kine does:
// the root OFFSET is taken off again here.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { measure } = await import(pathToFileURL(path.join(here, '../data/foreign/measure_three.mjs')).href);

const [file, unitText, line] = process.argv.slice(2);
const m = /^frame 10 at ([-0-9.e]+) s: (.+) at ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+) m$/.exec((line || '').trim());
if (!m) {
  console.error(`check_hips: expected "frame 10 at T s: NAME at X Y Z m", got '${line}'`);
  process.exit(1);
}
const time = Number(m[1]), name = m[2], kine = [Number(m[3]), Number(m[4]), Number(m[5])];
const unit = Number(unitText);
const read = await measure(file, { animation: 0, times: [time] });
const joint = read.samples[0].joints.find((j) => j.name === name);
if (!joint) {
  console.error(`check_hips: three.js finds no joint '${name}' in ${file}`);
  process.exit(1);
}
let offset = [0, 0, 0];
if (/\.bvh$/i.test(file)) {
  const o = /ROOT[^{]*\{\s*OFFSET\s+(\S+)\s+(\S+)\s+(\S+)/.exec(fs.readFileSync(file, 'utf8'));
  offset = [Number(o[1]), Number(o[2]), Number(o[3])];
}
const three = joint.position.map((v, k) => (v - offset[k]) * unit);
const miss = Math.hypot(three[0] - kine[0], three[1] - kine[1], three[2] - kine[2]);
console.log(`${path.basename(file)}: ${name} at frame 10 (${time} s): kine ${kine.map((v) => v.toFixed(4)).join(' ')} m, ` +
            `three.js r${read.three ?? "?"} ${three.map((v) => v.toFixed(4)).join(' ')} m, ${(miss * 1000).toFixed(3)} mm apart`);
process.exit(miss <= 0.001 ? 0 : 1);
