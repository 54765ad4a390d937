#!/usr/bin/env bash
# CTest cli_fit_draco: `torqueskin fit --draco` (KHR_draco_mesh_compression, sequential encoder, lossless).
#
#   fit_draco.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# A generated arm is fitted without and with --draco. The --draco output must be smaller, carry the
# extension as the spec lays it out (required, accessors without bufferView), and `torqueskin pose`
# on both at three (pose, torque) pairs must give the same POSITION arrays within 1e-6 × the bounding-box
# diagonal (the encoding is lossless, so a reorder of the vertices or any lost value would show here).
# The Khronos glTF-Validator runs on the --draco output when it is installed beside the scratch folder
# (SCRATCH_DIR/../npm, see schema_and_validator.sh); CesiumMan is fitted and posed too when it is there.
set -uo pipefail
export PYTHONDONTWRITEBYTECODE=1
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
here="$src/tests/cli"

# compare A.glb B.glb: max |POSITION difference| over the bbox diagonal of A, printed; fails over 1e-6.
compare() {
  python3 - "$here" "$1" "$2" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import Asset
a, b = Asset(sys.argv[2]), Asset(sys.argv[3])
def positions(asset):
    out = []
    for mesh in asset.json.get("meshes", []):
        for prim in mesh["primitives"]:
            out.extend(asset.read(prim["attributes"]["POSITION"]))
    return out
pa, pb = positions(a), positions(b)
if len(pa) != len(pb) or not pa:
    sys.exit(f"{sys.argv[3]}: {len(pb) // 3} posed vertices, {sys.argv[2]} has {len(pa) // 3}")
lo = [min(pa[c::3]) for c in range(3)]
hi = [max(pa[c::3]) for c in range(3)]
diag = math.dist(lo, hi)
dev = max(abs(x - y) for x, y in zip(pa, pb))
print(f"{len(pa) // 3} vertices, max deviation {dev:.3g} = {dev / diag:.3g} x bbox diagonal")
sys.exit(0 if dev <= 1e-6 * diag else 1)
PY
}

# check_draco FILE: the extension's JSON layout (glTF's KHR_draco_mesh_compression, no fallback).
check_draco() {
  python3 - "$here" "$1" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import Asset, tsk_extensions
a = Asset(sys.argv[2])
j = a.json
E = "KHR_draco_mesh_compression"
assert E in j.get("extensionsUsed", []) and E in j.get("extensionsRequired", []), "extension not used/required"
[(node, _)] = tsk_extensions(j)
mesh = j["meshes"][j["nodes"][node]["mesh"]]
for p, prim in enumerate(mesh["primitives"]):
    ext = prim["extensions"][E]
    view = j["bufferViews"][ext["bufferView"]]
    assert "byteStride" not in view and "target" not in view, f"primitive {p}: the Draco bufferView has a stride or target"
    assert set(ext["attributes"]) == set(prim["attributes"]), f"primitive {p}: not every attribute is compressed"
    for name, acc in list(prim["attributes"].items()) + [("indices", prim["indices"])]:
        acc = j["accessors"][acc]
        assert "bufferView" not in acc, f"primitive {p}: {name} keeps a bufferView"
        assert acc["count"] > 0 and "componentType" in acc and "type" in acc
    pos = j["accessors"][prim["attributes"]["POSITION"]]
    assert "min" in pos and "max" in pos, f"primitive {p}: POSITION lost min/max"
print(f"ok   {sys.argv[2]}: KHR_draco_mesh_compression on {len(mesh['primitives'])} primitive(s), required, no fallback")
PY
}

