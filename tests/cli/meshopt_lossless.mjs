// Writes IN as OUT with every bufferView of vertex, index and other numeric data compressed by
// glTF-Transform's EXT_meshopt_compression writer (npm @gltf-transform/core, /extensions and
// meshoptimizer, as @gltf-transform/cli installs them), without the reorder and quantize steps of
// `gltf-transform meshopt`: the QUANTIZE method on unquantized data uses no filter, so the bytes an
// accessor reads are exactly the input's (lossless, same vertex order).
//
//   node meshopt_lossless.mjs --modules <npm folder holding node_modules> IN.glb OUT.glb
import path from 'node:path';
import { createRequire } from 'node:module';

const args = process.argv.slice(2);
const at = args.indexOf('--modules');
if (at < 0 || args.length !== 4) {
  console.error('usage: node meshopt_lossless.mjs --modules <npm folder> IN.glb OUT.glb');
  process.exit(2);
}
const modules = args[at + 1];
const [input, output] = args.filter((_, i) => i !== at && i !== at + 1);
const require = createRequire(path.join(path.resolve(modules), 'package.json'));
const { NodeIO } = require('@gltf-transform/core');
const { EXTMeshoptCompression, KHRMeshQuantization } = require('@gltf-transform/extensions');
const { MeshoptEncoder, MeshoptDecoder } = require('meshoptimizer');

await MeshoptEncoder.ready;
await MeshoptDecoder.ready;
const io = new NodeIO()
  .registerExtensions([EXTMeshoptCompression, KHRMeshQuantization])
  .registerDependencies({ 'meshopt.encoder': MeshoptEncoder, 'meshopt.decoder': MeshoptDecoder });
const doc = await io.read(input);
doc
  .createExtension(EXTMeshoptCompression)
  .setRequired(true)
  .setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.QUANTIZE });
await io.write(output, doc);
