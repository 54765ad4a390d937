// TSK_torque_skinning for glTF-Transform (https://gltf-transform.dev), as a factory over the
// `@gltf-transform/core` module it must extend.
//
// Why a factory: glTF-Transform tests `instanceof` against its own classes (the Extension's property
// listener, Root's child lists, Property.copy/equals, prune's attribute scan). Classes that extend
// another copy of `@gltf-transform/core` (the dual-package hazard: the CLI's copy and the one beside
// this package) depend on every such check meeting only their own copy's classes, which nothing
// guarantees. `createTorqueSkinning(core)` builds the classes
// on the very module object the caller passes: the config (gltf-transform.config.mjs) passes the
// CLI's own core, found by ./resolve.mjs; API users get them bound to their core through ../index.mjs.
//
// What it does:
// - read: the extension object of every node becomes a `TorqueSkinning` property on that node. Its
//   accessors, its skin and its nodes are held as graph references (accessors with usage 'OTHER'), so
//   `prune` keeps them and every command that renumbers (prune, dedup, partition, ...) renumbers them.
// - It snapshots what the model was fitted on (schemas/README.md, "Rest pose"; torqueskin checks the
//   same at load, libtorqueskin/src/extension/mesh_consistency.cpp): per primitive in order its mode,
//   POSITION, JOINTS_n, WEIGHTS_n, indices and morph-target POSITIONs; the default morph weights; the
//   skin's joints and inverse bind matrices; the local transform and the parent of every skin joint,
//   their ancestors and the nodes the extension names.
// - write: before anything is encoded, each snapshot is compared with the document as the commands
//   left it. A command that changed it (weld, reorder, simplify, quantize, flatten, join, draco...) is
//   refused with an error naming what changed: glTF-Transform's transforms remap primitive attributes,
//   never a third-party extension's data, so the model would be stale. A pure permutation is followed
//   instead (findPermutation, _followPermutation): vertices renumbered, exact duplicates merged,
//   triangles reordered with their corners in order (what `weld` and `reorder` do).
// - Accessors are written dense (the spec forbids `sparse`), in their own buffer views with no target
//   and no byteStride; one that a command made shared with mesh data (dedup) is split off again.

import { KHR_ANIMATION_POINTER, TRACK_TOLERANCE, channelOf, compareTracks, readPointerChannels, trackState } from './animation_pointer.mjs';

export const TSK_TORQUE_SKINNING = 'TSK_torque_skinning';

// The fields of layout version 1 that hold accessor indices (schemas/README.md).
const ACCESSOR_FIELDS = [
  ['surface', 'weldMap'],
  ['surface', 'representatives'],
  ['surface', 'restPositions'],
  ['surface', 'triangles'],
  ['poisson', 'freeVertices'],
  ['poisson', 'activeTriangles'],
  ['poisson', 'areas'],
  ['poisson', 'incidenceOffsets'],
  ['poisson', 'incidenceTriangles'],
  ['poisson', 'incidenceCorners'],
  ['poisson', 'factor', 'permutation'],
  ['poisson', 'factor', 'columnPointers'],
  ['poisson', 'factor', 'rowIndices'],
  ['poisson', 'factor', 'values'],
  ['predictors', 'restFrameInverses'],
  ['predictors', 'min'],
  ['predictors', 'max'],
  ['predictors', 'frames', 'triangleFrames'],
];

// The fields of each `torques[k]` of layout version 2 that hold accessor indices.
const CHANNEL_ACCESSOR_FIELDS = ['triangles', 'predictors'];

// The properties of layout versions 1 and 2, per object ('torques/*': every channel of version 2).
// Anything else is an addition this plugin does not know: it may hold accessor or node indices it
// cannot renumber, so it is dropped with a warning (every addition is optional by the spec's
// versioning rule, so the rest stays a valid model).
const KNOWN = {
  '': ['version', 'formulation', 'skin', 'torque', 'torques', 'features', 'blend', 'surface', 'poisson', 'predictors', 'extras'],
  torque: ['joint', 'min', 'max', 'unit', 'value', 'extras'],
  'torques/*': ['joint', 'min', 'max', 'unit', 'value', 'blend', 'triangles', 'predictors', 'extras'],
  'torques/*/blend': ['rotation', 'scaleShear', 'extras'],
  features: ['terms', 'joints', 'restRotations', 'extras'],
  blend: ['rotation', 'scaleShear', 'extras'],
  surface: ['vertexCount', 'weldMap', 'representatives', 'restPositions', 'triangles', 'extras'],
  poisson: ['freeVertices', 'activeTriangles', 'areas', 'incidenceOffsets', 'incidenceTriangles', 'incidenceCorners', 'factor', 'extras'],
  'poisson/factor': ['size', 'permutation', 'columnPointers', 'rowIndices', 'values', 'extras'],
  predictors: ['featureCount', 'restFrameInverses', 'min', 'max', 'frames', 'extras'],
  'predictors/frames': ['nodes', 'triangleFrames', 'extras'],
};

// The layout versions this plugin reads.
const VERSIONS = [1, 2];

export const REATTACH_HINT =
  'Run the command without the TSK_torque_skinning config (it then drops the extension) and re-attach the model: ' +
  '`torqueskin reattach OUT.glb --model FITTED.glb -o FIXED.glb`; or leave this command out of the pipeline for this asset.';

