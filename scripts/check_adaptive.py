#!/usr/bin/python3
"""Checks an adaptive sweep against a uniform reference grid (issue 38).

    scripts/check_adaptive.py --cavopt build/cli/cavopt --study studies/adaptive_curves.toml \\
        --db results/adaptive_curves.db --sweep qmax --reference-db results/adaptive_reference.db

With N the sweep's cases, the reference is a uniform grid of 3(N - 1) + 1
cases over the sweep's interval, solved as the sweep's points are (the same
base, the same extra starts; first solves only, or with --polish polished
from neighbours as the sweep's cases are once it has ended): this script
writes its study file beside the reference database and runs it there, once
(a run of a finished study solves nothing). Every third reference case is then a
uniform grid of N cases. Prints, and checks:

* the cubic Hermite interpolant (J, dJ/dp) through the sweep's points
  against every reference case: the largest relative error, which must be
  within the sweep's tolerance, and how the errors fall (median, 90th
  percentile, how many within the tolerance, above and below); the same
  for the uniform N-grid at the reference cases between its points, whose
  largest error must exceed the tolerance (else the sweep bought nothing);
* each watched bound's breakpoints: bracketed to the resolution (PASS) or
  not (UNMET).

Prints UNMET for a check that does not hold; exit status 0 unless the
reference cannot be run or read.
"""
import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tomllib


def hermite(points, x):
    """Cubic Hermite through [(x, J, dJ/dx)] (sorted) at x; None outside or
    across a point without a value."""
    for (xa, fa, da), (xb, fb, db) in zip(points, points[1:]):
        if xa <= x <= xb:
            if None in (fa, fb, da, db):
                return None
            h, t = xb - xa, (x - xa) / (xb - xa)
            return ((1 + 2 * t) * (1 - t) ** 2 * fa + t * (1 - t) ** 2 * h * da
                    + t * t * (3 - 2 * t) * fb + t * t * (t - 1) * h * db)
    return None


def sweep_points(db, name):
    """The sweep's design_search row and its points [(x, J, dJ/dx)], J and
    dJ/dx those of each case's solution (polished after the sweep)."""
    d = db.execute("SELECT * FROM design_search WHERE name = ? AND kind = 'adaptive'"
                   " ORDER BY study_id DESC", (name,)).fetchone()
    if d is None:
        sys.exit(f"no adaptive sweep named {name}")
    pts = []
    param = json.loads(d["variables"])[0]
    for p in db.execute(
            "SELECT p.variables, s.cost_J, s.converged, (SELECT dj_dp FROM solution_sensitivity x"
            " WHERE x.job_id = p.job_id AND x.parameter = ?) AS g FROM design_search_step p"
            " LEFT JOIN solution s ON s.job_id = p.job_id WHERE p.study_id = ? AND p.name = ? ORDER BY p.step",
            (param, d["study_id"], name)):
        pts.append((json.loads(p["variables"])[0], p["cost_J"] if p["converged"] else None, p["g"]))
    return d, pts


