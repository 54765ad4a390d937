"""Independent cross-check of `torqueskin stats` against statsmodels and scipy.

Usage: stats_crosscheck.py TORQUESKIN_BINARY SCRATCH_DIR

For balanced and unbalanced random designs (fixed seed) it compares the JSON report with
statsmodels' Type III ANOVA (ols with sum-to-zero coding, anova_lm(typ=3)): SS, df, MS, F, p; the
per-cell and marginal n/mean/sd with pandas; and the Scheffe pairwise p-values with scipy's F
distribution on the observed marginal means and the residual mean square. Then it checks the CLI's
text report on the paper's leg table (Fig. 6) and its errors / exit codes. Exits 1 on any mismatch.
"""
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf
from scipy import stats
from statsmodels.stats.anova import anova_lm

REL = 1e-6
failures = []
checked = [0]


def check(ok, what):
    checked[0] += 1
    if not ok:
        failures.append(what)
        print("MISMATCH:", what)


def close(got, want, what, scale=0.0):
    """Relative agreement to REL; `scale` adds an absolute floor for quantities near zero."""
    ok = got is not None and abs(got - want) <= REL * abs(want) + 1e-12 * scale
    check(ok, f"{what}: torqueskin {got!r}, reference {want!r}")


def run(binary, args):
    return subprocess.run([binary, "stats", *args], capture_output=True, text=True)


def write_csv(path, df):
    df.to_csv(path, index=False, float_format="%.17g")


def natural(levels):
    try:
        return sorted(levels, key=lambda s: (float(s), s))
    except ValueError:
        return sorted(levels)