const getPath = (obj, path) => path.reduce((o, k) => (o == null ? undefined : o[k]), obj);
function setPath(obj, path, value) {
  let o = obj;
  for (const k of path.slice(0, -1)) o = o[k];
  o[path[path.length - 1]] = value;
}

// The objects at a KNOWN path ('*' matches every element of an array), with their paths.
function objectsAt(def, parts, prefix = []) {
  if (!parts.length) return [[prefix.join('/'), def]];
  const [head, ...rest] = parts;
  if (head === '*') return Array.isArray(def) ? def.flatMap((d, i) => objectsAt(d, rest, [...prefix, i])) : [];
  return def && typeof def === 'object' && !Array.isArray(def) && head in def ? objectsAt(def[head], rest, [...prefix, head]) : [];
}

function dropUnknown(def, logger) {
  const dropped = [];
  for (const [where, keys] of Object.entries(KNOWN)) {
    for (const [at, obj] of objectsAt(def, where ? where.split('/') : [])) {
      if (!obj || typeof obj !== 'object' || Array.isArray(obj)) continue;
      for (const key of Object.keys(obj)) {
        if (!keys.includes(key)) {
          dropped.push((at ? `${at}/` : '') + key);
          delete obj[key];
        }
      }
    }
  }
  if (dropped.length)
    logger.warn(`${TSK_TORQUE_SKINNING}: dropping properties this plugin does not know (they may hold indices it cannot renumber): ${dropped.join(', ')}.`);
}

// --- Snapshots -------------------------------------------------------------------------------------

function accessorState(accessor) {
  if (!accessor) return null;
  const array = accessor.getArray();
  return {
    type: accessor.getType(),
    componentType: accessor.getComponentType(),
    normalized: accessor.getNormalized(),
    count: accessor.getCount(),
    array: array ? array.slice() : null,
  };
}

function sameArray(a, b) {
  if (a === b) return true;
  if (!a || !b || a.length !== b.length) return false;
  for (let i = 0; i < a.length; ++i) if (a[i] !== b[i] && !(Number.isNaN(a[i]) && Number.isNaN(b[i]))) return false;
  return true;
}

// Returns null when equal, else a short description of the first difference.
function diffAccessor(before, after) {
  if (!before && !after) return null;
  if (!before) return 'added';
  if (!after) return 'removed';
  if (before.count !== after.count) return `count ${before.count} → ${after.count}`;
  if (before.type !== after.type || before.componentType !== after.componentType || before.normalized !== after.normalized)
    return `storage ${before.type}/${before.componentType}${before.normalized ? '/normalized' : ''} → ${after.type}/${after.componentType}${
      after.normalized ? '/normalized' : ''
    } (quantized)`;
  if (!sameArray(before.array, after.array)) {
    const width = before.array.length / Math.max(before.count, 1);
    let i = 0;
    while (i < before.array.length && before.array[i] === after.array[i]) ++i;
    return `values changed (first at element ${Math.floor(i / width)})`;
  }
  return null;
}

const skinningSemantics = (prim) => prim.listSemantics().filter((s) => s === 'POSITION' || /^(JOINTS|WEIGHTS)_\d+$/.test(s)).sort();

function primitiveState(prim) {
  const attributes = {};
  for (const semantic of skinningSemantics(prim)) attributes[semantic] = accessorState(prim.getAttribute(semantic));
  return {
    mode: prim.getMode(),
    attributes,
    indices: accessorState(prim.getIndices()),
    targets: prim.listTargets().map((t) => accessorState(t.getAttribute('POSITION'))),
  };
}

function nodeState(node) {
  return {
    node,
    name: node.getName(),
    translation: node.getTranslation().slice(),
    rotation: node.getRotation().slice(),
    scale: node.getScale().slice(),
    parent: node.getParentNode(),
  };
}

class Snapshot {
  constructor(node, extraNodes) {
    const mesh = node.getMesh();
    const skin = node.getSkin();
    this.meshName = mesh ? mesh.getName() : '';
    this.primitives = mesh ? mesh.listPrimitives().map(primitiveState) : [];
    this.weights = (node.getWeights().length ? node.getWeights() : mesh ? mesh.getWeights() : []).slice();
    this.joints = skin ? skin.listJoints().slice() : [];
    this.ibm = skin ? accessorState(skin.getInverseBindMatrices()) : null;
    const nodes = new Set(extraNodes);
    for (const joint of this.joints) for (let n = joint; n; n = n.getParentNode()) nodes.add(n);
    this.nodes = Array.from(nodes).map(nodeState);
  }

