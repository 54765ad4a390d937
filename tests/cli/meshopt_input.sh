#!/usr/bin/env bash
# CTest cli_meshopt_input: EXT_meshopt_compression input, made with the real tools, read by the commands.
#
#   meshopt_input.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# Tools, pinned, installed into SCRATCH_DIR/../npm when missing (a lock keeps parallel runs apart):
# gltfpack 1.3.0, @gltf-transform/cli 4.5.1 (which brings @gltf-transform/core, /extensions and the
# meshoptimizer encoder), gltf-validator 2.0.0-dev.3.10.
# (a) samples/arm's rig and example 007 through `gltfpack -cc` (quantized, filtered, welded),
#     `gltfpack -cc -noq` and `gltf-transform meshopt` (reordered, quantized): where the validator reports
#     no error, `torqueskin lint` reports none either (no error or warning where it reports neither), and
#     `inspect` sees the original's triangles, welded vertices and joints, and its rest-pose bounding box
#     within the quantization step (dequantized by node transforms or inverse bind matrices).
# (b) `fit` on a manifest whose rig and examples are compressed losslessly (meshopt_lossless.mjs: no
#     reorder, no quantization): `pose` gives byte for byte the uncompressed fit's output.
# (c) `fit` on `gltf-transform meshopt` copies of the rig and every example: the posed vertices match
#     the uncompressed fit's (nearest neighbour, the rig is reordered) within 2e-3 of the bounding box.
# (d) a fitted model compressed view by view (meshopt_pack_views.mjs, which keeps TSK_torque_skinning):
#     the validator and `lint --fail-on warning` are clean, `pose` with it (and with a compressed pose
#     file) is byte-identical to the uncompressed model's, `bench` and `preview` (when built) read it.
# Exit status 0 when every check passes, 1 otherwise.
set -uo pipefail
export PYTHONDONTWRITEBYTECODE=1
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
die() { echo "FAIL: $*" >&2; exit 1; }
here="$src/tests/cli"
arm="$src/samples/arm"
npm_dir="$work/../npm"

# --- tools ----------------------------------------------------------------------------------------------
command -v node > /dev/null || die "node is not installed (Node 20 + npm run glTF-Transform, gltfpack and the validator)"
mkdir -p "$npm_dir"
exec 9> "$npm_dir/.meshopt_input.lock"
flock 9 2> /dev/null || true
version_of() { node -e "try{console.log(require('$npm_dir/node_modules/$1/package.json').version)}catch(e){}" 2> /dev/null; }
want=()
[ "$(version_of gltfpack)" = 1.3.0 ] || want+=(gltfpack@1.3.0)
[ "$(version_of @gltf-transform/cli)" = 4.5.1 ] || want+=(@gltf-transform/cli@4.5.1)
[ "$(version_of gltf-validator)" = 2.0.0-dev.3.10 ] || want+=(gltf-validator@2.0.0-dev.3.10)
if [ "${#want[@]}" -gt 0 ]; then
  echo "installing ${want[*]} into $npm_dir"
  npm install --prefix "$npm_dir" --no-audit --no-fund --silent "${want[@]}" || die "npm install ${want[*]} failed (is the npm registry reachable?)"
fi
flock -u 9 2> /dev/null || true
gltfpack="$npm_dir/node_modules/.bin/gltfpack"
gltf_transform="$npm_dir/node_modules/.bin/gltf-transform"
validate() { node "$here/run_gltf_validator.mjs" --modules "$npm_dir" "$1"; }
lossless() { node "$here/meshopt_lossless.mjs" --modules "$npm_dir" "$1" "$2" || fail "meshopt_lossless.mjs $1"; }
pack_views() { node "$here/meshopt_pack_views.mjs" --modules "$npm_dir" "$1" "$2" || fail "meshopt_pack_views.mjs $1"; }

