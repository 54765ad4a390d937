"""Checks a `torqueskin synth makehuman --body` sample (samples/makehuman_body/README.md) with its own
reading of the files (tsk_gltf, gzip), independent of torqueskin's C++:

  check_body_sample.py SAMPLE_DIR DATA_DIR SYNTH_LOG

- manifest.json / heldout.json have the multi-channel shape: rig, mesh, torques [{joint, min, max,
  unit}], examples [{file, torque: {joint: value for every channel}}]; >= 6 channels on real rig joints,
  >= 60 training and >= 20 held-out examples, every value within its channel's range;
- every channel meets its minimum and its maximum in training; the largest |correlation| between two
  channels' torques is below 0.3 (training and held-out); no held-out angle or torque of a channel
  equals a training one; the manifests' numbers have at most two decimals;
- each example: the rig's node names and translations, an unskinned mesh `body` with the rig's vertex
  count, asset.extras naming the manifest's torques; each channel's joint turned as its angle says
  (the elbows: the world angle between upperarm and lowerarm; the others: the turn beyond rest, in
  the documented direction); vertices that no posed bone moves and no target touches are exactly at rest;
- the targets' vertex counts and the regions' overlaps, counted here from the .target.gz files, are the
  ones synth reports.
Prints the figures (vertices per channel, overlaps, correlations) and exits 1 on the first failed check.
"""

import gzip
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402

sample, data, log_file = sys.argv[1:4]
log = open(log_file).read()


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


# --- quaternions (x, y, z, w), as glTF stores them
def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def qconj(q):
    return (-q[0], -q[1], -q[2], q[3])


def qrot(q, v):
    x, y, z, _ = qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qconj(q))
    return (x, y, z)


def qangle_deg(q):
    return math.degrees(2.0 * math.atan2(math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2), abs(q[3])))


def angle_deg(a, b):
    dot = sum(x * y for x, y in zip(a, b))
    cross = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    return math.degrees(math.atan2(math.sqrt(sum(c * c for c in cross)), dot))


def world(nodes):
    """{node index: (world rotation, world translation)} from the node hierarchy."""
    parent = {}
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            parent[c] = i
    out = {}

    def get(i):
        if i in out:
            return out[i]
        n = nodes[i]
        r, t = tuple(n.get("rotation", (0, 0, 0, 1))), tuple(n.get("translation", (0, 0, 0)))
        if i in parent:
            pr, pt = get(parent[i])
            r, t = qmul(pr, r), tuple(a + b for a, b in zip(pt, qrot(pr, t)))
        out[i] = (r, t)
        return r, t

    for i in range(len(nodes)):
        get(i)
    return out