def reference_study(study_file, sweep, values, polish):
    """The reference grid's study file text: the sweep's base and starts,
    polished from neighbours as a study's cases are, or (not polish) the
    first solves alone."""
    with open(study_file, "rb") as f:
        s = tomllib.load(f)
    block = next(b for b in s.get("sweep", []) if b.get("kind") == "adaptive" and b.get("name") == sweep)
    (param, _), = block["parameter"].items()
    base = dict(s.get("base", {}))
    base.update(block.get("fixed", {}))

    def value(v):
        return json.dumps(v) if isinstance(v, (str, bool)) else repr(v)
    kind = "polished_reference" if polish else "reference"
    lines = ["[study]", f'name = "{s["study"]["name"]}_{sweep}_{kind}"',
             f'description = "Uniform reference grid of {len(values)} cases for the adaptive sweep {sweep}'
             + (', polished' if polish else ', first solves') + '"']
    if not polish:
        lines.append("polish_passes = 0")
    if block.get("extra_starts"):
        lines.append("extra_starts = " + json.dumps(block["extra_starts"]))
    lines.append("[base]")
    lines += [f"{k} = {value(v)}" for k, v in base.items()]
    lines += ["[[sweep]]", 'kind = "grid"', f"{param} = [" + ", ".join(repr(v) for v in values) + "]"]
    return param, block, "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cavopt", required=True)
    ap.add_argument("--study", required=True, help="the study file holding the sweep")
    ap.add_argument("--db", required=True, help="its results database")
    ap.add_argument("--sweep", required=True)
    ap.add_argument("--reference-db", required=True)
    ap.add_argument("--polish", action="store_true",
                    help="polish the reference grid from neighbours (as the sweep's cases are once it has ended);"
                         " without it the grid is first solves, as the sweep read them")
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.db}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    d, pts = sweep_points(db, a.sweep)
    n = len(pts)
    lo, hi = pts[0][0], pts[-1][0]
    m = 3 * (n - 1) + 1
    values = [lo + (hi - lo) * i / (m - 1) for i in range(m)]
    values[-1] = hi
    param, block, text = reference_study(a.study, a.sweep, values, a.polish)
    if block.get("scale", "linear") != "linear":
        sys.exit("only linear sweeps are compared (a log sweep's grid would be geometric)")
    tol = block.get("tolerance", 0.01)
    study_path = os.path.splitext(a.reference_db)[0] + ".toml"
    with open(study_path, "w") as f:
        f.write(text)
    run = subprocess.run([a.cavopt, "run", study_path, "--db", a.reference_db], capture_output=True, text=True)
    if run.returncode not in (0, 1):
        sys.exit(f"the reference run failed (exit {run.returncode}): {run.stderr[-2000:]}")
    ref = sqlite3.connect(f"file:{a.reference_db}?mode=ro", uri=True)
    ref.row_factory = sqlite3.Row
    grid = {}
    for r in ref.execute(
            f"SELECT j.{param} AS x, s.cost_J, s.converged, (SELECT dj_dp FROM solution_sensitivity x"
            f" WHERE x.job_id = j.job_id AND x.parameter = ?) AS g FROM job j JOIN solution s USING (job_id)",
            (param,)):
        grid[r["x"]] = (r["cost_J"] if r["converged"] else None, r["g"])
    missing = [v for v in values if v not in grid]
    if missing:
        sys.exit(f"{len(missing)} reference case(s) missing from {a.reference_db}")
    unmet = 0

    def report(ok, what):
        nonlocal unmet
        print(("PASS: " if ok else "UNMET: ") + what)
        unmet += not ok

    def errors(points, at):
        """[(value, (H - J) / J)] over the reference values `at` that have a
        value and an interpolant, and how many were skipped."""
        out, skipped = [], 0
        for v in at:
            j = grid[v][0]
            h = hermite(points, v)
            if j is None or h is None:
                skipped += 1
            else:
                out.append((v, (h - j) / abs(j)))
        return out, skipped

    def summary(errs, skipped):
        """The largest relative error and where, and how the errors fall:
        within the tolerance, the interpolant above the reference (the
        reference found a lower optimum there) or below it."""
        e = sorted(abs(r) for _, r in errs)
        v, r = max(errs, key=lambda x: abs(x[1]))
        above = sum(x > tol for _, x in errs)
        below = sum(x < -tol for _, x in errs)
        return abs(r), (f"largest {abs(r):.2%} at {param} = {v:.6g}; median {e[len(e) // 2]:.3%}, 90th"
                        f" percentile {e[int(0.9 * len(e))]:.2%}; {len(e) - above - below} of {len(e)} within"
                        f" {tol:.1%}, {above} with the interpolant above the reference, {below} below"
                        f" (the reference case on a higher optimum); {skipped} skipped")

    e, text = summary(*errors(pts, values))
    report(e <= tol, f"{a.sweep}: the Hermite interpolant through the {n} adaptive cases against the {m}"
                     f" reference cases: {text}")
    uniform = [(v, grid[v][0], grid[v][1]) for v in values[::3]]
    between = [v for i, v in enumerate(values) if i % 3]
    eu, textu = summary(*errors(uniform, between))
    report(eu > tol, f"{a.sweep}: a uniform grid of {len(uniform)} cases (every third reference case) against"
                     f" the other {len(between)}: {textu}; the adaptive cases must beat it")
    res = block.get("resolution", 1e-3 * (hi - lo))
    for bound in block.get("bounds", []):
        bps = db.execute("SELECT * FROM design_breakpoint WHERE study_id = ? AND name = ? AND kind = 'active_set'"
                         " AND (bounds_added LIKE ? OR bounds_removed LIKE ?) ORDER BY position",
                         (d["study_id"], a.sweep, f'%"{bound}"%', f'%"{bound}"%')).fetchall()
        for b in bps:
            report(b["resolved"] and b["width"] <= res * (1 + 1e-9),
                   f"{a.sweep}: {bound} changes in ({b['lo']:.6g}, {b['hi']:.6g}], width {b['width']:.3g}"
                   f" (resolution {res:g})")
        if not bps:
            print(f"note: {a.sweep}: {bound} holds or not over the whole interval (no breakpoint)")
    print(f"{unmet} UNMET")


if __name__ == "__main__":
    main()
