#!/usr/bin/env bash
# The folder rule for external resources, in lint as in every other command: a buffer or image URI
# that is absolute, has a scheme, or leads out of the glTF's folder (`..`, `%2e%2e`, a symbolic link)
# is never read. lint reports TSK_URI_OUTSIDE_ASSET at its JSON pointer and exits 1; inspect, pose
# and fit refuse the file naming the pointer; --allow-external-uris lifts the rule for relative
# escapes (lint then reads the buffer and its smoke evaluation runs). Images are never read, but
# their references obey the same rule, so no command passes on one lint refuses.
# Usage: uri_confinement.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "$2/tests/cli/cli_test_common.sh"
mkdir -p "$scratch/in" "$scratch/fitted"
tiny_arm "$scratch/fitted/model.gltf"

# shellcheck source=manifest_with.sh
source "$src/tests/cli/manifest_with.sh"

# The cases: in/NAME.gltf with one URI replaced. The buffer's bytes and a texture also lie outside in/.
python3 - "$scratch" <<'PY' > "$scratch/cases.txt" || { echo "FAIL: making the cases" >&2; exit 1; }
import json, os, shutil, sys
scratch = sys.argv[1]
inside = os.path.join(scratch, "in")
doc = json.load(open(os.path.join(scratch, "fitted", "model.gltf")))
bin_name = doc["buffers"][0]["uri"]
shutil.copy(os.path.join(scratch, "fitted", bin_name), os.path.join(inside, "model.bin"))
shutil.copy(os.path.join(scratch, "fitted", bin_name), os.path.join(scratch, "outside.bin"))
open(os.path.join(scratch, "outside.png"), "wb").write(b"\x89PNG\r\n\x1a\n")
open(os.path.join(inside, "texture.png"), "wb").write(b"\x89PNG\r\n\x1a\n")
for link, target in (("link.bin", "../outside.bin"), ("link.png", "../outside.png")):
    if not os.path.lexists(os.path.join(inside, link)):
        os.symlink(target, os.path.join(inside, link))
outside = os.path.abspath(scratch)
def write(name, buffer_uri, image_uri):
    d = json.loads(json.dumps(doc))
    d["buffers"][0]["uri"] = buffer_uri
    if image_uri is not None:
        d["images"] = [{"uri": image_uri}]
    json.dump(d, open(os.path.join(inside, name + ".gltf"), "w"))
write("valid", "model.bin", "texture.png")
for kind, pointer in (("buffer", "/buffers/0/uri"), ("image", "/images/0/uri")):
    ext = "bin" if kind == "buffer" else "png"
    for case, uri in (("dotdot", "../outside." + ext), ("percent", "%2e%2e/outside." + ext),
                      ("absolute", outside + "/outside." + ext), ("file", "file://" + outside + "/outside." + ext),
                      ("http", "http://example.com/outside." + ext), ("symlink", "link." + ext)):
        name = kind + "_" + case
        if kind == "buffer":
            write(name, uri, None)
        else:
            write(name, "model.bin", uri)
        print(f"{name}|{pointer}")
PY

# The valid file: lint clean, every command loads it.
out=$("$bin" lint "$scratch/in/valid.gltf" 2>&1); rc=$?
[ "$rc" = 0 ] || { fail "lint of the valid file: exit $rc"; echo "$out" | tail -5 >&2; }
grep -q TSK_URI_OUTSIDE_ASSET <<< "$out" && fail "lint of the valid file reports TSK_URI_OUTSIDE_ASSET"
"$bin" inspect "$scratch/in/valid.gltf" > /dev/null 2>&1 || fail "inspect of the valid file failed"

# has_code.py POINTER < lint report: whether TSK_URI_OUTSIDE_ASSET is an error at POINTER.
cat > "$scratch/has_code.py" <<'PY'
import json, sys
report = json.loads(sys.stdin.read())
hits = [m for m in report["issues"]["messages"] if m["code"] == "TSK_URI_OUTSIDE_ASSET" and m["pointer"] == sys.argv[1]]
sys.exit(0 if hits and hits[0]["severity"] == 0 else 1)
PY

while IFS='|' read -r name pointer; do
  [ -z "$name" ] && continue
  file="$scratch/in/$name.gltf"
  # lint: exit 1, the code at the pointer.
  out=$(timeout 20 "$bin" lint --format json "$file" 2>&1); rc=$?
  [ "$rc" = 1 ] || { fail "lint $name: exit $rc, expected 1"; echo "$out" | tail -3 >&2; }
  python3 "$scratch/has_code.py" "$pointer" <<< "$out" || fail "lint $name: no TSK_URI_OUTSIDE_ASSET error at $pointer"
  # inspect, pose (model and --pose) and fit (rig): exit 1, naming the file and the pointer.
  o="$scratch/out_$name.glb"
  manifest_with rig "$file" "$scratch/m_rig.json"
  for cmd in "inspect $file" "pose $file --pose $scratch/in/valid.gltf --torque 10 -o $o" \
             "pose $scratch/in/valid.gltf --pose $file --torque 10 -o $o" "-q fit $scratch/m_rig.json -o $o"; do
    rm -f "$o"
    # shellcheck disable=SC2086
    out=$(timeout 20 "$bin" $cmd 2>&1); rc=$?
    [ "$rc" = 1 ] || { fail "$cmd: exit $rc, expected 1"; echo "$out" | tail -3 >&2; }
    grep -qF "$name.gltf" <<< "$out" || { fail "$cmd: the message does not name the file"; echo "$out" | tail -3 >&2; }
    grep -qF "$pointer" <<< "$out" || { fail "$cmd: the message does not name $pointer"; echo "$out" | tail -3 >&2; }
    [ ! -e "$o" ] || fail "$cmd: wrote $o"
  done
  checked=$((checked + 1))
done < "$scratch/cases.txt"
[ "$checked" = 12 ] || fail "$checked URI cases run, 12 expected"

# The opt-out: relative escapes are followed (lint reads the buffer; the smoke evaluation runs);
# absolute and scheme URIs stay Khronos's NON_RELATIVE_URI warning and are not followed.
for name in buffer_dotdot buffer_percent buffer_symlink image_dotdot image_symlink; do
  out=$("$bin" --allow-external-uris lint --format json "$scratch/in/$name.gltf" 2>&1); rc=$?
  [ "$rc" = 0 ] || { fail "--allow-external-uris lint $name: exit $rc, expected 0"; echo "$out" | tail -5 >&2; }
  grep -q '"restShape"' <<< "$out" || fail "--allow-external-uris lint $name: the smoke evaluation did not run"
  "$bin" --allow-external-uris inspect "$scratch/in/$name.gltf" > /dev/null 2>&1 || fail "--allow-external-uris inspect $name failed"
done
out=$("$bin" --allow-external-uris lint --format json "$scratch/in/image_http.gltf" 2>&1)
grep -q NON_RELATIVE_URI <<< "$out" || fail "--allow-external-uris lint image_http: no NON_RELATIVE_URI warning"
grep -q TSK_URI_OUTSIDE_ASSET <<< "$out" && fail "--allow-external-uris lint image_http still reports TSK_URI_OUTSIDE_ASSET"

[ "$status" = 0 ] && echo "uri_confinement: $checked cases, lint and every loader refuse them alike"
exit "$status"