  // Differences between this snapshot and the node as it is now, one line each.
  diff(node) {
    const changes = [];
    const mesh = node.getMesh();
    const meshLabel = `mesh '${this.meshName || (mesh && mesh.getName()) || '?'}'`;
    const prims = mesh ? mesh.listPrimitives() : [];
    if (prims.length !== this.primitives.length) {
      changes.push(`${meshLabel}: ${this.primitives.length} primitive(s) → ${prims.length} (primitives joined, split or removed)`);
    } else {
      prims.forEach((prim, p) => {
        const before = this.primitives[p];
        const after = primitiveState(prim);
        const label = `${meshLabel} primitive ${p}`;
        if (before.mode !== after.mode) changes.push(`${label}: mode ${before.mode} → ${after.mode}`);
        const semantics = new Set([...Object.keys(before.attributes), ...Object.keys(after.attributes)]);
        for (const s of semantics) {
          const d = diffAccessor(before.attributes[s], after.attributes[s]);
          if (d) changes.push(`${label}: ${s} ${d}`);
        }
        const d = diffAccessor(before.indices, after.indices);
        if (d) changes.push(`${label}: indices ${d}`);
        if (before.targets.length !== after.targets.length)
          changes.push(`${label}: ${before.targets.length} morph target(s) → ${after.targets.length}`);
        else
          before.targets.forEach((t, i) => {
            const dt = diffAccessor(t, after.targets[i]);
            if (dt) changes.push(`${label}: morph target ${i} POSITION ${dt}`);
          });
      });
    }
    const weights = node.getWeights().length ? node.getWeights() : mesh ? mesh.getWeights() : [];
    if (!sameArray(this.weights, weights)) changes.push(`${meshLabel}: default morph weights changed`);
    const skin = node.getSkin();
    const joints = skin ? skin.listJoints() : [];
    if (joints.length !== this.joints.length || joints.some((j, i) => j !== this.joints[i]))
      changes.push(`skin: joints changed (${this.joints.length} → ${joints.length}, or reordered)`);
    const dIbm = diffAccessor(this.ibm, skin ? accessorState(skin.getInverseBindMatrices()) : null);
    if (dIbm) changes.push(`skin: inverse bind matrices ${dIbm}`);
    for (const s of this.nodes) {
      const label = `node '${s.name || '?'}'`;
      if (s.node.isDisposed()) {
        changes.push(`${label}: removed`);
        continue;
      }
      if (!sameArray(s.translation, s.node.getTranslation()) || !sameArray(s.rotation, s.node.getRotation()) || !sameArray(s.scale, s.node.getScale()))
        changes.push(`${label}: rest transform changed`);
      if (s.parent !== s.node.getParentNode()) changes.push(`${label}: parent changed (hierarchy flattened or edited)`);
    }
    return changes;
  }

}

// --- Permutations a command may make, and how the model follows them ----------------------------

const vertexKey = (state, semantics, v) =>
  semantics
    .map((s) => {
      const a = state.attributes[s];
      const w = a.array.length / a.count;
      return Array.prototype.join.call(a.array.subarray(v * w, v * w + w), ',');
    })
    .join('|');

// When the mesh differs from the snapshot only by a renumbering of its glTF vertices (exact duplicates
// may merge) and a reordering of its triangles (corners in the same order), returns
// { weldMap, representatives, perm } for the model: perm[t'] = the old welded triangle of new welded
// triangle t', or null when the triangles kept their order. Else null. A glTF vertex is identified by
// its POSITION, JOINTS_n and WEIGHTS_n (what the model reads of it); vertices alike in these are one
// welded vertex in the model, or the answer is null.
function findPermutation(snapshot, node, model) {
  const mesh = node.getMesh();
  const prims = mesh ? mesh.listPrimitives() : [];
  if (prims.length !== snapshot.primitives.length || !model.weld || !model.reps || !model.tris) return null;
  const oldKeys = [], newKeys = [], newCorners = [];
  for (let p = 0; p < prims.length; ++p) {
    const before = snapshot.primitives[p];
    const after = primitiveState(prims[p]);
    if (before.mode !== 4 || after.mode !== 4 || before.targets.length || after.targets.length) return null;
    const semantics = Object.keys(before.attributes);
    if (semantics.join() !== Object.keys(after.attributes).join() || !before.attributes.POSITION) return null;
    for (const sem of semantics) {
      const b = before.attributes[sem], a = after.attributes[sem];
      if (b.type !== a.type || b.componentType !== a.componentType || b.normalized !== a.normalized) return null;
    }
    const offset = newKeys.length;
    for (let v = 0; v < before.attributes.POSITION.count; ++v) oldKeys.push(vertexKey(before, semantics, v));
    const n = after.attributes.POSITION.count;
    for (let v = 0; v < n; ++v) newKeys.push(vertexKey(after, semantics, v));
    const idx = after.indices ? after.indices.array : Uint32Array.from({ length: n }, (_, i) => i);
    if (idx.length % 3) return null;
    for (const i of idx) {
      if (i >= n) return null;
      newCorners.push(offset + i);
    }
  }
  const { weld, reps, tris } = model;
  if (oldKeys.length !== weld.length) return null;
  const keyToWelded = new Map();
  for (let v = 0; v < oldKeys.length; ++v) {
    const w = keyToWelded.get(oldKeys[v]);
    if (w !== undefined && w !== weld[v]) return null;
    keyToWelded.set(oldKeys[v], weld[v]);
  }
  const weldMap = new Uint32Array(newKeys.length);
  const keyToNew = new Map();
  for (let v = 0; v < newKeys.length; ++v) {
    const w = keyToWelded.get(newKeys[v]);
    if (w === undefined) return null; // a vertex the model does not know
    weldMap[v] = w;
    if (!keyToNew.has(newKeys[v])) keyToNew.set(newKeys[v], v);
  }
  const representatives = new Uint32Array(reps.length);
  for (let w = 0; w < reps.length; ++w) {
    const v = keyToNew.get(oldKeys[reps[w]]);
    if (v === undefined) return null; // the representative's vertex is gone
    representatives[w] = v;
  }
  const oldTris = new Map();
  for (let t = 0; t * 3 < tris.length; ++t) {
    const key = `${tris[3 * t]},${tris[3 * t + 1]},${tris[3 * t + 2]}`;
    if (!oldTris.has(key)) oldTris.set(key, []);
    oldTris.get(key).push(t);
  }
  for (const list of oldTris.values()) list.reverse(); // pop() takes them in order
  const perm = [];
  for (let i = 0; i < newCorners.length; i += 3) {
    const a = weldMap[newCorners[i]], b = weldMap[newCorners[i + 1]], c = weldMap[newCorners[i + 2]];
    if (a === b || b === c || a === c) continue; // collapsed by the weld, as torqueskin skips it
    const list = oldTris.get(`${a},${b},${c}`);
    if (!list || !list.length) return null; // a new triangle, or corners rotated
    perm.push(list.pop());
  }
  if (perm.length * 3 !== tris.length) return null;
  return { weldMap, representatives, perm: perm.every((t, i) => t === i) ? null : Uint32Array.from(perm) };
}

