# Sourced by the corpus tests (hostile_inputs.sh, silent_wrong.sh); needs $scratch/arm/manifest.json.
# manifest_with ROLE FILE OUT: a manifest like the valid one (absolute paths), with the rig (ROLE rig)
# or the first example (any other ROLE) replaced by FILE, written to OUT.
manifest_with() {
  python3 - "$scratch/arm/manifest.json" "$1" "$2" "$3" <<'PY'
import json, os, sys
src, role, file, out = sys.argv[1:]
m = json.load(open(src))
folder = os.path.dirname(os.path.abspath(src))
m["rig"] = os.path.join(folder, m["rig"])
for e in m["examples"]:
    e["file"] = os.path.join(folder, e["file"])
if role == "rig":
    m["rig"] = file
else:
    m["examples"][0]["file"] = file
json.dump(m, open(out, "w"), indent=1)
PY
}
