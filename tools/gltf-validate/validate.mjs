// Validates glTF 2.0 files (.glb or .gltf) with the Khronos glTF validator.
//
//   node validate.mjs [--strict] FILE...
//
// Prints each file's report (JSON) and a summary line per file to standard
// error, "validate: FILE: N errors, M warnings, I infos, H hints". Exits 0 when no file has an
// error (with --strict: nor a warning), 1 when one has, and 2 when a file
// cannot be read or is not glTF, or the command line is wrong. tests/io runs it
// on what GltfRecorder writes.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const args = process.argv.slice(2);
const strict = args.includes('--strict');
const files = args.filter((a) => a !== '--strict');
if (files.length === 0) {
  console.error('usage: node validate.mjs [--strict] FILE...');
  process.exit(2);
}

let status = 0;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate: cannot read ${file}: ${e.message}`);
    status = 2;
    continue;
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
    status = 2;
    continue;
  }
  console.log(JSON.stringify(report, null, 2));
  const { numErrors, numWarnings, numInfos, numHints } = report.issues;
  console.error(`validate: ${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  if (numErrors > 0 || (strict && numWarnings > 0)) status = Math.max(status, 1);
}
process.exit(status);
