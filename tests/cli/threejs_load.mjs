// Loads a GLB with three.js' GLTFLoader in Node (GLTFLoader.parse on the file's bytes), plays its
// clips with an AnimationMixer, and prints what it found, one line each:
//
//   node threejs_load.mjs --modules <folder holding node_modules/three> FILE.glb CLIP...
//
// Fails (exit 1) when parsing throws or reports an error, when a CLIP named is not among the loaded
// animations or has no track, when the scene holds no SkinnedMesh with a bound skeleton, or when
// playing a clip throws or leaves a bone's rotation non-finite. three.js (0.187) has no
// KHR_animation_pointer support: it skips such channels (its loader `continue`s on a target without
// a node), so the clip keeps only its joint tracks; what this checks is that the animated asset loads.
//
// Globals: Node 20 has TextDecoder, Blob and URL; the loader needs no DOM for an asset without
// images (it fails clearly, naming the image, when one has them: the fitted samples have none).
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const at = args.indexOf('--modules');
if (at < 0 || args.length < at + 3) {
  console.error('usage: node threejs_load.mjs --modules <npm folder> FILE.glb CLIP...');
  process.exit(2);
}
const modules = args[at + 1];
const [file, ...clips] = args.filter((_, i) => i !== at && i !== at + 1);
const threeDir = path.join(modules, 'node_modules', 'three');
const THREE = await import(pathToFileURL(path.join(threeDir, 'build', 'three.module.js')).href);
const { GLTFLoader } = await import(pathToFileURL(path.join(threeDir, 'examples', 'jsm', 'loaders', 'GLTFLoader.js')).href);
const version = JSON.parse(fs.readFileSync(path.join(threeDir, 'package.json'), 'utf8')).version;

// The loader reports problems through console.warn / console.error as well as onError: collect them.
const warnings = [];
for (const level of ['warn', 'error']) {
  const original = console[level];
  console[level] = (...m) => {
    warnings.push(`${level}: ${m.join(' ')}`);
    original(...m);
  };
}

const bytes = fs.readFileSync(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
let gltf;
try {
  gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, path.dirname(path.resolve(file)) + '/', resolve, reject));
} catch (e) {
  console.log(`FAIL ${file}: three.js ${version} GLTFLoader.parse: ${e && e.stack ? e.stack : e}`);
  process.exit(1);
}

let failures = 0;
const fail = (m) => {
  console.log(`FAIL ${file}: ${m}`);
  ++failures;
};

const names = gltf.animations.map((a) => a.name);
console.log(`${file}: three.js ${version}: ${gltf.animations.length} clip(s): ${names.join(', ')}`);
for (const name of clips) {
  const clip = gltf.animations.find((a) => a.name === name);
  if (!clip) fail(`clip '${name}' not loaded (clips: ${names.join(', ') || 'none'})`);
  else if (!clip.tracks.length) fail(`clip '${name}' has no track`);
  else console.log(`clip ${name}: ${clip.duration.toFixed(3)} s, tracks ${clip.tracks.map((t) => `${t.name} (${t.times.length} keys)`).join(', ')}`);
}

const skinned = [];
gltf.scene.traverse((o) => {
  if (o.isSkinnedMesh) skinned.push(o);
});
if (!skinned.length) fail('no SkinnedMesh in the scene');
for (const mesh of skinned) {
  const bones = mesh.skeleton ? mesh.skeleton.bones.length : 0;
  const vertices = mesh.geometry.getAttribute('position') ? mesh.geometry.getAttribute('position').count : 0;
  if (!bones) fail(`SkinnedMesh '${mesh.name}' has no skeleton`);
  if (!mesh.geometry.getAttribute('skinIndex') || !mesh.geometry.getAttribute('skinWeight')) fail(`SkinnedMesh '${mesh.name}' has no skin attributes`);
  console.log(`SkinnedMesh ${mesh.name}: ${vertices} vertices, ${bones} bones`);
}

// Each clip named moves the bones it animates: at mid clip some bone's rotation is off its rest.
const rest = new Map();
for (const mesh of skinned) for (const bone of mesh.skeleton.bones) rest.set(bone, bone.quaternion.clone());
for (const name of clips) {
  const clip = gltf.animations.find((a) => a.name === name);
  if (!clip || !clip.tracks.length) continue;
  const mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(clip).play();
  mixer.setTime(clip.duration / 2);
  const moved = [...rest].filter(([bone, q]) => bone.quaternion.angleTo(q) > 1e-3).map(([bone]) => bone.name);
  if (!moved.length) fail(`clip '${name}' moves no bone at ${clip.duration / 2} s`);
  else console.log(`clip ${name} at ${(clip.duration / 2).toFixed(2)} s moves ${moved.join(', ')}`);
  mixer.stopAllAction();
  mixer.setTime(0);
  for (const [bone, q] of rest) bone.quaternion.copy(q);
}

// Play every clip through its duration: the bindings resolve, and bones stay finite.
const mixer = new THREE.AnimationMixer(gltf.scene);
for (const clip of gltf.animations) {
  try {
    const action = mixer.clipAction(clip);
    action.play();
    for (let t = 0; t <= clip.duration + 1e-9; t += clip.duration / 8 || 1) {
      mixer.setTime(t);
      for (const mesh of skinned)
        for (const bone of mesh.skeleton.bones) if (![...bone.quaternion.toArray(), ...bone.position.toArray()].every(Number.isFinite)) fail(`clip '${clip.name}' at ${t} s: bone '${bone.name}' not finite`);
    }
    action.stop();
  } catch (e) {
    fail(`playing clip '${clip.name}': ${e && e.stack ? e.stack : e}`);
  }
}
// three.js warns about a pointer channel it skips? Report every warning; only the loader's errors fail.
for (const w of warnings) console.log(`three.js said: ${w}`);
if (warnings.some((w) => w.startsWith('error:'))) fail('the loader logged an error');
process.exit(failures ? 1 : 0);