def corr(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    return sab / math.sqrt(saa * sbb) if saa > 0 and sbb > 0 else 0.0


# --- the rig
rig = tsk_gltf.Asset(os.path.join(sample, "rig.glb"))
nodes = rig.json["nodes"]
names = [n.get("name") for n in nodes]
idx = {n: i for i, n in enumerate(names)}
prim = rig.json["meshes"][0]["primitives"][0]
nv = rig.accessor(prim["attributes"]["POSITION"])["count"]
rest = rig.read(prim["attributes"]["POSITION"])
joints = [rig.read(prim["attributes"][f"JOINTS_{s}"]) for s in (0, 1) if f"JOINTS_{s}" in prim["attributes"]]
weights = [rig.read(prim["attributes"][f"WEIGHTS_{s}"]) for s in (0, 1) if f"WEIGHTS_{s}" in prim["attributes"]]
skin_joints = rig.json["skins"][0]["joints"]
rest_world = world(nodes)

# --- the manifests
manifests = {}
for name in ("manifest.json", "heldout.json"):
    text = open(os.path.join(sample, name)).read()
    try:
        m = json.loads(text)
    except ValueError as e:
        fail(f"{name} is not JSON: {e}")
    long_number = re.search(r"[0-9]+\.[0-9]{3,}", text)
    check(not long_number, f"{name}: {long_number and long_number.group(0)}: torques are written to 0.01 N*m")
    check(list(m.keys()) == ["rig", "mesh", "torques", "examples"], f"{name}: keys {list(m.keys())}")
    check(m["rig"] == "rig.glb" and m["mesh"] == "body", f"{name}: rig/mesh {m['rig']}, {m['mesh']}")
    manifests[name] = m
train, held = manifests["manifest.json"], manifests["heldout.json"]
check(train["torques"] == held["torques"], "heldout.json lists other channels than manifest.json")
channels = train["torques"]
cj = [c["joint"] for c in channels]
check(len(cj) >= 6 and len(set(cj)) == len(cj), f"channels {cj}")
for c in channels:
    check(list(c.keys()) == ["joint", "min", "max", "unit"], f"channel keys {list(c.keys())}")
    check(c["joint"] in idx and c["joint"] != "body", f"channel joint {c['joint']} is not a bone of rig.glb")
    check(c["unit"] == "N*m" and c["min"] < c["max"], f"channel {c}")
check(len(train["examples"]) >= 60 and len(held["examples"]) >= 20, f"{len(train['examples'])} + {len(held['examples'])} examples")
for name, m in manifests.items():
    for e in m["examples"]:
        check(list(e.keys()) == ["file", "torque"], f"{name}: example keys {list(e.keys())}")
        check(list(e["torque"].keys()) == cj, f"{name}: {e['file']} names {list(e['torque'].keys())}, not every channel in order")
        for c in channels:
            t = e["torque"][c["joint"]]
            check(isinstance(t, (int, float)) and c["min"] <= t <= c["max"], f"{name}: {e['file']}: {c['joint']} = {t} out of range")
        check(os.path.isfile(os.path.join(sample, e["file"])), f"{name}: {e['file']} missing")
for c in channels:
    ts = [e["torque"][c["joint"]] for e in train["examples"]]
    check(min(ts) == c["min"] and max(ts) == c["max"], f"{c['joint']}: training torques span {min(ts)}..{max(ts)}, not {c['min']}..{c['max']}")
print(f"channels ({len(cj)}): {', '.join(cj)}; every one at its min and max in training")


def max_corr(examples):
    cols = [[e["torque"][j] for e in examples] for j in cj]
    best = (0.0, None)
    for a in range(len(cols)):
        for b in range(a + 1, len(cols)):
            r = abs(corr(cols[a], cols[b]))
            if r > best[0]:
                best = (r, (cj[a], cj[b]))
    return best


rt, pt = max_corr(train["examples"])
rh, ph = max_corr(held["examples"])
print(f"max |corr| between channels' torques: training {rt:.4f} ({pt[0]} / {pt[1]}), held-out {rh:.4f} ({ph[0]} / {ph[1]})")
check(rt < 0.3, f"training torques correlated: |corr| {rt:.3f} >= 0.3")
check(rh < 0.3, f"held-out torques correlated: |corr| {rh:.3f} >= 0.3")
logged = re.search(r"max \|corr\| between channels' torques ([0-9.]+) \(training\), ([0-9.]+) \(held-out\)", log)
check(logged and abs(float(logged.group(1)) - rt) < 6e-4 and abs(float(logged.group(2)) - rh) < 6e-4,
      "synth's reported correlations differ from the ones computed here")
train_vectors = {tuple(e["torque"][j] for j in cj) for e in train["examples"]}
for e in held["examples"]:
    check(tuple(e["torque"][j] for j in cj) not in train_vectors, f"held-out {e['file']} repeats a training torque combination")
for j in cj:
    tv = {e["torque"][j] for e in train["examples"]}
    check(not any(e["torque"][j] in tv for e in held["examples"]), f"{j}: a held-out torque equals a training one")
print("held-out: no torque of any channel equals a training one (angles: checked below)")

# --- the targets, read here: which body vertices each channel's muscle targets move
targets = {}
for line in log.splitlines():
    m = re.match(r"channel (\S+): .*; (\d+) vertices: (.*)$", line)
    if m:
        targets[m.group(1)] = (int(m.group(2)), re.findall(r"(targets/\S+\.target\.gz) \((\d+) vertices", m.group(3)))
check(sorted(targets) == sorted(cj), f"synth logged channels {sorted(targets)}, the manifest has {sorted(cj)}")
region = {}
target_offsets = {}  # channel -> {vertex: summed offset of its targets at full strength, m}
for j in cj:
    logged_region, files = targets[j]
    check(files, f"{j}: no target logged")
    reg = set()
    for f, count in files:
        moved, lines = set(), 0
        offsets = target_offsets.setdefault(j, {})
        with gzip.open(os.path.join(data, f), "rt") as g:
            for line in g:
                p = line.split()
                if not p or p[0].startswith("#"):
                    continue
                v = int(p[0])
                lines += v < nv
                if v < nv and any(float(x) != 0.0 for x in p[1:4]):
                    moved.add(v)
                    o = offsets.setdefault(v, [0.0, 0.0, 0.0])
                    for k in range(3):
                        o[k] += 0.1 * float(p[1 + k])  # decimetres -> m; a channel's targets add
        check(lines == int(count), f"{f}: {lines} body vertices here, synth says {count}")
        reg |= moved
    check(len(reg) == logged_region, f"{j}: region of {len(reg)} vertices here, synth says {logged_region}")
    region[j] = reg
    print(f"  {j}: {len(reg)} vertices ({' + '.join(f'{os.path.basename(f)} {c}' for f, c in files)})")
overlaps = {}
for a in range(len(cj)):
    for b in range(a + 1, len(cj)):
        n = len(region[cj[a]] & region[cj[b]])
        if n:
            overlaps[(cj[a], cj[b])] = n
            print(f"  overlap {cj[a]} / {cj[b]}: {n} vertices")
logged_overlaps = {(a, b): int(n) for a, b, n in re.findall(r"overlap (\S+) / (\S+): (\d+) vertices", log)}
check(logged_overlaps == overlaps, f"synth's overlaps {logged_overlaps} differ from {overlaps}")

# --- the examples
parent = {}
for i, n in enumerate(nodes):
    for c in n.get("children", []):
        parent[c] = i


def below(top):
    out = set()
    for i in range(len(nodes)):
        a = i
        while a is not None:
            if a == top:
                out.add(i)
                break
            a = parent.get(a)
    return out


moved_nodes = set()
for j in cj:
    moved_nodes |= below(idx[j])
touched = set().union(*region.values())
still = []  # vertices that must stay exactly at rest: no moved bone's weight, no target
for v in range(nv):
    if v in touched:
        continue
    infl = [skin_joints[js[4 * v + k]] for js, ws in zip(joints, weights) for k in range(4) if ws[4 * v + k] > 0]
    if not any(i in moved_nodes for i in infl):
        still.append(v)
check(len(still) > 1000, f"only {len(still)} vertices are outside every moving part")

kind_dir = {"upperarm": (2, +1), "calf": (2, -1), "foot": (1, -1)}  # (world axis, sign) the child's head moves along
checked = 0
angles = {name: {j: set() for j in cj} for name in manifests}
for name, m in manifests.items():
    for e in m["examples"]:
        a = tsk_gltf.Asset(os.path.join(sample, e["file"]))
        en = a.json["nodes"]
        check([n.get("name") for n in en] == names, f"{e['file']}: node names differ from rig.glb")
        check(all(en[i].get("translation") == nodes[i].get("translation") for i in range(1, len(nodes))),
              f"{e['file']}: bone translations differ from rig.glb")
        check(en[0].get("mesh") == 0 and "skin" not in en[0], f"{e['file']}: node 0 is not an unskinned mesh node")
        p = a.json["meshes"][0]["primitives"][0]
        check(a.accessor(p["attributes"]["POSITION"])["count"] == nv, f"{e['file']}: vertex count")
        ex = a.json["asset"]["extras"]["channels"]
        check(list(ex.keys()) == cj, f"{e['file']}: extras channels {list(ex.keys())}")
        w = world(en)
        for j in cj:
            check(ex[j]["torque"] == e["torque"][j], f"{e['file']}: {j}: extras torque {ex[j]['torque']} != manifest {e['torque'][j]}")
            i = idx[j]
            ang = ex[j]["angle_deg"]
            angles[name][j].add(ang)
            if j.startswith("lowerarm"):
                got = angle_deg(qrot(w[parent[i]][0], (0, 1, 0)), qrot(w[i][0], (0, 1, 0)))
                check(abs(got - ang) < 1e-3, f"{e['file']}: {j}: elbow angle {got:.4f} deg, extras say {ang}")
            else:
                turn = qangle_deg(qmul(tuple(en[i]["rotation"]), qconj(tuple(nodes[i]["rotation"]))))
                check(abs(turn - ang) < 1e-3, f"{e['file']}: {j}: turned {turn:.4f} deg beyond rest, extras say {ang}")
                axis, sign = kind_dir[j.split("_")[0]]
                # The child's head seen from the joint, in the frame the parent has at rest (a turn of the
                # parent, such as the knee's for the ankle, taken out).
                child, pj = nodes[i]["children"][0], parent[i]
                rel = lambda ww: qrot(qconj(ww[pj][0]), tuple(c - j for c, j in zip(ww[child][1], ww[i][1])))  # noqa: E731
                moved = (qrot(rest_world[pj][0], rel(w))[axis] - qrot(rest_world[pj][0], rel(rest_world))[axis]) * sign
                check(ang < 1 or moved > 0, f"{e['file']}: {j}: turned {ang} deg the wrong way ({moved:+.4f} m)")
        pos = a.read(p["attributes"]["POSITION"])
        bad = [v for v in still if pos[3 * v:3 * v + 3] != rest[3 * v:3 * v + 3]]
        check(not bad, f"{e['file']}: {len(bad)} vertices outside every moving part moved (first {bad[:3]})")
        checked += 1
for j in cj:
    check(not angles["manifest.json"][j] & angles["heldout.json"][j], f"{j}: a held-out angle equals a training one")

# --- the ground truth, recomputed here for three examples: y = DQS(rest + sum_c bulge_c * targets_c), with
# the skin transforms world(pose) * world(rest)^-1 of the examples' own nodes.
def dq_of(r, t):
    return r, tuple(0.5 * c for c in qmul((t[0], t[1], t[2], 0.0), r))


inv_rest = {i: (qconj(r), qrot(qconj(r), tuple(-c for c in t))) for i, (r, t) in rest_world.items()}
worst = 0.0
for f in ("examples/000.glb", "examples/031.glb", "heldout/007.glb"):
    a = tsk_gltf.Asset(os.path.join(sample, f))
    w = world(a.json["nodes"])
    ex = a.json["asset"]["extras"]["channels"]
    dq = {}
    for i in set(skin_joints):
        r0, t0 = inv_rest[i]
        r1, t1 = w[i]
        dq[i] = dq_of(qmul(r1, r0), tuple(a_ + b_ for a_, b_ in zip(qrot(r1, t0), t1)))
    pos = a.read(a.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"])
    for v in range(nv):
        x = list(rest[3 * v:3 * v + 3])
        for j in cj:
            o = target_offsets[j].get(v)
            if o:
                x = [x[k] + ex[j]["bulge"] * o[k] for k in range(3)]
        infl = [(ws[4 * v + k], skin_joints[js[4 * v + k]]) for js, ws in zip(joints, weights) for k in range(4) if ws[4 * v + k] > 0]
        pivot = max(infl)[1]
        real, dual = [0.0] * 4, [0.0] * 4
        for wt, i in infl:
            r, d = dq[i]
            sgn = 1.0 if sum(a_ * b_ for a_, b_ in zip(r, dq[pivot][0])) >= 0 else -1.0
            real = [real[k] + sgn * wt * r[k] for k in range(4)]
            dual = [dual[k] + sgn * wt * d[k] for k in range(4)]
        n = math.sqrt(sum(c * c for c in real))
        real, dual = tuple(c / n for c in real), tuple(c / n for c in dual)
        t = qmul(dual, qconj(real))
        y = [c + 2.0 * tt for c, tt in zip(qrot(real, x), t[:3])]
        worst = max(worst, max(abs(y[k] - pos[3 * v + k]) for k in range(3)))
check(worst < 2e-5, f"examples differ from DQS(rest + bulge * targets) recomputed here by up to {worst:.3g} m")
print(f"ground truth: 3 examples recomputed here (DQS of rest + bulge x targets) to within {worst:.2g} m")
print(f"{checked} example files: rig nodes, poses as their angles say, {len(still)} vertices outside every moving part exactly at rest")
