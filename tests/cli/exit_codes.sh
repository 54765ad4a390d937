#!/usr/bin/env bash
# Exit codes and messages (issue 13; README "Exit status"): 0 done, 1 an input was read and is wrong
# (or lint found problems), 2 the command could not run (a bad option, a file that cannot be opened,
# read or written, standard output full). For every command: unreadable inputs (missing, FIFO, folder,
# a manifest naming a missing file) exit 2 naming it; damaged content (garbage, JSON nested 20,000
# levels, numbers past double's range, a glTF or CSV where a manifest belongs, damaged CSVs) exits 1
# naming the file; NaN, infinite, empty and
# out-of-range numeric options and wrong output paths are refused before any work, naming the option;
# a full standard output exits 2 saying so. No message carries library text (json.exception,
# std::bad_alloc, filesystem error) or a number printed with hundreds of digits.
# Usage: exit_codes.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
cd "$scratch" || exit 1
tiny_arm model.glb --formulation lbs-relative
"$bin" -q eval arm/manifest.json --formulation lbs-relative --csv errors.csv > /dev/null || { echo "FAIL: eval --csv" >&2; exit 1; }
pose=arm/heldout/000.glb

# The inputs that cannot be read, and the ones that are read and wrong.
mkfifo fifo.glb fifo.json fifo.csv
mkdir folder.glb folder.json folder.csv
printf 'not a glTF' > garbage.glb
printf '{"rig": ' > garbage.json
printf 'a,b\n1\n' > garbage.csv
# JSON nested 20,000 levels where the rig's path belongs (parsers that recurse overflow their stack).
python3 -c 'print("{\"rig\": " + "[" * 20000 + "]" * 20000 + "}")' > deep.json
# Damaged CSVs of eval's shape: a value NaN or past double's range, no rows, nothing, NUL bytes, one
# 5 MB line.
python3 - errors.csv <<'PY'
import sys
header, first, *rest = open(sys.argv[1]).read().splitlines()
def write(name, *rows):
    open(name, "w").write("\n".join(rows) + "\n")
write("nan_value.csv", header, first.rsplit(",", 1)[0] + ",nan", *rest)
write("value_1e400.csv", header, first.rsplit(",", 1)[0] + ",1e400", *rest)
write("header_only.csv", header)
open("empty.csv", "w").close()
open("nul.csv", "wb").write(b"\0" * 100)
write("long_line.csv", "a" * 5000000)
PY
python3 - arm/manifest.json <<'PY'
import json, os, sys
src = sys.argv[1]
folder = os.path.dirname(os.path.abspath(src))
m = json.load(open(src))
m["rig"] = os.path.join(folder, m["rig"])
for e in m["examples"]:
    e["file"] = os.path.join(folder, e["file"])
def write(name, change):
    d = json.loads(json.dumps(m))
    change(d)
    json.dump(d, open(name, "w"))
write("missing_rig.json", lambda d: d.update(rig=os.path.join(folder, "nope.glb")))
write("missing_example.json", lambda d: d["examples"][0].update(file=os.path.join(folder, "nope.glb")))
write("fifo_example.json", lambda d: d["examples"][0].update(file=os.path.abspath("fifo.glb")))
# Numbers JSON parsers overflow on, and values of the wrong type.
text = json.dumps(m).replace('"max": ' + json.dumps(m["torque"]["max"]), '"max": 1e400', 1)
open("torque_1e400.json", "w").write(text)
write("torque_string.json", lambda d: d["examples"][0].update(torque="10"))
write("file_number.json", lambda d: d["examples"][0].update(file=5))
PY

# expect RC WHAT COMMAND...: exit RC, the message contains WHAT, no library text, within 60 s.
expect() {
  local want=$1 what=$2
  shift 2
  local out rc
  out=$(timeout 60 "$@" 2>&1 < /dev/null)
  rc=$?
  checked=$((checked + 1))
  local name="${*:2}"
  [ "$rc" = "$want" ] || { fail "$name: exit $rc, expected $want"; echo "$out" | tail -3 >&2; return; }
  [ -z "$what" ] || grep -qF -- "$what" <<< "$out" || { fail "$name: the message lacks '$what'"; echo "$out" | tail -3 >&2; }
  if grep -qE 'json\.exception|std::bad_alloc|filesystem error|what\(\)|[0-9]{40}' <<< "$out"; then
    fail "$name: library text or an unreadable number in: $out"
  fi
}

fit=("$bin" -q fit --formulation lbs-relative)
eval=("$bin" -q eval --formulation lbs-relative)

# Unreadable input: exit 2 naming it, in every command that reads one.
for p in nope.glb fifo.glb folder.glb; do
  expect 2 "$p" "$bin" inspect "$p"
  expect 2 "$p" "$bin" lint "$p"
  expect 2 "$p" "$bin" bench "$p"
  expect 2 "$p" "$bin" -q pose "$p" --pose "$pose" --torque 1 -o out.glb
  expect 2 "$p" "$bin" -q pose model.glb --pose "$p" --torque 1 -o out.glb
  expect 2 "$p" "$bin" -q synth --from "$p" -o "synth_$p"
  expect 2 "$p" "$bin" -q reattach "$p" --model model.glb -o out.glb
  expect 2 "$p" "$bin" -q reattach model.glb --model "$p" -o out.glb
  [ "$have_preview" = 0 ] || expect 2 "$p" "$bin" preview "$p" -o out.png
done
for p in nope.json fifo.json folder.json; do
  expect 2 "$p" "${fit[@]}" "$p" -o out.glb
  expect 2 "$p" "${eval[@]}" "$p"
  expect 2 "$p" "${eval[@]}" arm/manifest.json --heldout "$p"