"$tsk" -q synth arm -o "$work/arm" || fail "synth arm"
m="$work/arm/manifest.json"
"$tsk" -q fit "$m" -o "$work/plain.glb" || fail "fit"
"$tsk" -q fit "$m" -o "$work/draco.glb" --draco || fail "fit --draco"
"$tsk" -q fit "$m" -o "$work/draco2.glb" --draco || fail "fit --draco (again)"
cmp -s "$work/draco.glb" "$work/draco2.glb" || fail "two --draco fits of the same input differ"
"$tsk" -q fit "$m" -o "$work/draco.gltf" --draco || fail "fit --draco to .gltf"
plain=$(stat -c %s "$work/plain.glb"); draco=$(stat -c %s "$work/draco.glb")
echo "sizes: plain $plain bytes, --draco $draco bytes ($(( (plain - draco) * 100 / plain ))% smaller)"
[ "$draco" -lt "$plain" ] || fail "the --draco output ($draco bytes) is not smaller than the plain one ($plain bytes)"
check_draco "$work/draco.glb" || fail "draco.glb: the KHR_draco_mesh_compression layout is wrong"
check_draco "$work/draco.gltf" || fail "draco.gltf: the KHR_draco_mesh_compression layout is wrong"

# An independent decoder (Debian's draco_decoder, when installed) reads the bitstream back as the same
# vertices in the same order (OBJ prints 6 decimals) and the same triangles.
if command -v draco_decoder >/dev/null; then
  python3 - "$here" "$work/plain.glb" "$work/draco.glb" "$work/bitstream" <<'PY' || fail "draco_decoder does not give back the vertices and triangles"
import subprocess, sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import Asset
plain, packed, stem = Asset(sys.argv[2]), Asset(sys.argv[3]), sys.argv[4]
for p, (pp, dp) in enumerate(zip(plain.json["meshes"][0]["primitives"], packed.json["meshes"][0]["primitives"])):
    view = packed.json["bufferViews"][dp["extensions"]["KHR_draco_mesh_compression"]["bufferView"]]
    at = view.get("byteOffset", 0)
    open(f"{stem}{p}.drc", "wb").write(packed.buffers[0][at:at + view["byteLength"]])
    subprocess.run(["draco_decoder", "-i", f"{stem}{p}.drc", "-o", f"{stem}{p}.obj"], check=True, stdout=subprocess.DEVNULL)
    v, f = [], []
    for line in open(f"{stem}{p}.obj"):
        if line.startswith("v "):
            v.extend(float(x) for x in line.split()[1:4])
        elif line.startswith("f "):
            f.extend(int(x.split("/")[0]) - 1 for x in line.split()[1:])
    pos, idx = plain.read(pp["attributes"]["POSITION"]), plain.read(pp["indices"])
    assert len(v) == len(pos), f"primitive {p}: {len(v) // 3} decoded vertices, {len(pos) // 3} in the plain fit"
    assert max(abs(a - b) for a, b in zip(v, pos)) <= 6e-7, f"primitive {p}: decoded positions differ (reordered?)"
    assert f == idx, f"primitive {p}: decoded triangles differ"
    print(f"ok   draco_decoder: primitive {p}: {len(v) // 3} vertices and {len(f) // 3} triangles in glTF order")
PY
else
  echo "skip draco_decoder: not installed (Debian package draco)"
fi

# Morph targets are not compressed: --draco refuses them, naming the mesh (a copy of the arm whose rig
# gets one target).
cp -r "$work/arm" "$work/arm_morph" || fail "copy the arm"
python3 - "$work/arm_morph/rig.glb" <<'PY' || fail "adding a morph target to the rig"
import json, struct, sys
data = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", data, 12)[0]
j, rest = json.loads(data[20:20 + n]), data[20 + n:]
prim = j["meshes"][0]["primitives"][0]
prim["targets"] = [{"POSITION": prim["attributes"]["NORMAL"]}]
js = json.dumps(j).encode()
js += b" " * (-len(js) % 4)
open(sys.argv[1], "wb").write(struct.pack("<III", 0x46546C67, 2, 20 + len(js) + len(rest)) + struct.pack("<II", len(js), 0x4E4F534A) + js + rest)
PY
"$tsk" -q fit "$work/arm_morph/manifest.json" -o "$work/morph.glb" --draco 2>"$work/morph.err" && fail "fit --draco accepted morph targets"
grep -q 'mesh 0 ("arm_mesh") has morph targets' "$work/morph.err" || fail "unexpected error for morph targets: $(cat "$work/morph.err")"
[ -e "$work/morph.glb" ] && fail "a refused --draco fit left an output"
echo "ok   morph targets refused: $(cat "$work/morph.err")"