# --- (a) what the tools write, as lint and inspect see it ------------------------------------------------
mkdir -p "$work/a"
for name in rig 007; do
  in="$arm/rig.glb"
  [ "$name" = 007 ] && in="$arm/examples/007.glb"
  "$gltfpack" -i "$in" -o "$work/a/${name}_cc.glb" -cc > /dev/null || fail "gltfpack -cc $in"
  "$gltfpack" -i "$in" -o "$work/a/${name}_noq.glb" -cc -noq > /dev/null || fail "gltfpack -cc -noq $in"
  "$gltf_transform" meshopt "$in" "$work/a/${name}_gt.glb" > /dev/null 2>&1 || fail "gltf-transform meshopt $in"
  "$tsk" inspect --format json "$in" > "$work/a/${name}.json" || fail "inspect $in"
  for variant in cc noq gt; do
    f="$work/a/${name}_${variant}.glb"
    [ -f "$f" ] || continue
    validate "$f" > "$f.validator.txt"
    v_errors=$(sed -n 's/.*glTF-Validator [^:]*: \([0-9]*\) errors, \([0-9]*\) warnings.*/\1/p' "$f.validator.txt")
    v_warnings=$(sed -n 's/.*glTF-Validator [^:]*: \([0-9]*\) errors, \([0-9]*\) warnings.*/\2/p' "$f.validator.txt")
    [ -n "$v_errors" ] || { fail "the validator did not run on $f: $(cat "$f.validator.txt")"; continue; }
    "$tsk" lint --format json --override TSK_EXTENSION_MISSING=info "$f" > "$f.lint.json"
    read -r l_errors l_warnings < <(python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["issues"]; print(r["numErrors"], r["numWarnings"])' "$f.lint.json")
    echo "$(basename "$f"): validator $v_errors errors, $v_warnings warnings; lint $l_errors errors, $l_warnings warnings"
    [ "$v_errors" = 0 ] && [ "$l_errors" != 0 ] && fail "$f: the validator reports no error, lint does: $(cat "$f.lint.json")"
    [ "$v_errors" = 0 ] && [ "$v_warnings" = 0 ] && [ "$l_warnings" != 0 ] && fail "$f: the validator is clean, lint warns: $(cat "$f.lint.json")"
    grep -q BUFFER_NON_FIRST_GLB "$f.lint.json" && fail "$f: lint reports the fallback buffer as BUFFER_NON_FIRST_GLB"
    "$tsk" inspect --format json "$f" > "$f.inspect.json" || { fail "inspect $f"; continue; }
    python3 - "$work/a/${name}.json" "$f.inspect.json" << 'PY' || fail "inspect of $f differs from the original's"
import json, math, sys
a, b = (json.load(open(p))["meshes"][0] for p in sys.argv[1:3])
ok = True
for key in ("triangles", "welded_vertices", "welded_triangles"):
    if a[key] != b[key]:
        print(f"{sys.argv[2]}: {key} {b[key]} (original {a[key]})"); ok = False
if len(a.get("joints", [])) != len(b.get("joints", [])):
    print(f"{sys.argv[2]}: {len(b.get('joints', []))} joints (original {len(a.get('joints', []))})"); ok = False
lo, hi = a["rest_bounds"]["min"], a["rest_bounds"]["max"]
diag = math.dist(lo, hi)
worst = max(max(abs(x - y) for x, y in zip(a["rest_bounds"][k], b["rest_bounds"][k])) for k in ("min", "max"))
print(f"{sys.argv[2].split('/')[-1]}: rest bounding box within {worst / diag:.2e} of the diagonal")
if worst > diag / 2**13:  # 14-bit positions: one step is diag / 16383 at most
    print(f"{sys.argv[2]}: rest bounds {b['rest_bounds']} vs original {a['rest_bounds']}"); ok = False
sys.exit(0 if ok else 1)
PY
  done
done

# --- (b)/(c) fit on compressed rig and examples -----------------------------------------------------------
# copy_manifest DIR COMPRESSOR: DIR/manifest.json beside compressed copies of the rig and examples.
copy_manifest() {
  mkdir -p "$1/examples"
  cp "$arm/manifest.json" "$1/manifest.json"
  "$2" "$arm/rig.glb" "$1/rig.glb"
  for e in "$arm"/examples/*.glb; do "$2" "$e" "$1/examples/$(basename "$e")"; done
}
quantized() { "$gltf_transform" meshopt "$1" "$2" > /dev/null 2>&1 || fail "gltf-transform meshopt $1"; }
copy_manifest "$work/lossless" lossless
copy_manifest "$work/quantized" quantized
grep -q EXT_meshopt_compression "$work/lossless/examples/000.glb" || fail "meshopt_lossless.mjs did not compress"
"$tsk" --quiet fit "$arm/manifest.json" -o "$work/plain.glb" || die "fit on samples/arm"
"$tsk" --quiet fit "$work/lossless/manifest.json" -o "$work/lossless.glb" || fail "fit on the losslessly compressed arm"
"$tsk" --quiet fit "$work/quantized/manifest.json" -o "$work/quantized.glb" || fail "fit on the gltf-transform meshopt arm"
for m in plain lossless quantized; do
  [ -f "$work/$m.glb" ] && "$tsk" --quiet pose "$work/$m.glb" --pose "$arm/examples/007.glb" --torque 20 -o "$work/$m.posed.glb"
done
cmp -s "$work/plain.posed.glb" "$work/lossless.posed.glb" || fail "pose of the lossless-meshopt fit differs from the uncompressed fit's"
grep -q EXT_meshopt_compression "$work/lossless.glb" && fail "the fit output still names EXT_meshopt_compression"
python3 - "$here" "$work/plain.posed.glb" "$work/quantized.posed.glb" << 'PY' || fail "the quantized-meshopt fit poses differently"
import math, sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import Asset
def positions(path):
    asset = Asset(path)
    prim = asset.json["meshes"][0]["primitives"][0]
    flat = asset.read(prim["attributes"]["POSITION"])
    return [tuple(flat[i:i + 3]) for i in range(0, len(flat), 3)] if not isinstance(flat[0], (list, tuple)) else [tuple(p) for p in flat]
a, b = positions(sys.argv[2]), positions(sys.argv[3])
lo = [min(p[k] for p in a) for k in range(3)]
hi = [max(p[k] for p in a) for k in range(3)]
diag = math.dist(lo, hi)
# The compressed rig is reordered: match each vertex to its nearest neighbour, both ways.
def worst(xs, ys):
    return max(min(math.dist(x, y) for y in ys) for x in xs)
w = max(worst(a, b), worst(b, a)) / diag
print(f"quantized meshopt fit: {len(b)} vertices ({len(a)} uncompressed), posed within {w:.2e} of the bounding-box diagonal")
sys.exit(0 if len(a) == len(b) and w < 2e-3 else 1)
PY

# --- (d) a compressed fitted model: pose, bench, lint, preview --------------------------------------------
pack_views "$work/plain.glb" "$work/model_mo.glb"
pack_views "$arm/examples/007.glb" "$work/pose_mo.glb"
validate "$work/model_mo.glb" > "$work/model_mo.validator.txt" || fail "the validator reports errors or warnings on the compressed model: $(cat "$work/model_mo.validator.txt")"
"$tsk" lint --fail-on warning "$work/model_mo.glb" > "$work/model_mo.lint.txt" || fail "lint of the compressed model: $(cat "$work/model_mo.lint.txt")"
"$tsk" --quiet pose "$work/model_mo.glb" --pose "$arm/examples/007.glb" --torque 20 -o "$work/model_mo.posed.glb" || fail "pose with the compressed model"
cmp -s "$work/plain.posed.glb" "$work/model_mo.posed.glb" || fail "pose with the compressed model differs"
"$tsk" --quiet pose "$work/plain.glb" --pose "$work/pose_mo.glb" --torque 20 -o "$work/pose_mo.posed.glb" || fail "pose with a compressed pose file"
cmp -s "$work/plain.posed.glb" "$work/pose_mo.posed.glb" || fail "pose with a compressed pose file differs"
"$tsk" bench "$work/model_mo.glb" --frames 5 --repetitions 1 > /dev/null || fail "bench on the compressed model"
preview="$(dirname "$tsk")/torqueskin-preview"
if [ -x "$preview" ]; then
  "$preview" -q --builtin-font --width 64 --height 80 "$work/plain.glb" -o "$work/plain.png" || fail "preview"
  "$preview" -q --builtin-font --width 64 --height 80 "$work/model_mo.glb" -o "$work/model_mo.png" || fail "preview of the compressed model"
  cmp -s "$work/plain.png" "$work/model_mo.png" || fail "preview of the compressed model differs"
fi
# Damaged compressed data: exit 1 with the JSON pointer, never a crash.
broken_view=$(python3 - "$work/model_mo.glb" "$work/broken.glb" << 'PY'
import json, struct, sys
data = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", data, 12)[0]
doc = json.loads(data[20:20 + n])
view = next(i for i, v in enumerate(doc["bufferViews"]) if "EXT_meshopt_compression" in v.get("extensions", {}))
doc["bufferViews"][view]["extensions"]["EXT_meshopt_compression"]["count"] += 1
print(view)
text = json.dumps(doc).encode()
text += b" " * (-len(text) % 4)
rest = data[20 + n:]
open(sys.argv[2], "wb").write(struct.pack("<III", 0x46546C67, 2, 20 + len(text) + len(rest)) + struct.pack("<II", len(text), 0x4E4F534A) + text + rest)
PY
)
out=$("$tsk" --quiet pose "$work/broken.glb" --pose "$arm/examples/007.glb" --torque 20 -o "$work/broken.posed.glb" 2>&1)
rc=$?
[ "$rc" = 1 ] || fail "pose on a damaged compressed model exited $rc (want 1): $out"
echo "$out" | grep -q "/bufferViews/$broken_view/byteLength: " || fail "the damaged model's error names no pointer: $out"
"$tsk" lint "$work/broken.glb" | grep -q TSK_MESHOPT_INVALID || fail "lint does not report TSK_MESHOPT_INVALID on the damaged model"

[ "$status" = 0 ] && echo "meshopt_input: all checks passed"
exit "$status"
