"""Checks that a tool kept the torque tracks of an asset (issue 17's KHR_animation_pointer channels).

  python3 check_torque_track.py IN.glb OUT.glb

For every pointer channel of IN (`/nodes/N/extensions/TSK_torque_skinning/torque/value` or
`.../torques/K/value`), OUT must have, in the clip of the same name, a channel with the same pointer
tail whose node N is the node carrying TSK_torque_skinning in OUT, no `target.node`, and a sampler
(FLOAT SCALAR input and output, dense, not normalized, input strictly increasing with min/max,
output count = input count, x3 for CUBICSPLINE) that gives the same torque as IN's at every key time
of either, within 1e-6 of the channel's range. KHR_animation_pointer must be in extensionsUsed and not
in extensionsRequired, and each channel's `value` (when set) as in IN. Prints one line per channel; exit 1 on the first failure.
"""

import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import Asset, tsk_extensions  # noqa: E402

POINTER = re.compile(r"^/nodes/(\d+)/extensions/TSK_torque_skinning/(torque/value|torques/(\d+)/value)$")
TOLERANCE = 1e-6


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def sample(times, values, interp, t):
    n = len(times)
    cubic = interp == "CUBICSPLINE"
    v = (lambda i: values[3 * i + 1]) if cubic else (lambda i: values[i])
    if t <= times[0]:
        return v(0)
    if t >= times[-1]:
        return v(n - 1)
    i = max(j for j in range(n) if times[j] <= t)
    if interp == "STEP":
        return v(i)
    dt = times[i + 1] - times[i]
    s = (t - times[i]) / dt
    if not cubic:
        return v(i) + s * (v(i + 1) - v(i))
    s2, s3 = s * s, s * s * s
    return ((2 * s3 - 3 * s2 + 1) * v(i) + (s3 - 2 * s2 + s) * values[3 * i + 2] * dt + (-2 * s3 + 3 * s2) * v(i + 1)
            + (s3 - s2) * values[3 * (i + 1)] * dt)


def tracks(asset):
    """{(clip name, pointer tail): (node index, times, values, interpolation, channel label)}"""
    out = {}
    for a, anim in enumerate(asset.json.get("animations", [])):
        for c, ch in enumerate(anim.get("channels", [])):
            target = ch.get("target", {})
            if target.get("path") != "pointer":
                continue
            label = f"{asset.path}: /animations/{a}/channels/{c}"
            if "node" in target:
                fail(f"{label}: a pointer channel with target.node")
            pointer = target.get("extensions", {}).get("KHR_animation_pointer", {}).get("pointer")
            m = POINTER.match(pointer or "")
            if not m:
                fail(f"{label}: pointer {pointer!r} is not a TSK_torque_skinning torque value")
            sampler = anim["samplers"][ch["sampler"]]
            interp = sampler.get("interpolation", "LINEAR")
            acc_in, acc_out = asset.accessor(sampler["input"]), asset.accessor(sampler["output"])
            for what, acc in (("input", acc_in), ("output", acc_out)):
                if acc["componentType"] != 5126 or acc["type"] != "SCALAR" or acc.get("normalized") or "sparse" in acc:
                    fail(f"{label}: sampler {what} is not a dense FLOAT SCALAR accessor: {acc}")
            if "min" not in acc_in or "max" not in acc_in:
                fail(f"{label}: sampler input has no min/max")
            times, values = asset.read(sampler["input"]), asset.read(sampler["output"])
            if any(b <= a for a, b in zip(times, times[1:])):
                fail(f"{label}: key times not strictly increasing")
            if len(values) != len(times) * (3 if interp == "CUBICSPLINE" else 1):
                fail(f"{label}: {len(values)} values for {len(times)} keys ({interp})")
            key = (anim.get("name", str(a)), m.group(2))
            if key in out:
                fail(f"{label}: a second channel for {key}")
            out[key] = (int(m.group(1)), times, values, interp, label)
    return out


def channel(ext, tail):
    return ext["torque"] if tail == "torque/value" else ext["torques"][int(tail.split("/")[1])]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a_in, a_out = Asset(sys.argv[1]), Asset(sys.argv[2])
    t_in, t_out = tracks(a_in), tracks(a_out)
    if not t_in:
        fail(f"{a_in.path}: no torque track to compare")
    carriers = tsk_extensions(a_out.json)
    if len(carriers) != 1:
        fail(f"{a_out.path}: {len(carriers)} nodes carry TSK_torque_skinning, expected 1")
    node_out, ext_out = carriers[0]
    if "KHR_animation_pointer" not in a_out.json.get("extensionsUsed", []):
        fail(f"{a_out.path}: KHR_animation_pointer not in extensionsUsed")
    if "KHR_animation_pointer" in a_out.json.get("extensionsRequired", []):
        fail(f"{a_out.path}: KHR_animation_pointer in extensionsRequired")
    if set(t_out) != set(t_in):
        fail(f"{a_out.path}: torque channels {sorted(t_out)} != input's {sorted(t_in)}")
    for key, (n_in, times_in, values_in, interp_in, _) in sorted(t_in.items()):
        n_out, times_out, values_out, interp_out, label = t_out[key]
        if n_out != node_out:
            fail(f"{label}: pointer names node {n_out}, the extension is on node {node_out}")
        if interp_out != interp_in:
            fail(f"{label}: interpolation {interp_in} -> {interp_out}")
        ch = channel(ext_out, key[1])
        tol = TOLERANCE * abs(ch["max"] - ch["min"])
        worst = max(abs(sample(times_out, values_out, interp_out, t) - sample(times_in, values_in, interp_in, t))
                    for t in times_in + times_out)
        if worst > tol:
            fail(f"{label}: torque differs by {worst:.3g} (> {tol:.3g}) from the input's")
        ext_in = tsk_extensions(a_in.json)[0][1]
        if channel(ext_in, key[1]).get("value") != ch.get("value"):
            fail(f"{a_out.path}: {key[1]} is {ch.get('value')}, was {channel(ext_in, key[1]).get('value')}")
        print(f"{key[0]} {key[1]}: node {n_in} -> {n_out}, {interp_out}, {len(times_in)} -> {len(times_out)} keys, max deviation {worst:.3g}")


if __name__ == "__main__":
    main()
