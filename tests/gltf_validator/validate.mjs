// Runs the Khronos glTF Validator (npm package gltf-validator, installed by
// scripts/setup.sh with `npm ci` here) on each .gltf / .glb given.
//   node validate.mjs FILE...
// Prints each file's counts and every error and warning (infos and hints
// as one line each); exits 1 when any file has an error or a warning, 77
// (skipped, for CTest) when the validator is not installed, 2 on bad use.
import { readFile } from 'node:fs/promises';
import path from 'node:path';

let validator;
try {
  validator = await import('gltf-validator');
} catch (e) {
  console.log('SKIPPED: gltf-validator is not installed (run scripts/setup.sh, or npm ci in tests/gltf_validator)');
  process.exit(77);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.gltf|FILE.glb ...');
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
let failed = false;
for (const file of files) {
  let report;
  try {
    const bytes = await readFile(file);
    report = await validator.validateBytes(new Uint8Array(bytes), {
      uri: path.basename(file),
      maxIssues: 0,
      writeTimestamp: false,
      // .bin and images beside a .gltf, read from disk.
      externalResourceFunction: (uri) =>
        readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((data) => new Uint8Array(data)),
    });
  } catch (e) {
    console.log(`${file}: the validator could not run: ${e}`);
    failed = true;
    continue;
  }
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints (validator ${report.validatorVersion})`);
  for (const m of issues.messages) {
    const where = m.pointer ? ` at ${m.pointer}` : m.offset !== undefined ? ` at byte ${m.offset}` : '';
    console.log(`  ${severities[m.severity] ?? m.severity}: ${m.code}${where}: ${m.message}`);
  }
  if (issues.numErrors > 0 || issues.numWarnings > 0) failed = true;
}
process.exit(failed ? 1 : 0);