done
# A manifest naming a file that cannot be read: the message names that file.
for p in missing_rig.json:nope.glb missing_example.json:nope.glb fifo_example.json:fifo.glb; do
  expect 2 "${p#*:}" "${fit[@]}" "${p%%:*}" -o out.glb
  expect 2 "${p#*:}" "${eval[@]}" "${p%%:*}"
done
for p in nope.csv fifo.csv folder.csv; do expect 2 "$p" "$bin" stats "$p"; done

# Read and wrong: exit 1 naming the file.
expect 1 garbage.glb "$bin" inspect garbage.glb
expect 1 garbage.glb "$bin" lint garbage.glb
expect 1 garbage.glb "$bin" bench garbage.glb
expect 1 garbage.glb "$bin" -q pose garbage.glb --pose "$pose" --torque 1 -o out.glb
expect 1 garbage.glb "$bin" -q pose model.glb --pose garbage.glb --torque 1 -o out.glb
expect 1 garbage.glb "$bin" -q synth --from garbage.glb -o synth_garbage
expect 1 garbage.glb "$bin" -q reattach garbage.glb --model model.glb -o out.glb
expect 1 garbage.glb "$bin" -q reattach model.glb --model garbage.glb -o out.glb
# A rig without the extension where the fitted model belongs.
expect 1 rig.glb "$bin" -q reattach model.glb --model arm/rig.glb -o out.glb
[ "$have_preview" = 0 ] || expect 1 garbage.glb "$bin" preview garbage.glb -o out.png
# A glTF or a CSV where the manifest belongs, too.
for p in garbage.json torque_1e400.json torque_string.json file_number.json deep.json model.glb errors.csv; do
  expect 1 "$p" "${fit[@]}" "$p" -o out.glb
  expect 1 "$p" "${eval[@]}" "$p"
done
expect 1 garbage.json "${eval[@]}" arm/manifest.json --heldout garbage.json
for p in garbage.csv nan_value.csv value_1e400.csv header_only.csv empty.csv nul.csv long_line.csv model.glb; do
  expect 1 "$p" "$bin" stats "$p"
done

# Options checked before any work, naming the option.
for v in nan inf -inf 1e400 "" abc; do
  expect 2 --torque "$bin" -q pose model.glb --pose "$pose" --torque "$v" -o out.glb
  expect 2 --alpha "${eval[@]}" arm/manifest.json --alpha "$v"
  expect 2 --alpha "$bin" stats errors.csv --alpha "$v"
  expect 2 --ridge "${fit[@]}" arm/manifest.json --ridge "$v" -o out.glb
  expect 2 --anchor-threshold "${fit[@]}" arm/manifest.json --anchor-threshold "$v" -o out.glb
  expect 2 --max-angle "$bin" -q synth --from arm/rig.glb --max-angle "$v" -o synth_angle
  expect 2 --tolerance "$bin" -q reattach model.glb --model model.glb --tolerance "$v" -o out.glb
  [ "$have_preview" = 0 ] || expect 2 --tint-scale "$bin" preview model.glb --tint-scale "$v" -o out.png
done
for o in out.obj "" . no_such_folder/out.glb out; do
  expect 2 --output "${fit[@]}" arm/manifest.json -o "$o"
  expect 2 --output "$bin" -q pose model.glb --pose "$pose" --torque 1 -o "$o"
  expect 2 --output "$bin" -q reattach model.glb --model model.glb -o "$o"
done
# reattach never writes over an input.
expect 2 "model.glb" "$bin" -q reattach model.glb --model model.glb -o model.glb
expect 2 "must end in .glb or .gltf" "${fit[@]}" arm/manifest.json -o out.obj
expect 2 --output "$bin" lint model.glb -o ""
expect 2 --csv "${eval[@]}" arm/manifest.json --csv ""
expect 2 --output "$bin" -q synth arm -o ""
touch a_file
expect 2 "a_file" "${eval[@]}" arm/manifest.json --report a_file
[ ! -e out.glb ] && [ ! -e out.obj ] || fail "a refused command wrote an output"
# -o x.obj is refused before the fit, not after it.
start=$(date +%s.%N)
"${fit[@]}" arm/manifest.json -o out.obj 2> /dev/null
python3 -c "import sys; sys.exit(0 if float('$(date +%s.%N)') - $start < 0.5 else 1)" || fail "fit -o out.obj ran before refusing"

# A full standard output: exit 2 saying so (a private full device as root, see output_safety.sh).
full_device=/dev/full
if mknod full c 1 7 2> /dev/null; then full_device="$scratch/full"; fi
full() {
  local name=$1
  shift
  local out rc
  out=$("$@" 2>&1 > "$full_device")
  rc=$?
  [ "$rc" = 2 ] && grep -qF "standard output" <<< "$out" || fail "$name > /dev/full: exit $rc: $out"
}
full inspect "$bin" inspect model.glb
full "inspect --format json" "$bin" inspect model.glb --format json
full lint "$bin" lint model.glb
full "lint --format json" "$bin" lint model.glb --format json
full bench "$bin" bench model.glb --frames 2 --repetitions 1
full eval "${eval[@]}" arm/manifest.json
full stats "$bin" stats errors.csv

# Numbers in messages stay readable.
out=$("$bin" -q pose model.glb --pose "$pose" --torque 1e300 -o big.glb 2>&1)
grep -qF "1e+300" <<< "$out" || fail "pose --torque 1e300: the warning does not print 1e+300: $out"

[ "$status" = 0 ] && echo "exit codes: ok, $checked runs"
exit "$status"
