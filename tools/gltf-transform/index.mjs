// API entry: the TSK_torque_skinning classes bound to the @gltf-transform/core that resolves from
// your project (a peer dependency: install it yourself, once).
//
//   import { NodeIO } from '@gltf-transform/core';
//   import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
//   import { TSKTorqueSkinning } from '@torqueskin/gltf-transform';
//   const io = new NodeIO().registerExtensions([...ALL_EXTENSIONS, TSKTorqueSkinning, TSKAnimationPointer]);
//
// Another copy of core (a bundler, a CLI install)? Build the classes on it instead:
//   import { createTorqueSkinning } from '@torqueskin/gltf-transform/factory';
//   const { TSKTorqueSkinning } = createTorqueSkinning(theCoreModule);
import * as core from '@gltf-transform/core';
import { createTorqueSkinning } from './src/extension.mjs';

export { createTorqueSkinning, TSK_TORQUE_SKINNING, REATTACH_HINT } from './src/extension.mjs';
export const { TSKTorqueSkinning, TorqueSkinning, TSKAnimationPointer, TorqueValuePointer } = createTorqueSkinning(core);
