// KHR_animation_pointer channels that animate TSK_torque_skinning's torque values, through
// glTF-Transform 4.5, whose core does not support that extension: its reader keeps a `"pointer"`
// channel with no target node and drops `target.extensions`, `prune` then disposes the channel (it
// has no target), and the writer emits `{"path": "pointer"}` without the pointer (invalid glTF).
//
// So the plugin carries them itself (extension.mjs calls these):
// - read: each channel whose pointer is `/nodes/N/extensions/TSK_torque_skinning/torque/value`
//   (layout version 1) or `.../torques/K/value` (version 2) gets the node carrying the extension as
//   its target node, a graph reference: `prune` keeps the channel, renumbering commands (prune,
//   dedup, join) renumber N. The rest of the pointer (`torque/value`, `torques/K/value`) and a copy
//   of the track (interpolation, key times, values) go on a property of the channel. A pointer to a
//   node or channel that does not exist fails the read (naming the clip, the channel and the pointer);
//   any other pointer channel is removed with a warning (glTF-Transform would write it invalid).
// - write: the track is checked against its copy. A command may change the keys (`resample`) as long
//   as the torque it gives at every key time, old and new, stays within 1e-6 of the channel's range;
//   otherwise the original keys are put back (and a warning says so). Then the channel is written as
//   the contract has it: no `target.node`, the pointer with the node's new index, and
//   `KHR_animation_pointer` in extensionsUsed, never in extensionsRequired.

export const KHR_ANIMATION_POINTER = 'KHR_animation_pointer';
const TSK = 'TSK_torque_skinning';
const POINTER = /^\/nodes\/(0|[1-9][0-9]*)\/extensions\/TSK_torque_skinning\/(torque\/value|torques\/(0|[1-9][0-9]*)\/value)$/;

// How far a command may move the track: a fraction of the channel's range (max − min).
export const TRACK_TOLERANCE = 1e-6;

/** { node, suffix, channel } for a TSK torque-value pointer, or null for any other pointer. */
export function parsePointer(pointer) {
  const m = typeof pointer === 'string' ? POINTER.exec(pointer) : null;
  if (!m) return null;
  return { node: Number(m[1]), suffix: m[2], channel: m[3] === undefined ? null : Number(m[3]) };
}

/** The torque channel object (`torque` or `torques[K]`) a suffix names in an extension object, or null. */
export function channelOf(def, suffix) {
  if (suffix === 'torque/value') return def.version === 1 && def.torque && typeof def.torque === 'object' ? def.torque : null;
  const k = Number(suffix.split('/')[1]);
  return def.version === 2 && Array.isArray(def.torques) && def.torques[k] && typeof def.torques[k] === 'object' ? def.torques[k] : null;
}

const clipLabel = (animDef, a) => `animation ${a}${animDef && animDef.name ? ` '${animDef.name}'` : ''}`;

export function trackState(sampler) {
  const input = sampler.getInput(), output = sampler.getOutput();
  return {
    interpolation: sampler.getInterpolation(),
    times: input && input.getArray() ? input.getArray().slice() : null,
    values: output && output.getArray() ? output.getArray().slice() : null,
    inputType: input ? input.getComponentType() : null,
    inputAccessorType: input ? input.getType() : null,
    outputAccessorType: output ? output.getType() : null,
    outputType: output ? output.getComponentType() : null,
    outputElement: output ? output.getElementSize() : null,
    normalized: output ? output.getNormalized() : null,
  };
}

const sameArray = (a, b) => a && b && a.length === b.length && a.every((x, i) => x === b[i]);

// The track's value at time t (glTF interpolation; times strictly increasing, values scalar).
function sampleAt(track, t) {
  const { times, values, interpolation } = track;
  const n = times.length;
  const cubic = interpolation === 'CUBICSPLINE';
  const value = (i) => (cubic ? values[3 * i + 1] : values[i]);
  if (t <= times[0]) return value(0);
  if (t >= times[n - 1]) return value(n - 1);
  let i = 0;
  while (times[i + 1] <= t) ++i;
  if (interpolation === 'STEP') return value(i);
  const dt = times[i + 1] - times[i];
  const s = (t - times[i]) / dt;
  if (!cubic) return value(i) + s * (value(i + 1) - value(i));
  const s2 = s * s, s3 = s2 * s;
  const out = values[3 * i + 2] * dt, inn = values[3 * (i + 1)] * dt;
  return (2 * s3 - 3 * s2 + 1) * value(i) + (s3 - 2 * s2 + s) * out + (-2 * s3 + 3 * s2) * value(i + 1) + (s3 - s2) * inn;
}