def crosscheck(binary, scratch, name, df, a, b, y, alpha=0.05, extra_args=()):
    path = os.path.join(scratch, name + ".csv")
    write_csv(path, df)
    res = run(binary, [path, "--format", "json", "--alpha", repr(alpha), *extra_args])
    check(res.returncode == 0, f"{name}: exit {res.returncode}: {res.stderr.strip()}")
    if res.returncode != 0:
        return
    rep = json.loads(res.stdout)
    d = df.copy()
    d[a] = d[a].astype(str)
    d[b] = d[b].astype(str)
    data = pd.DataFrame({"A": d[a], "B": d[b], "y": d[y].astype(float)})

    check(rep["ss_type"] == "III", f"{name}: ss_type")
    check(rep["levels"][a] == natural(data["A"].unique().tolist()), f"{name}: levels of {a} in natural order")
    check(rep["levels"][b] == natural(data["B"].unique().tolist()), f"{name}: levels of {b} in natural order")

    # Cells and marginals against pandas.
    groups = data.groupby(["A", "B"])["y"]
    for cell in rep["cells"]:
        g = groups.get_group((cell["a"], cell["b"]))
        check(cell["n"] == len(g), f"{name}: n of cell {cell['a']},{cell['b']}")
        close(cell["mean"], g.mean(), f"{name}: mean of cell {cell['a']},{cell['b']}")
        if len(g) > 1:
            close(cell["sd"], g.std(ddof=1), f"{name}: sd of cell {cell['a']},{cell['b']}")
        else:
            check(cell["sd"] is None, f"{name}: sd of a single-sample cell is null")
    for factor, col in ((a, "A"), (b, "B")):
        m = data.groupby(col)["y"]
        for entry in rep["marginal"][factor]:
            g = m.get_group(entry["level"])
            check(entry["n"] == len(g), f"{name}: marginal n of {factor}={entry['level']}")
            close(entry["mean"], g.mean(), f"{name}: marginal mean of {factor}={entry['level']}")
            close(entry["sd"], g.std(ddof=1), f"{name}: marginal sd of {factor}={entry['level']}")
    close(rep["total"]["mean"], data["y"].mean(), f"{name}: grand mean")

    # Type III ANOVA with sum-to-zero coding.
    model = smf.ols("y ~ C(A, Sum) * C(B, Sum)", data=data).fit()
    table = anova_lm(model, typ=3)
    total_ss = float(((data["y"] - data["y"].mean()) ** 2).sum())
    rows = {a: "C(A, Sum)", b: "C(B, Sum)", f"{a}:{b}": "C(A, Sum):C(B, Sum)", "residual": "Residual"}
    got = {e["effect"]: e for e in rep["anova"]}
    check(list(got) == [a, b, f"{a}:{b}", "residual"], f"{name}: anova effects {list(got)}")
    for effect, row in rows.items():
        e, r = got[effect], table.loc[row]
        close(e["ss"], r["sum_sq"], f"{name}: SS {effect}", total_ss)
        check(e["df"] == int(round(r["df"])), f"{name}: df {effect}: {e['df']} vs {r['df']}")
        close(e["ms"], r["sum_sq"] / r["df"], f"{name}: MS {effect}", total_ss)
        if effect == "residual":
            check(e["F"] is None and e["p"] is None, f"{name}: residual F and p are null")
        else:
            close(e["F"], r["F"], f"{name}: F {effect}")
            close(e["p"], r["PR(>F)"], f"{name}: p {effect}")
    if rep["balanced"]:
        # With equal n, Types I, II and III agree.
        for typ in (1, 2):
            other = anova_lm(smf.ols("y ~ C(A) * C(B)", data=data).fit(), typ=typ)
            for effect, row in ((a, "C(A)"), (b, "C(B)"), (f"{a}:{b}", "C(A):C(B)")):
                close(got[effect]["ss"], other.loc[row, "sum_sq"], f"{name}: Type {typ} SS {effect}", total_ss)

    # Scheffe on the observed marginal means with MS_residual.
    ms_res = table.loc["Residual", "sum_sq"] / table.loc["Residual", "df"]
    df_res = table.loc["Residual", "df"]
    for factor, col, row in ((a, "A", "C(A, Sum)"), (b, "B", "C(B, Sum)")):
        post = rep["posthoc"][factor]
        check(post["method"] == "scheffe", f"{name}: posthoc method")
        significant = table.loc[row, "PR(>F)"] < alpha
        check(post["effect_significant"] == significant, f"{name}: posthoc {factor} effect_significant")
        if not significant:
            check(post["comparisons"] == [], f"{name}: no comparisons for the non-significant {factor}")
            continue
        levels = rep["levels"][factor]
        k = len(levels)
        m = data.groupby(col)["y"]
        check(len(post["comparisons"]) == k * (k - 1) // 2, f"{name}: number of {factor} comparisons")
        for c in post["comparisons"]:
            gi, gj = m.get_group(c["a"]), m.get_group(c["b"])
            diff = gi.mean() - gj.mean()
            f = diff * diff / ((k - 1) * ms_res * (1 / len(gi) + 1 / len(gj)))
            p = stats.f.sf(f, k - 1, df_res)
            close(c["mean_diff"], diff, f"{name}: {factor} {c['a']}-{c['b']} mean_diff", abs(gi.mean()) + 1)
            close(c["p"], p, f"{name}: {factor} {c['a']}-{c['b']} Scheffe p")
            check(c["significant"] == (p < alpha), f"{name}: {factor} {c['a']}-{c['b']} significant")
    tested = [f for f in (a, b) if rep["posthoc"][f]["effect_significant"]]
    print(f"{name}: compared (N={len(data)}, balanced={rep['balanced']}, Scheffe run for {tested})")


def random_design(rng, a_levels, b_levels, n_of, effect_a=0.0, effect_b=0.0, effect_ab=0.0, offset=0.0):
    rows = []
    for i, la in enumerate(a_levels):
        for j, lb in enumerate(b_levels):
            n = n_of(i, j)
            mu = offset + effect_a * i + effect_b * (j % 2) + effect_ab * ((i + j) % 2)
            for v in mu + rng.standard_normal(n):
                rows.append((la, lb, float(v)))
    return rows


def leg_table_csv(rng, path):
    """Samples whose cells have exactly the means and SDs printed in the paper's Fig. 6 (n=3369)."""
    mean = [[0.00483203, 0.00478021, 0.00481102], [0.00453176, 0.0044848, 0.00450976],
            [0.00490894, 0.00485697, 0.00488836]]
    sd = [[0.003402375, 0.003405308, 0.003389172], [0.003535153, 0.00353487, 0.003524109],
          [0.003367239, 0.003370255, 0.003354456]]
    names = ["linear", "quadratic", "cubic"]
    rows = []
    for fs in range(3):
        for fr in range(3):
            z = rng.standard_normal(3369)
            z = (z - z.mean()) / z.std(ddof=1)
            rows += [(names[fr], names[fs], float(v)) for v in mean[fs][fr] + sd[fs][fr] * z]
    write_csv(path, pd.DataFrame(rows, columns=["f_r", "f_s", "error"]))


def cli_checks(binary, scratch, rng):
    leg = os.path.join(scratch, "leg.csv")
    leg_table_csv(rng, leg)
    res = run(binary, [leg])
    check(res.returncode == 0, f"leg table: exit {res.returncode}: {res.stderr.strip()}")
    for line in ("Main effect for f_r: F(2,30312)=.546, p=.579, ns",
                 "Main effect for f_s: F(2,30312)=33.845, p=.000, ***",
                 "[Scheffe post hoc test: quadratic f_s < linear f_s, cubic f_s]",
                 "Interaction(f_r * f_s) Effect: F(4,30312)=.001, p=1.000, ns"):
        check(line in res.stdout.splitlines(), f"leg table: text report lacks '{line}'")
    check(re.search(r"^linear \(n=3369\)\s.*\s0\.00483203 \(0\.0034023[78]\)", res.stdout, re.M) is not None,
          "leg table: M(sd) row for linear f_s")

    def expect_error(name, content, code, needle, args=()):
        path = os.path.join(scratch, name)
        if content is not None:
            with open(path, "w") as f:
                f.write(content)
        r = run(binary, [path, *args])
        check(r.returncode == code, f"{name}: exit {r.returncode}, expected {code} ({r.stderr.strip()})")
        check(needle in r.stderr, f"{name}: stderr '{r.stderr.strip()}' lacks '{needle}'")
        check(r.stdout == "", f"{name}: no report on stdout after an error")

    expect_error("nonnumeric.csv", "A,B,y\n1,1,0.5\n1,2,abc\n", 1,
                 "nonnumeric.csv: line 3, column 'y': 'abc' is not a finite number")
    expect_error("emptycell.csv", "A,B,y\n1,1,1\n1,1,2\n1,2,3\n2,2,5\n", 1, "no samples have A=2 and B=1")
    expect_error("onelevel.csv", "A,B,y\n1,1,1\n1,1,2\n1,2,3\n1,2,5\n", 1, "factor 'A' has 1 level")
    expect_error("noheader.csv", "1,1,0.5\n1,2,0.7\n", 1, "line 1 looks like data")
    expect_error("unknown.csv", "A,B,y\n1,1,0.5\n", 1, "no column named 'C'", ["--factors", "A,C"])
    expect_error("missing.csv", None, 2, "missing.csv")


def main():
    binary, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    rng = np.random.default_rng(20240615)

    rows = random_design(rng, ["1", "2", "3"], ["1", "2", "3"], lambda i, j: 20, effect_a=0.8)
    crosscheck(binary, scratch, "balanced_3x3", pd.DataFrame(rows, columns=["fr", "fs", "err"]), "fr", "fs", "err")

    rows = random_design(rng, ["1", "2", "3"], ["1", "2", "3"], lambda i, j: 15)
    crosscheck(binary, scratch, "balanced_null", pd.DataFrame(rows, columns=["fr", "fs", "err"]), "fr", "fs", "err")

    sizes = rng.integers(3, 31, size=(3, 4))
    rows = random_design(rng, ["2", "10", "1"], ["a", "b", "c", "d"], lambda i, j: int(sizes[i, j]),
                         effect_a=0.5, effect_b=0.7, effect_ab=0.4, offset=100.0)
    crosscheck(binary, scratch, "unbalanced_3x4", pd.DataFrame(rows, columns=["deg", "shape", "value"]),
               "deg", "shape", "value")

    # Named columns out of order, extra column, singleton cells, a stricter alpha.
    sizes = [[1, 7, 4], [12, 2, 9]]
    rows = random_design(rng, ["lo", "hi"], ["x", "y", "z"], lambda i, j: sizes[i][j], effect_a=1.5, effect_b=1.0)
    df = pd.DataFrame(rows, columns=["g1", "g2", "v"])
    df.insert(0, "id", range(len(df)))
    df = df[["v", "id", "g2", "g1"]]
    crosscheck(binary, scratch, "unbalanced_named", df, "g1", "g2", "v", alpha=0.01,
               extra_args=["--factors", "g1,g2", "--value", "v"])

    sizes = rng.integers(40, 400, size=(4, 3))
    rows = random_design(rng, ["0.5", "1", "1.5", "2"], ["p", "q", "r"], lambda i, j: int(sizes[i, j]),
                         effect_a=0.05, effect_b=0.3)
    crosscheck(binary, scratch, "unbalanced_4x3", pd.DataFrame(rows, columns=["t", "m", "e"]), "t", "m", "e")

    cli_checks(binary, scratch, rng)

    if failures:
        print(f"{len(failures)} mismatch(es)")
        return 1
    print(f"all {checked[0]} cross-checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