// --- The classes -----------------------------------------------------------------------------------

export function createTorqueSkinning(core) {
  const { Extension, ExtensionProperty, PropertyType } = core;
  const RefMap = core.RefMap;
  if (!Extension || !ExtensionProperty || !RefMap) throw new Error(`${TSK_TORQUE_SKINNING}: the module passed is not @gltf-transform/core 4.x`);

  // The extension object of one node. `def` holds its JSON with the indices as read; the references
  // (accessors, skin, nodes) replace them at write.
  class TorqueSkinning extends ExtensionProperty {
    static EXTENSION_NAME = TSK_TORQUE_SKINNING;

    init() {
      this.extensionName = TSK_TORQUE_SKINNING;
      this.propertyType = 'TorqueSkinning';
      this.parentTypes = [PropertyType.NODE];
    }

    getDefaults() {
      return Object.assign(super.getDefaults(), {
        def: {},
        snapshot: null,
        skin: null,
        accessors: new RefMap(),
        nodes: new RefMap(),
      });
    }

    /** The extension JSON as read (indices as in the source file; use the getters for references). */
    getDefinition() {
      return this.get('def');
    }
    setDefinition(def) {
      return this.set('def', def);
    }
    getSkin() {
      return this.getRef('skin');
    }
    setSkin(skin) {
      return this.setRef('skin', skin);
    }
    /** key: the field's path, e.g. 'surface/weldMap'. */
    getAccessor(key) {
      return this.getRefMap('accessors', key);
    }
    setAccessor(key, accessor) {
      return this.setRefMap('accessors', key, accessor, { usage: 'OTHER' });
    }
    listAccessorKeys() {
      return this.listRefMapKeys('accessors');
    }
    /** key: 'torque/joint', 'features/joints/<i>' or 'predictors/frames/nodes/<i>'. */
    getNodeRef(key) {
      return this.getRefMap('nodes', key);
    }
    setNodeRef(key, node) {
      return this.setRefMap('nodes', key, node);
    }
    listNodeKeys() {
      return this.listRefMapKeys('nodes');
    }
    getSnapshot() {
      return this.get('snapshot');
    }
    setSnapshot(snapshot) {
      return this.set('snapshot', snapshot);
    }
  }

  // On an animation channel whose KHR_animation_pointer animates a torque value of the node the
  // channel targets (animation_pointer.mjs): the pointer's tail and the track as read.
  class TorqueValuePointer extends ExtensionProperty {
    static EXTENSION_NAME = TSK_TORQUE_SKINNING;

    init() {
      this.extensionName = TSK_TORQUE_SKINNING;
      this.propertyType = 'TorqueValuePointer';
      this.parentTypes = [PropertyType.ANIMATION_CHANNEL];
    }

    getDefaults() {
      return Object.assign(super.getDefaults(), { suffix: '', track: null });
    }

    /** 'torque/value' (layout version 1) or 'torques/K/value' (version 2). */
    getSuffix() {
      return this.get('suffix');
    }
    setSuffix(suffix) {
      return this.set('suffix', suffix);
    }
    /** The track as read: { interpolation, times, values, ... } (animation_pointer.mjs, trackState). */
    getTrack() {
      return this.get('track');
    }
    setTrack(track) {
      return this.set('track', track);
    }
  }

  // Marks KHR_animation_pointer as known, so that the reader does not warn it is missing: the pointer
  // channels themselves are read and written by TSKTorqueSkinning (it needs the nodes' extension
  // objects, which are read after this one). Without TSK_torque_skinning in the file, a pointer
  // channel is removed with a warning (glTF-Transform would write it without its pointer).
  class TSKAnimationPointer extends Extension {
    static EXTENSION_NAME = KHR_ANIMATION_POINTER;
    extensionName = KHR_ANIMATION_POINTER;

    read(context) {
      const json = context.jsonDoc.json;
      if ((json.extensionsUsed || []).includes(TSK_TORQUE_SKINNING)) return this;
      readPointerChannels(context, new Map(), new Set(), () => {}, this.document.getLogger());
      return this;
    }

    write(context) {
      // TSKTorqueSkinning.write (later: extensions write in name order) lists it when it wrote a pointer.
      const json = context.jsonDoc.json;
      json.extensionsUsed = (json.extensionsUsed || []).filter((e) => e !== KHR_ANIMATION_POINTER);
      json.extensionsRequired = (json.extensionsRequired || []).filter((e) => e !== KHR_ANIMATION_POINTER);
      return this;
    }
  }

  class TSKTorqueSkinning extends Extension {
    static EXTENSION_NAME = TSK_TORQUE_SKINNING;
    extensionName = TSK_TORQUE_SKINNING;
    prewriteTypes = [PropertyType.ACCESSOR];
    // The writer calls install() for each write dependency before any extension's prewrite: the
    // checks run there, before EXT_meshopt_compression or KHR_draco_mesh_compression (whose names
    // sort first) encode anything. The value passed is unused.
    writeDependencies = ['tsk.torque_skinning.check'];
    _skipStaleCheck = false;
    _checkedThisWrite = false;

    createTorqueSkinning() {
      return new TorqueSkinning(this.document.getGraph());
    }

    /**
     * TEST ONLY: writes the extension even when the mesh it was fitted on changed, so that tests can
     * make stale assets (which torqueskin must then refuse). Never use it in a pipeline.
     */
    setTestOnlySkipStaleCheck(skip) {
      this._skipStaleCheck = !!skip;
      return this;
    }

    install(key, _dependency) {
      if (key === this.writeDependencies[0]) {
        this._beforeWrite();
        this._checkedThisWrite = true;
      }
      return this;
    }

    read(context) {
      const logger = this.document.getLogger();
      const json = context.jsonDoc.json;
      const carriers = new Map(); // node index -> extension definition, for the pointer channels
      const unsupported = new Set();
      (json.nodes || []).forEach((nodeDef, nodeIndex) => {
        const src = nodeDef.extensions && nodeDef.extensions[TSK_TORQUE_SKINNING];
        if (!src) return;
        const where = `/nodes/${nodeIndex}/extensions/${TSK_TORQUE_SKINNING}`;
        if (!VERSIONS.includes(src.version)) {
          logger.warn(`${TSK_TORQUE_SKINNING}: ${where}: layout version ${src.version} is not supported by this plugin; the extension is dropped.`);
          unsupported.add(nodeIndex);
          return;
        }
        if (src.version === 2 && (!Array.isArray(src.torques) || !src.torques.length || src.torques.some((t) => !t || typeof t !== 'object' || Array.isArray(t))))
          throw new Error(`${TSK_TORQUE_SKINNING}: ${where}/torques: layout version 2 needs an array of torque channel objects.`);
        const def = JSON.parse(JSON.stringify(src));
        dropUnknown(def, logger);
        const prop = this.createTorqueSkinning();
        const accessorAt = (i, what) => {
          const a = Number.isInteger(i) ? context.accessors[i] : undefined;
          if (!a) throw new Error(`${TSK_TORQUE_SKINNING}: ${where}/${what}: ${i} is not an accessor index.`);
          return a;
        };
        const nodeAt = (i, what) => {
          const n = Number.isInteger(i) ? context.nodes[i] : undefined;
          if (!n) throw new Error(`${TSK_TORQUE_SKINNING}: ${where}/${what}: ${i} is not a node index.`);
          return n;
        };
        for (const path of ACCESSOR_FIELDS) {
          const i = getPath(def, path);
          if (i === undefined) continue;
          prop.setAccessor(path.join('/'), accessorAt(i, path.join('/')));
        }
        (def.version === 2 ? def.torques : []).forEach((channel, k) => {
          for (const field of CHANNEL_ACCESSOR_FIELDS) {
            const key = `torques/${k}/${field}`;
            if (channel[field] !== undefined) prop.setAccessor(key, accessorAt(channel[field], key));
          }
        });
        const skin = Number.isInteger(def.skin) ? context.skins[def.skin] : undefined;
        if (!skin) throw new Error(`${TSK_TORQUE_SKINNING}: ${where}/skin: ${def.skin} is not a skin index.`);
        prop.setSkin(skin);
        const named = [];
        const nameNode = (key, j) => named.push(prop.setNodeRef(key, nodeAt(j, key)).getNodeRef(key));
        if (def.version === 1 && def.torque && def.torque.joint !== undefined) nameNode('torque/joint', def.torque.joint);
        (def.version === 2 ? def.torques : []).forEach((channel, k) => {
          if (channel.joint !== undefined) nameNode(`torques/${k}/joint`, channel.joint);
        });
        ((def.features && def.features.joints) || []).forEach((j, k) => {
          named.push(prop.setNodeRef(`features/joints/${k}`, nodeAt(j, `features/joints/${k}`)).getNodeRef(`features/joints/${k}`));
        });
        const frameNodes = getPath(def, ['predictors', 'frames', 'nodes']) || [];
        frameNodes.forEach((j, k) => {
          if (j === -1) return;
          named.push(prop.setNodeRef(`predictors/frames/nodes/${k}`, nodeAt(j, `predictors/frames/nodes/${k}`)).getNodeRef(`predictors/frames/nodes/${k}`));
        });
        prop.setDefinition(def);
        const node = context.nodes[nodeIndex];
        prop.setSnapshot(new Snapshot(node, named));
        node.setExtension(TSK_TORQUE_SKINNING, prop);
        carriers.set(nodeIndex, def);
      });
      this._pointers = [];
      readPointerChannels(
        context,
        carriers,
        unsupported,
        (channel, suffix, track) => {
          const pointer = new TorqueValuePointer(this.document.getGraph()).setSuffix(suffix).setTrack(track);
          channel.setExtension(TSK_TORQUE_SKINNING, pointer);
          const animation = channel.listParents().find((p) => p.propertyType === PropertyType.ANIMATION);
          const a = this.document.getRoot().listAnimations().indexOf(animation);
          this._pointers.push({ pointer, channel, label: `animation ${a}${animation && animation.getName() ? ` '${animation.getName()}'` : ''}, torque channel ${suffix}` });
        },
        logger,
      );
      return this;
    }

    // The nodes carrying one of our properties, with it.
    _carriers() {
      const out = [];
      for (const prop of this.properties) {
        for (const parent of prop.listParents()) {
          if (parent.propertyType === PropertyType.NODE && parent.getExtension(TSK_TORQUE_SKINNING) === prop) out.push([parent, prop]);
        }
      }
      return out;
    }

    _beforeWrite() {
      const logger = this.document.getLogger();
      const root = this.document.getRoot();
      const draco = root.listExtensionsUsed().some((e) => e.extensionName === 'KHR_draco_mesh_compression');
      for (const [node, prop] of this._carriers()) {
        const label = `node '${node.getName() || '?'}'`;
        const snapshot = prop.getSnapshot();
        const problems = [];
        const skinProblems = [];
        if (prop.getSkin() !== node.getSkin()) {
          skinProblems.push('the node no longer uses the skin the model was fitted with (a command replaced it)');
          if (this._skipStaleCheck && node.getSkin()) prop.setSkin(node.getSkin()); // TEST ONLY: a stale model on the new skin
        }
        let repaired = false;
        if (snapshot) {
          const changes = snapshot.diff(node);
          const onlyVertexData = changes.length > 0 && changes.every((c) => / primitive \d+: (POSITION|JOINTS_\d+|WEIGHTS_\d+|indices) /.test(c));
          const permutation = onlyVertexData && !this._skipStaleCheck ? findPermutation(snapshot, node, this._modelArrays(prop)) : null;
          if (permutation) {
            this._followPermutation(node, prop, permutation);
            repaired = permutation.perm ? 'the vertices were renumbered and the triangles reordered' : 'the vertices were renumbered';
          } else {
            problems.push(...changes);
          }
        }
        problems.push(...skinProblems);
        if (draco)
          problems.push(
            'KHR_draco_mesh_compression: the Draco encoder reorders the vertices and quantizes the positions of the mesh the model was fitted on',
          );
        if (problems.length && !this._skipStaleCheck) {
          throw new Error(
            `${TSK_TORQUE_SKINNING}: refusing to write ${label}: the model was fitted on the mesh and skeleton as they were read, and this ` +
              `command changed them, so the torque-skinning model would be stale (torqueskin refuses such an asset):\n  - ${problems
                .slice(0, 8)
                .join('\n  - ')}${problems.length > 8 ? `\n  - ... (${problems.length - 8} more)` : ''}\n${REATTACH_HINT}`,
          );
        }
        if (problems.length) logger.warn(`${TSK_TORQUE_SKINNING}: TEST ONLY: writing a stale model on ${label} (${problems[0]}).`);
        if (repaired) logger.info(`${TSK_TORQUE_SKINNING}: ${label}: ${repaired}; the model follows (weld map, representatives${repaired.includes('triangles') ? ', triangles and the per-triangle data' : ''}).`);
        this._prepareAccessors(prop);
      }
      this._checkPointers();
    }

    // The torque tracks (animation_pointer.mjs): each pointer channel read must still be in its clip,
    // target a node carrying the extension with that torque channel, and give the same torques within
    // TRACK_TOLERANCE of the channel's range; keys a command moved further are put back. Their
    // accessors are written dense and not normalized, as the contract has it. (To drop a torque
    // channel through the API, dispose its TorqueValuePointer too: channel.getExtension(TSK_torque_skinning).)
    _checkPointers() {
      const logger = this.document.getLogger();
      for (const { pointer, channel, label } of this._pointers || []) {
        if (pointer.isDisposed()) continue;
        const fail = (what) => {
          throw new Error(
            `${TSK_TORQUE_SKINNING}: refusing to write ${label}: ${what}, so the clip's torque would be lost. ` +
              'Leave this command out of the pipeline for this asset, or run it before adding the torque track (`torqueskin torque`).',
          );
        };
        if (channel.isDisposed() || !channel.listParents().some((p) => p.propertyType === PropertyType.ANIMATION)) fail('this command removed its channel');
        const node = channel.getTargetNode();
        const prop = node ? node.getExtension(TSK_TORQUE_SKINNING) : null;
        if (!prop) fail(node ? `node '${node.getName() || '?'}' it animates no longer carries the extension` : 'this command removed the node it animates');
        const torque = channelOf(prop.getDefinition(), pointer.getSuffix());
        if (!torque) fail(`node '${node.getName() || '?'}' has no such torque channel any more`);
        const sampler = channel.getSampler();
        if (!sampler) fail('its channel lost its sampler');
        const before = pointer.getTrack();
        const now = trackState(sampler);
        const tolerance = TRACK_TOLERANCE * Math.abs(torque.max - torque.min);
        const change = compareTracks(before, now, tolerance);
        if (change) {
          const buffer = (sampler.getOutput() && sampler.getOutput().getBuffer()) || this.document.getRoot().listBuffers()[0];
          const input = this.document.createAccessor().setType(before.inputAccessorType).setArray(before.times.slice()).setBuffer(buffer);
          const output = this.document
            .createAccessor()
            .setType(before.outputAccessorType)
            .setArray(before.values.slice())
            .setNormalized(before.normalized)
            .setBuffer(buffer);
          sampler.setInput(input).setOutput(output).setInterpolation(before.interpolation);
          logger.warn(`${TSK_TORQUE_SKINNING}: ${label}: this command changed the torque track (${change}); its ${before.times.length} original keys are kept.`);
        } else if (now.times.length !== before.times.length) {
          logger.info(`${TSK_TORQUE_SKINNING}: ${label}: ${before.times.length} → ${now.times.length} keys, the torque within ${tolerance.toPrecision(3)} at every key time.`);
        }
        for (const accessor of [sampler.getInput(), sampler.getOutput()]) if (accessor.getSparse()) accessor.setSparse(false);
      }
    }

    // Dense accessors, none shared with mesh (or any non-extension) data.
    _prepareAccessors(prop) {
      for (const key of prop.listAccessorKeys()) {
        let accessor = prop.getAccessor(key);
        const foreign = accessor.listParents().some((p) => p.propertyType !== PropertyType.ROOT && p.propertyType !== 'TorqueSkinning');
        if (foreign) {
          accessor = accessor.clone();
          prop.setAccessor(key, accessor);
        }
        if (accessor.getSparse()) accessor.setSparse(false);
        if (accessor.getNormalized()) accessor.setNormalized(false);
      }
    }

    _modelArrays(prop) {
      const get = (k) => (prop.getAccessor(k) ? prop.getAccessor(k).getArray() : null);
      return { weld: get('surface/weldMap'), reps: get('surface/representatives'), tris: get('surface/triangles') };
    }

    // Replaces the accessor at key by a new one holding array (same type, buffer, name).
    _replaceArray(prop, key, array) {
      const old = prop.getAccessor(key);
      const fresh = this.document.createAccessor(old.getName()).setType(old.getType()).setArray(array).setBuffer(old.getBuffer());
      prop.setAccessor(key, fresh);
      if (old.listParents().every((p) => p.propertyType === PropertyType.ROOT)) old.dispose();
    }

    // The welded surface is unchanged, so are the free vertices, the factor and the rest shape. The
    // weld map and the representatives follow the new vertex numbers; with perm, the welded triangles
    // take the mesh's new order, the active triangles (ascending) and everything indexed by them
    // (areas, restFrameInverses, min, max, triangleFrames, incidences) follow. The right-hand side
    // then sums each free vertex's incidences in another order: the posed result may differ in the
    // last bits (the test measures it).
    _followPermutation(node, prop, { weldMap, representatives, perm }) {
      this._replaceArray(prop, 'surface/weldMap', weldMap);
      this._replaceArray(prop, 'surface/representatives', representatives);
      if (perm) {
        const arr = (k) => prop.getAccessor(k).getArray();
        const tris = arr('surface/triangles');
        const active = arr('poisson/activeTriangles');
        const T = perm.length;
        const oldActive = new Int32Array(T).fill(-1);
        active.forEach((t, k) => (oldActive[t] = k));
        const newTris = new tris.constructor(tris.length);
        const newActive = [], sigma = [];
        for (let t = 0; t < T; ++t) {
          for (let c = 0; c < 3; ++c) newTris[3 * t + c] = tris[3 * perm[t] + c];
          const k = oldActive[perm[t]];
          if (k >= 0) {
            newActive.push(t);
            sigma.push(k);
          }
        }
        const sigmaInv = new Uint32Array(active.length);
        sigma.forEach((k, k2) => (sigmaInv[k] = k2));
        const gather = (key, width) => {
          if (!prop.getAccessor(key)) return;
          const src = arr(key);
          const dst = new src.constructor(src.length);
          for (let k2 = 0; k2 < sigma.length; ++k2) dst.set(src.subarray(sigma[k2] * width, sigma[k2] * width + width), k2 * width);
          this._replaceArray(prop, key, dst);
        };
        const F = prop.getDefinition().predictors.featureCount;
        this._replaceArray(prop, 'surface/triangles', newTris);
        this._replaceArray(prop, 'poisson/activeTriangles', Uint32Array.from(newActive));
        gather('poisson/areas', 1);
        gather('predictors/restFrameInverses', 9);
        gather('predictors/min', 9 * F);
        gather('predictors/max', 9 * F);
        gather('predictors/frames/triangleFrames', 1);
        // Layout version 2: each channel's triangles (positions in activeTriangles, ascending) and
        // its delta predictors, one 9 x F block per listed triangle, follow the active triangles.
        (prop.getDefinition().torques || []).forEach((_, k) => {
          const listKey = `torques/${k}/triangles`, predKey = `torques/${k}/predictors`;
          if (!prop.getAccessor(listKey) || !prop.getAccessor(predKey)) return;
          const list = arr(listKey), pred = arr(predKey), width = 9 * F;
          const order = Array.from(list, (k0, i) => [sigmaInv[k0], i]).sort((x, y) => x[0] - y[0]);
          const newPred = new pred.constructor(pred.length);
          order.forEach(([, i], j) => newPred.set(pred.subarray(i * width, i * width + width), j * width));
          this._replaceArray(prop, listKey, list.constructor.from(order, ([k2]) => k2));
          this._replaceArray(prop, predKey, newPred);
        });
        // Each free vertex's incidences, renumbered and in ascending triangle order (torqueskin's
        // reader requires that order).
        const offsets = arr('poisson/incidenceOffsets');
        const incTri = arr('poisson/incidenceTriangles').map((k) => sigmaInv[k]);
        const incCorner = arr('poisson/incidenceCorners').slice();
        for (let f = 0; f + 1 < offsets.length; ++f) {
          const lo = offsets[f], hi = offsets[f + 1];
          const order = Array.from({ length: hi - lo }, (_, i) => lo + i).sort((x, y) => incTri[x] - incTri[y] || incCorner[x] - incCorner[y]);
          const t = order.map((i) => incTri[i]), c = order.map((i) => incCorner[i]);
          incTri.set(t, lo);
          incCorner.set(c, lo);
        }
        this._replaceArray(prop, 'poisson/incidenceTriangles', incTri);
        this._replaceArray(prop, 'poisson/incidenceCorners', incCorner);
      }
      prop.setSnapshot(new Snapshot(node, prop.getSnapshot().nodes.map((s) => s.node)));
    }

    prewrite(_context, _propertyType) {
      // install() ran the checks; a writer that did not call it still gets them here.
      if (!this._checkedThisWrite) this._beforeWrite();
      this._checkedThisWrite = false;
      return this;
    }

    write(context) {
      const json = context.jsonDoc.json;
      for (const [node, prop] of this._carriers()) {
        const nodeIndex = context.nodeIndexMap.get(node);
        if (nodeIndex === undefined) continue;
        const def = JSON.parse(JSON.stringify(prop.getDefinition()));
        for (const key of prop.listAccessorKeys()) {
          const index = context.accessorIndexMap.get(prop.getAccessor(key));
          if (index === undefined) throw new Error(`${TSK_TORQUE_SKINNING}: accessor ${key} was not written`);
          setPath(def, key.split('/'), index);
        }
        def.skin = context.skinIndexMap.get(prop.getSkin());
        for (const key of prop.listNodeKeys()) {
          const index = context.nodeIndexMap.get(prop.getNodeRef(key));
          if (index === undefined) throw new Error(`${TSK_TORQUE_SKINNING}: node ${key} was not written`);
          setPath(def, key.split('/'), index);
        }
        const nodeDef = json.nodes[nodeIndex];
        nodeDef.extensions = nodeDef.extensions || {};
        nodeDef.extensions[TSK_TORQUE_SKINNING] = def;
      }
      this._writePointers(context);
      return this;
    }

    // Each torque channel as the contract has it: no target.node; the pointer with the index the
    // node was written at. KHR_animation_pointer in extensionsUsed (never required) when one was.
    _writePointers(context) {
      const json = context.jsonDoc.json;
      let written = 0;
      for (const animation of this.document.getRoot().listAnimations()) {
        const animationDef = json.animations && json.animations[context.animationIndexMap.get(animation)];
        if (!animationDef) continue;
        animation.listChannels().forEach((channel, c) => {
          const pointer = channel.getExtension(TSK_TORQUE_SKINNING);
          if (!pointer) return;
          const node = channel.getTargetNode();
          const nodeIndex = node ? context.nodeIndexMap.get(node) : undefined;
          if (nodeIndex === undefined) throw new Error(`${TSK_TORQUE_SKINNING}: animation '${animation.getName()}' channel ${c}: its node was not written`);
          animationDef.channels[c].target = {
            path: 'pointer',
            extensions: { [KHR_ANIMATION_POINTER]: { pointer: `/nodes/${nodeIndex}/extensions/${TSK_TORQUE_SKINNING}/${pointer.getSuffix()}` } },
          };
          ++written;
        });
      }
      const used = (json.extensionsUsed || []).filter((e) => e !== KHR_ANIMATION_POINTER);
      if (written) used.push(KHR_ANIMATION_POINTER);
      json.extensionsUsed = used.sort();
      const required = (json.extensionsRequired || []).filter((e) => e !== KHR_ANIMATION_POINTER);
      if (required.length) json.extensionsRequired = required;
      else delete json.extensionsRequired;
      return this;
    }
  }

  return { TSKTorqueSkinning, TorqueSkinning, TSKAnimationPointer, TorqueValuePointer };
}
