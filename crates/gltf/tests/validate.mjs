// Runs the Khronos glTF validator (npm package gltf-validator) on one .glb or .gltf file and
// prints its report as JSON. Used by validator.rs; usage: node validate.mjs VALIDATOR_DIR FILE
// where VALIDATOR_DIR is the folder scripts/install-gltf-validator.sh installed into.
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const [dir, file] = process.argv.slice(2);
if (!dir || !file) {
  console.error('usage: node validate.mjs VALIDATOR_DIR FILE');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(dir), 'package.json'));
const validator = require('gltf-validator');
const bytes = new Uint8Array(await readFile(file));
const report = await validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 0,
  externalResourceFunction: (uri) => Promise.reject(new Error(`unexpected external resource ${uri}`)),
});
console.log(JSON.stringify(report, null, 2));
