// Runs the Khronos glTF-Validator (npm package `gltf-validator`) on glTF/GLB files and prints every
// message it reports, one line each:  <file>: <SEVERITY> <CODE> <pointer or byte offset>: <message>
//
//   node run_gltf_validator.mjs --modules <folder holding node_modules/gltf-validator> FILE...
//
// External resources (.bin buffers, images) are read from the folder of the asset, as a loader would.
// Exit status: 0 when no file has an error or a warning (infos and hints are printed, not failures),
// 1 when some file has an error or a warning, 2 when the validator could not run at all.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const SEVERITY = ['ERROR', 'WARNING', 'INFO', 'HINT'];

function usage(message) {
  console.error(`run_gltf_validator: ${message}`);
  console.error('usage: node run_gltf_validator.mjs --modules <npm folder> FILE...');
  process.exit(2);
}

const args = process.argv.slice(2);
let modules = null;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--modules') {
    if (i + 1 >= args.length) usage('--modules needs a folder');
    modules = args[++i];
  } else {
    files.push(args[i]);
  }
}
if (!modules) usage('--modules is required');
if (files.length === 0) usage('no file given');

let validator;
try {
  const require = createRequire(path.join(path.resolve(modules), 'package.json'));
  validator = require('gltf-validator');
} catch (e) {
  console.error(`run_gltf_validator: cannot load gltf-validator from ${modules}/node_modules: ${e.message}`);
  process.exit(2);
}

async function validateFile(file) {
  const full = path.resolve(file);
  const bytes = new Uint8Array(fs.readFileSync(full));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(full),
    maxIssues: 0,  // unlimited
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const resource = path.resolve(path.dirname(full), decodeURIComponent(uri));
        fs.readFile(resource, (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
      }),
  });
  const issues = report.issues;
  for (const m of issues.messages) {
    const where = m.pointer !== undefined ? m.pointer : m.offset !== undefined ? `@${m.offset}` : '';
    console.log(`${file}: ${SEVERITY[m.severity] ?? m.severity} ${m.code} ${where}: ${m.message}`);
  }
  console.log(
    `${file}: glTF-Validator ${report.validatorVersion}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
      `${issues.numInfos} infos, ${issues.numHints} hints${issues.truncated ? ' (truncated)' : ''}`,
  );
  return issues.numErrors + issues.numWarnings;
}

let failures = 0;
for (const file of files) {
  try {
    if ((await validateFile(file)) > 0) ++failures;
  } catch (e) {
    console.log(`${file}: ERROR the validator could not read the file: ${e}`);
    ++failures;
  }
}
if (failures) console.log(`run_gltf_validator: ${failures} of ${files.length} file(s) have errors or warnings`);
process.exit(failures ? 1 : 0);
