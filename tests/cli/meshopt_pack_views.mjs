// Compresses the bufferViews of a GLB with EXT_meshopt_compression at the JSON level, keeping every
// other byte and extension as it is (glTF-Transform and gltfpack drop extensions they do not know,
// TSK_torque_skinning among them). Laid out as gltfpack -cc does: compressed bytes in buffer 0 (the
// BIN chunk), a uri-less fallback buffer 1 that the compressed views point at. Views with a byteStride
// become ATTRIBUTES, index views TRIANGLES (INDICES when not a triangle list), other views of a
// multiple of 4 bytes ATTRIBUTES of stride 4; the rest stay plain in buffer 0. No filter: lossless.
// The encoder is npm meshoptimizer's (WebAssembly, bitstream version 0), not the C library torqueskin
// decodes with.
//
//   node meshopt_pack_views.mjs --modules <npm folder holding node_modules/meshoptimizer> IN.glb OUT.glb
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = process.argv.slice(2);
const at = args.indexOf('--modules');
if (at < 0 || args.length !== 4) {
  console.error('usage: node meshopt_pack_views.mjs --modules <npm folder> IN.glb OUT.glb');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(args[at + 1]), 'package.json'));
const [input, output] = args.filter((_, i) => i !== at && i !== at + 1);
const { MeshoptEncoder } = require('meshoptimizer');
await MeshoptEncoder.ready;

const file = fs.readFileSync(input);
if (file.readUInt32LE(0) !== 0x46546c67) throw new Error(`${input}: not a GLB`);
const jsonLength = file.readUInt32LE(12);
const doc = JSON.parse(file.subarray(20, 20 + jsonLength).toString('utf8'));
const binStart = 20 + jsonLength + 8;
const bin = file.subarray(binStart, binStart + file.readUInt32LE(20 + jsonLength));
if ((doc.buffers ?? []).length !== 1) throw new Error(`${input}: expected one buffer`);

const pad4 = (n) => (n + 3) & ~3;
const chunks = [];
let packed = 0;
let fallback = 0;
const append = (bytes) => {
  const offset = packed;
  chunks.push(Buffer.from(bytes));
  packed += bytes.length;
  const extra = pad4(packed) - packed;
  if (extra) chunks.push(Buffer.alloc(extra));
  packed += extra;
  return offset;
};
doc.bufferViews.forEach((view, index) => {
  const data = bin.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
  let mode = 'ATTRIBUTES';
  let stride = view.byteStride ?? 0;
  if (!stride && view.target === 34963) {
    const accessor = doc.accessors.find((a) => a.bufferView === index);
    stride = accessor && accessor.componentType === 5125 ? 4 : 2;
    mode = (view.byteLength / stride) % 3 === 0 ? 'TRIANGLES' : 'INDICES';
  } else if (!stride && view.byteLength % 4 === 0) {
    stride = 4;
  }
  if (!stride) {
    view.buffer = 0;
    view.byteOffset = append(data);
    return;
  }
  const count = view.byteLength / stride;
  // A copy: the index encoders view it as 16/32-bit integers, which needs an aligned buffer.
  const encoded = MeshoptEncoder.encodeGltfBuffer(new Uint8Array(data), count, stride, mode);
  const offset = append(encoded);
  view.buffer = 1;
  view.byteOffset = fallback;
  fallback = pad4(fallback + view.byteLength);
  view.extensions = view.extensions ?? {};
  view.extensions.EXT_meshopt_compression = { buffer: 0, byteOffset: offset, byteLength: encoded.length, byteStride: stride, mode, count };
});
doc.buffers = [{ byteLength: packed }, { byteLength: fallback, extensions: { EXT_meshopt_compression: { fallback: true } } }];
for (const list of ['extensionsUsed', 'extensionsRequired']) {
  doc[list] = doc[list] ?? [];
  if (!doc[list].includes('EXT_meshopt_compression')) doc[list].push('EXT_meshopt_compression');
}
let text = Buffer.from(JSON.stringify(doc), 'utf8');
text = Buffer.concat([text, Buffer.alloc(pad4(text.length) - text.length, 0x20)]);
const body = Buffer.concat(chunks);
const header = Buffer.alloc(12);
header.writeUInt32LE(0x46546c67, 0);
header.writeUInt32LE(2, 4);
header.writeUInt32LE(12 + 8 + text.length + 8 + body.length, 8);
const chunk = (type, bytes) => {
  const h = Buffer.alloc(8);
  h.writeUInt32LE(bytes.length, 0);
  h.writeUInt32LE(type, 4);
  return Buffer.concat([h, bytes]);
};
fs.writeFileSync(output, Buffer.concat([header, chunk(0x4e4f534a, text), chunk(0x004e4942, body)]));
