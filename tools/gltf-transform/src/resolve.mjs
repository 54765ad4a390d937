// Finds the `@gltf-transform/core` (and `@gltf-transform/extensions`) module that a running
// glTF-Transform CLI uses, so that the TSK_torque_skinning classes extend that very instance (see
// extension.mjs, "Why a factory"). Node's ESM loader keys modules by resolved file URL: importing the
// file the CLI's own `import '@gltf-transform/core'` resolved to returns the CLI's module object.
//
// Where it looks, first match wins:
//   1. $GLTF_TRANSFORM_CLI: the CLI's package folder or any file inside it;
//   2. the running script (process.argv[1], symlinks resolved): `npx gltf-transform` runs
//      node_modules/@gltf-transform/cli/bin/cli.js;
//   3. the current folder, then this package's folder (API use: your own install of core).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

function packageRoot(file, name) {
  for (let dir = path.dirname(file); ; dir = path.dirname(dir)) {
    const pj = path.join(dir, 'package.json');
    if (fs.existsSync(pj)) {
      try {
        if (JSON.parse(fs.readFileSync(pj, 'utf8')).name === name) return dir;
      } catch {}
    }
    if (path.dirname(dir) === dir) return null;
  }
}

// The ESM entry of a package's "." export (conditions node/import/default), else "module"/"main".
function esmEntry(dir) {
  const pj = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8'));
  const pick = (e) => {
    if (typeof e === 'string') return e;
    if (!e || typeof e !== 'object') return null;
    if ('.' in e) return pick(e['.']);
    for (const c of ['node', 'import', 'default']) if (c in e) { const r = pick(e[c]); if (r) return r; }
    return null;
  };
  const entry = pick(pj.exports) || pj.module || pj.main;
  if (!entry) throw new Error(`${pj.name}: no ES module entry in ${dir}/package.json`);
  return { file: path.join(dir, entry), version: pj.version };
}

function cliBase() {
  const candidates = [process.env.GLTF_TRANSFORM_CLI, process.argv[1]].filter(Boolean);
  for (const c of candidates) {
    let real;
    try { real = fs.realpathSync(c); } catch { continue; }
    const probe = fs.statSync(real).isDirectory() ? path.join(real, 'package.json') : real;
    const root = packageRoot(probe, '@gltf-transform/cli');
    if (root) return path.join(root, 'package.json');
  }
  return null;
}

function bases() {
  return [cliBase(), path.join(process.cwd(), 'package.json'), path.join(here, '..', 'package.json')].filter(Boolean);
}

// Imports package `name` (its ES module entry) as the first of bases() that has @gltf-transform/core
// sees it: for the CLI, the module the CLI itself imports.
export async function importBeside(name) {
  for (const base of bases()) {
    const require = createRequire(base);
    try {
      require.resolve('@gltf-transform/core');
    } catch {
      continue;
    }
    const dir = packageRoot(require.resolve(name), name);
    if (!dir) throw new Error(`${name}: no package.json above ${require.resolve(name)}`);
    return import(pathToFileURL(esmEntry(dir).file).href);
  }
  throw new Error(`cannot find ${name} (no @gltf-transform/core install found from ${bases().join(', ')})`);
}

// Returns { core, extensions, coreVersion, from } for the CLI in use, else for the first install found.
export async function importGltfTransform() {
  const tried = [];
  for (const base of bases()) {
    const require = createRequire(base);
    let coreDir;
    try { coreDir = packageRoot(require.resolve('@gltf-transform/core'), '@gltf-transform/core'); } catch { tried.push(base); continue; }
    if (!coreDir) { tried.push(base); continue; }
    const core = esmEntry(coreDir);
    const [major, minor] = core.version.split('.').map(Number);
    if (major !== 4 || minor < 5) throw new Error(`TSK_torque_skinning needs @gltf-transform/core 4.x >= 4.5, found ${core.version} in ${coreDir}`);
    let extensions = null;
    try {
      const extDir = packageRoot(require.resolve('@gltf-transform/extensions'), '@gltf-transform/extensions');
      if (extDir) extensions = await import(pathToFileURL(esmEntry(extDir).file).href);
    } catch {}
    return { core: await import(pathToFileURL(core.file).href), extensions, coreVersion: core.version, from: base };
  }
  throw new Error(`TSK_torque_skinning: cannot find @gltf-transform/core from ${tried.join(', ')}; install @gltf-transform/cli (or core) or set GLTF_TRANSFORM_CLI`);
}
