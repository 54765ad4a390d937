#!/usr/bin/env bash
# The generalisation table of docs/eval.md ("Generalisation"): on each sample, MSE / LBS of the torque
# model (default options: --formulation auto, f_r = f_s = 2), pose-space correctives, the torque-blind
# predictor, and LBS's own MSE, under extrapolate-angle=1 and =2, leave-one-angle-out, the held-out
# set and the parent-joint held-out sets (+30 and +60 deg). Prints Markdown rows; rerun after a change
# of the fit and paste them over the table.
# Usage: tools/dev/eval_generalisation.sh [TORQUESKIN] [SAMPLE...]   (default: build/bin/torqueskin; arm leg makehuman_arm)
set -euo pipefail
tsk="${1:-build/bin/torqueskin}"
shift || true
samples=("$@")
[ ${#samples[@]} -gt 0 ] || samples=(arm leg makehuman_arm)
echo "| sample | protocol | torque model | pose-space correctives | torque-blind | LBS MSE |"
echo "|---|---|---|---|---|---|"
for s in "${samples[@]}"; do
  d="samples/$s"
  for p in "--protocol extrapolate-angle=1" "--protocol extrapolate-angle=2" "--protocol leave-one-angle-out" \
    "--heldout $d/heldout.json" "--heldout $d/heldout_parent_30.json" "--heldout $d/heldout_parent_60.json"; do
    # shellcheck disable=SC2086  # $p is two words on purpose
    "$tsk" -q eval "$d/manifest.json" $p --format json | python3 -c '
import json, sys
j = json.load(sys.stdin)
r = {m["method"]: m for m in j["methods"]}
cells = [r["f_r deg 2, f_s deg 2"], r["pose-space corrective"], r["torque-blind"]]
name = sys.argv[2].split()[-1].split("/")[-1]
print("| %s | %s | %s | %.3e |" % (sys.argv[1], name, " | ".join("%.4f" % c["ratio_to_lbs"] for c in cells), r["LBS"]["mse"]))
' "$s" "$p"
  done
done
