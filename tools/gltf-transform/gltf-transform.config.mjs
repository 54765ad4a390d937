// glTF-Transform CLI config that keeps TSK_torque_skinning:
//
//   npx gltf-transform <command> IN.glb OUT.glb --config tools/gltf-transform/gltf-transform.config.mjs
//
// The CLI imports this file and replaces its extension list with `extensions` (so the list is every
// extension the CLI knows, ALL_EXTENSIONS, plus ours: TSK_torque_skinning, and KHR_animation_pointer
// for the clips' torque channels, which glTF-Transform's core does not support (src/animation_pointer.mjs));
// it keeps its own dependencies (Draco, meshopt).
// The classes are built on the CLI's own @gltf-transform/core and /extensions modules, resolved from
// the CLI's install folder (src/resolve.mjs): no copy of core beside this file is needed or used.
import { importGltfTransform } from './src/resolve.mjs';
import { createTorqueSkinning } from './src/extension.mjs';

const { core, extensions } = await importGltfTransform();
if (!extensions) throw new Error('TSK_torque_skinning config: @gltf-transform/extensions not found beside @gltf-transform/core');
const { TSKTorqueSkinning, TSKAnimationPointer } = createTorqueSkinning(core);

export default {
  extensions: [...extensions.ALL_EXTENSIONS.filter((e) => e.EXTENSION_NAME !== TSKAnimationPointer.EXTENSION_NAME), TSKTorqueSkinning, TSKAnimationPointer],
};