# The same posed positions from both (three poses and torques, one beyond the fitted range).
i=0
for case in "heldout/000.glb 0" "heldout/001.glb 20" "examples/003.glb 55"; do
  set -- $case
  pose="$work/arm/$1"; torque=$2
  [ -f "$pose" ] || pose=$(ls "$work"/arm/examples/*.glb | head -1)
  for v in plain draco; do
    "$tsk" -q pose "$work/$v.glb" --pose "$pose" --torque "$torque" -o "$work/posed_${v}_$i.glb" || fail "pose $v.glb at $pose, torque $torque"
  done
  compare "$work/posed_plain_$i.glb" "$work/posed_draco_$i.glb" || fail "--draco changes the posed mesh at $pose, torque $torque"
  i=$((i + 1))
done
"$tsk" -q pose "$work/draco.gltf" --pose "$pose" --torque 10 -o "$work/posed_gltf.glb" || fail "pose draco.gltf"
"$tsk" -q pose "$work/plain.glb" --pose "$pose" --torque 10 -o "$work/posed_plain_gltf.glb" || fail "pose plain.glb"
compare "$work/posed_plain_gltf.glb" "$work/posed_gltf.glb" || fail "draco.gltf poses differently"

# The Khronos glTF-Validator (it does not decode Draco: this checks the JSON and the accessors' layout).
npm_dir=$(cd "$work/.." && pwd)/npm
if [ -d "$npm_dir/node_modules/gltf-validator" ] && command -v node >/dev/null; then
  node "$here/run_gltf_validator.mjs" --modules "$npm_dir" "$work/draco.glb" "$work/draco.gltf" >"$work/validator.txt" 2>&1
  rc=$?
  cat "$work/validator.txt"
  [ $rc -le 1 ] || fail "the glTF-Validator could not run"
  grep -q " ERROR " "$work/validator.txt" && fail "the glTF-Validator reports errors on the --draco output"
  echo "ok   glTF-Validator: no error"
else
  echo "skip glTF-Validator: not installed in $npm_dir (run cli_schema_and_validator first)"
fi

# A real rig with several joints, when the shared data is there.
cesium="$src/../shared/data/CesiumMan/glTF/CesiumMan.gltf"
if [ -f "$cesium" ]; then
  "$tsk" -q synth --from "$cesium" -o "$work/cesium" || fail "synth --from CesiumMan"
  cm="$work/cesium/manifest.json"
  "$tsk" -q fit "$cm" -o "$work/cesium_plain.glb" || fail "fit CesiumMan"
  "$tsk" -q fit "$cm" -o "$work/cesium_draco.glb" --draco || fail "fit CesiumMan --draco"
  echo "CesiumMan sizes: plain $(stat -c %s "$work/cesium_plain.glb"), --draco $(stat -c %s "$work/cesium_draco.glb") bytes"
  check_draco "$work/cesium_draco.glb" || fail "cesium_draco.glb: the KHR_draco_mesh_compression layout is wrong"
  cpose=$(python3 -c 'import json, os, sys; m = sys.argv[1]; e = json.load(open(m))["examples"]; print(os.path.join(os.path.dirname(m), e[len(e) // 2]["file"]), e[len(e) // 2]["torque"])' "$cm")
  set -- $cpose
  for v in plain draco; do
    "$tsk" -q pose "$work/cesium_$v.glb" --pose "$1" --torque "$2" -o "$work/cesium_posed_$v.glb" || fail "pose cesium_$v.glb"
  done
  compare "$work/cesium_posed_plain.glb" "$work/cesium_posed_draco.glb" || fail "--draco changes the posed CesiumMan"
else
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$cesium not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "skip CesiumMan: $cesium is not there"
fi
echo "fit_draco: all checks passed"
