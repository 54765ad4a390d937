"""Independent cross-check of `torqueskin eval --paired` against scipy and statsmodels.

Usage: paired_crosscheck.py TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR

Runs eval on samples/leg under extrapolate-angle=2 (10 examples measured, so the CSV stays small)
with --paired --csv, for both ANOVA units, and recomputes from the CSV: per glTF vertex (unit vertex:
averaged over the examples) or per (example, vertex) pair, each cell minus the best cell, with
scipy.stats.ttest_rel (t, two-sided p, df), and the Holm adjustment of the JSON's raw p-values with
statsmodels.stats.multitest.multipletests. Exits 1 on any mismatch.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd
from scipy import stats
from statsmodels.stats.multitest import multipletests

REL = 1e-9
failures = []


def close(got, want, what, floor=0.0):
    if not (abs(got - want) <= REL * abs(want) + floor):
        failures.append(f"{what}: torqueskin {got!r}, reference {want!r}")


def main():
    binary, src, scratch = sys.argv[1:4]
    manifest = os.path.join(src, "samples", "leg", "manifest.json")
    for unit in ("vertex", "vertex-example"):
        csv = os.path.join(scratch, f"paired_{unit}.csv")
        out = subprocess.run(
            [binary, "-q", "eval", manifest, "--protocol", "extrapolate-angle=2", "--unit", unit, "--paired", "--csv", csv,
             "--format", "json"], capture_output=True, text=True)
        if out.returncode != 0:
            print(out.stderr)
            return 1
        report = json.loads(out.stdout)["paired"]
        df = pd.read_csv(csv)
        if unit == "vertex":
            df = df.groupby(["fr_degree", "fs_degree", "vertex"], as_index=False)["sq_error"].mean()
            key = ["vertex"]
        else:
            key = ["example", "vertex"]
        cells = {k: g.sort_values(key)["sq_error"].to_numpy() for k, g in df.groupby(["fr_degree", "fs_degree"])}
        means = {k: v.mean() for k, v in cells.items()}
        best = min(means, key=means.get)
        ref = report["reference"]
        if (ref["fr_degree"], ref["fs_degree"]) != best:
            failures.append(f"{unit}: best cell {best}, torqueskin says {ref}")
            continue
        rows = [r for r in report["comparisons"] if "fr_degree" in r]
        if len(rows) != 8:
            failures.append(f"{unit}: {len(rows)} cell comparisons, expected 8")
        for r in rows:
            k = (r["fr_degree"], r["fs_degree"])
            a, b = cells[k], cells[best]
            want = stats.ttest_rel(a, b)
            what = f"{unit} f_r {k[0]}, f_s {k[1]} vs best"
            if r["n"] != len(a):
                failures.append(f"{what}: n {r['n']}, expected {len(a)}")
            close(r["mean_diff"], float(np.mean(a - b)), what + " mean_diff", 1e-30)
            close(r["t"], float(want.statistic), what + " t")
            close(r["df"], float(len(a) - 1), what + " df")
            close(r["p"], float(want.pvalue), what + " p", 1e-300)
        p = [r["p"] for r in report["comparisons"]]
        holm = multipletests(p, method="holm")[1]
        for r, h in zip(report["comparisons"], holm):
            close(r["p_holm"], float(h), f"{unit} {r['method']} p_holm", 1e-300)
        print(f"{unit}: {len(rows)} paired cell tests and {len(p)} Holm p-values agree with scipy / statsmodels")
    for f in failures:
        print("MISMATCH:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
