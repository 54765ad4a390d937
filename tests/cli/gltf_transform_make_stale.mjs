// Makes stale TSK_torque_skinning assets with the glTF-Transform API: the extension survives (the
// plugin's test-only setTestOnlySkipStaleCheck bypasses its write check) but the mesh it was fitted on
// was changed the way `reorder`, `weld` and `optimize` change it. torqueskin must refuse each one.
//
//   GLTF_TRANSFORM_CLI=<npm prefix>/node_modules/@gltf-transform/cli \
//     node gltf_transform_make_stale.mjs PLUGIN_DIR FITTED.glb OUT_DIR
//
// Writes OUT_DIR/stale_<case>.glb and prints one line per case: "case <case> <what changed>".
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [pluginDir, input, outDir] = process.argv.slice(2);
if (!outDir) {
  console.error('usage: node gltf_transform_make_stale.mjs PLUGIN_DIR FITTED.glb OUT_DIR');
  process.exit(2);
}
const plugin = (p) => import(pathToFileURL(path.join(path.resolve(pluginDir), p)).href);
const { importGltfTransform, importBeside } = await plugin('src/resolve.mjs');
const { createTorqueSkinning, TSK_TORQUE_SKINNING } = await plugin('src/extension.mjs');
const { core, extensions } = await importGltfTransform();
const functions = await importBeside('@gltf-transform/functions');
const { MeshoptEncoder, MeshoptSimplifier } = await importBeside('meshoptimizer');
await MeshoptEncoder.ready;
await MeshoptSimplifier.ready;
const { TSKTorqueSkinning } = createTorqueSkinning(core);
// Transforms log their progress at INFO on stdout: keep stdout for the case list.
const logger = new core.Logger(core.Logger.Verbosity.WARN);
const io = new core.NodeIO().setLogger(logger).registerExtensions([...extensions.ALL_EXTENSIONS, TSKTorqueSkinning]);

const mesh = (doc) => doc.getRoot().listMeshes()[0];

const cases = {
  // meshopt's vertex cache / fetch reorder: triangles and vertices permuted.
  reorder: ['vertices and triangles reordered (meshopt reorder)', (doc) => doc.transform(functions.reorder({ encoder: MeshoptEncoder, target: 'size' }))],
  // Vertices reversed, indices remapped: the same triangles, a pure vertex permutation.
  permute: [
    'vertex order reversed, indices remapped',
    (doc) => {
      for (const prim of mesh(doc).listPrimitives()) {
        const n = prim.getAttribute('POSITION').getCount();
        const remap = new Uint32Array(n).map((_, i) => n - 1 - i);
        functions.compactPrimitive(prim, remap, n);
      }
    },
  ],
  // weld (renumbers to first appearance in the index buffer), with the plugin's repair bypassed.
  weld: ['vertices renumbered by weld (weld map not followed)', (doc) => doc.transform(functions.weld())],
  // optimize-style: weld, simplify to half the triangles, quantize.
  optimize: [
    'welded, simplified (ratio 0.5), quantized',
    (doc) => doc.transform(functions.weld(), functions.simplify({ simplifier: MeshoptSimplifier, ratio: 0.5, error: 0.01 }), functions.quantize()),
  ],
  // quantize alone: the same vertex count and order, positions rounded to 12 bits and the inverse
  // bind matrices changed to compensate.
  quantize: ['positions quantized (12 bits), inverse bind matrices rescaled', (doc) => doc.transform(functions.quantize({ quantizePosition: 12 }))],
  // A position moved: one vertex of the bind mesh displaced by 1% of the bounding-box diagonal.
  edit: [
    'one bind position moved by 1% of the diagonal',
    (doc) => {
      const pos = mesh(doc).listPrimitives()[0].getAttribute('POSITION');
      const [lo, hi] = [pos.getMin([]), pos.getMax([])];
      const d = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
      const v = Math.floor(pos.getCount() / 2);
      const p = pos.getElement(v, []);
      p[1] += 0.01 * d;
      pos.setElement(v, p);
    },
  ],
};

for (const [name, [what, apply]] of Object.entries(cases)) {
  const doc = (await io.read(input)).setLogger(logger);
  const ext = doc.getRoot().listExtensionsUsed().find((e) => e.extensionName === TSK_TORQUE_SKINNING);
  if (!ext) throw new Error(`${input}: no ${TSK_TORQUE_SKINNING}`);
  ext.setTestOnlySkipStaleCheck(true);
  await apply(doc);
  const out = path.join(outDir, `stale_${name}.glb`);
  await io.write(out, doc);
  console.log(`case ${name} ${what}`);
}