/**
 * null when the track `now` gives the torque of `before` within `tolerance` at every key time of
 * either (enough for STEP and LINEAR: both are piecewise linear between those times), else a short
 * description. CUBICSPLINE tracks and non-float data must be unchanged.
 */
export function compareTracks(before, now, tolerance) {
  if (now.interpolation !== before.interpolation) return `interpolation ${before.interpolation} → ${now.interpolation}`;
  if (!now.times || !now.values) return 'keys removed';
  const exact = sameArray(before.times, now.times) && sameArray(before.values, now.values);
  if (exact && now.outputType === before.outputType && now.normalized === before.normalized) return null;
  if (now.outputType !== 5126 || now.outputElement !== 1 || now.normalized || before.interpolation === 'CUBICSPLINE')
    return `keys or values changed (${before.times.length} → ${now.times.length} keys)`;
  for (let i = 1; i < now.times.length; ++i)
    if (!(now.times[i] > now.times[i - 1])) return `key times no longer strictly increasing (key ${i})`;
  if (now.values.length !== now.times.length) return `${now.times.length} key times but ${now.values.length} values`;
  let worst = 0;
  for (const t of [...before.times, ...now.times]) worst = Math.max(worst, Math.abs(sampleAt(now, t) - sampleAt(before, t)));
  return worst <= tolerance ? null : `torque moved by up to ${worst.toPrecision(3)} (more than ${tolerance.toPrecision(3)})`;
}

/**
 * Reads the pointer channels (after the extension objects were read). carriers: Map node index →
 * extension definition (as read) for the nodes this plugin carries; unsupported: Set of node indices
 * whose extension was dropped. attach(channel, suffix, track) records one on its channel.
 */
export function readPointerChannels(context, carriers, unsupported, attach, logger) {
  const json = context.jsonDoc.json;
  (json.animations || []).forEach((animDef, a) => {
    const animation = context.animations[a];
    if (!animation) return;
    const channels = animation.listChannels();
    (animDef.channels || []).forEach((channelDef, c) => {
      const target = channelDef && channelDef.target;
      if (!target || target.path !== 'pointer') return;
      const channel = channels[c];
      const pointer = target.extensions && target.extensions[KHR_ANIMATION_POINTER] && target.extensions[KHR_ANIMATION_POINTER].pointer;
      const where = `${clipLabel(animDef, a)}, channel ${c} (/animations/${a}/channels/${c}/target/extensions/${KHR_ANIMATION_POINTER}/pointer "${pointer}")`;
      const p = parsePointer(pointer);
      if (!p || unsupported.has(p.node)) {
        logger.warn(
          `${TSK}: ${where}: glTF-Transform 4.5 does not support KHR_animation_pointer and this plugin carries only the pointers to ` +
            `${TSK}'s torque values${p ? ' of a layout it reads' : ''}; the channel is removed.`,
        );
        if (channel) channel.dispose();
        return;
      }
      const def = carriers.get(p.node);
      if (!def) throw new Error(`${TSK}: ${where}: node ${p.node} does not carry ${TSK}. Point the channel at the node that carries it.`);
      const torque = channelOf(def, p.suffix);
      if (!torque) {
        const has = def.version === 1 ? '`torque` (layout version 1: use .../torque/value)' : `torques[0..${(def.torques || []).length - 1}] (layout version 2)`;
        throw new Error(`${TSK}: ${where}: no such torque channel; node ${p.node} has ${has}.`);
      }
      if (!channel || !channel.getSampler()) throw new Error(`${TSK}: ${where}: the channel has no sampler.`);
      channel.setTargetNode(context.nodes[p.node]);
      attach(channel, p.suffix, trackState(channel.getSampler()));
    });
  });
}

export { clipLabel };
