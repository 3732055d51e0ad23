// Usage: node validate.mjs FILE.gltf|FILE.glb
// Prints the validator's issue counts and messages; exits 0 only with 0 errors and 0 warnings.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import validator from 'gltf-validator';

const file = process.argv[2];
const bytes = new Uint8Array(readFileSync(file));
const report = await validator.validateBytes(bytes, {
  uri: file,
  externalResourceFunction: (uri) =>
    Promise.resolve(new Uint8Array(readFileSync(join(dirname(file), decodeURIComponent(uri))))),
});
const issues = report.issues;
console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints`);
for (const m of issues.messages) console.log(`  ${m.severity === 0 ? 'error' : m.severity === 1 ? 'warning' : m.severity === 2 ? 'info' : 'hint'} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
process.exit(issues.numErrors === 0 && issues.numWarnings === 0 ? 0 : 1);
