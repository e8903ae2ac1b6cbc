// Validates a glTF 2.0 file (.glb or .gltf) with the Khronos glTF validator.
//
//   node validate.mjs [--strict] FILE
//
// Prints the validator's report (JSON) and exits 0 when the file has no errors,
// 1 when it has errors (or, with --strict, warnings), and 2 when the file could
// not be read or the command line is wrong. tests/io runs it on what
// GltfRecorder writes.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const args = process.argv.slice(2);
const strict = args.includes('--strict');
const files = args.filter((a) => a !== '--strict');
if (files.length !== 1) {
  console.error('usage: node validate.mjs [--strict] FILE.glb');
  process.exit(2);
}
const file = files[0];

let bytes;
try {
  bytes = new Uint8Array(await readFile(file));
} catch (e) {
  console.error(`validate: cannot read ${file}: ${e.message}`);
  process.exit(2);
}

let report;
try {
  report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // report every issue, not only the first hundred
    // The .glb is self-contained: any external reference is itself a defect.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
} catch (e) {
  console.error(`validate: ${file} is not glTF: ${e}`);
  process.exit(2);
}

console.log(JSON.stringify(report, null, 2));
const { numErrors, numWarnings } = report.issues;
console.error(`validate: ${file}: ${numErrors} errors, ${numWarnings} warnings`);
process.exit(numErrors > 0 || (strict && numWarnings > 0) ? 1 : 0);
