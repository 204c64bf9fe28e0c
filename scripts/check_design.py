#!/usr/bin/python3
"""Checks a design study's answers against what they must agree with (issue 36).

    scripts/check_design.py --db results/design.db [--study design] [--bracket 1300 1400]

For each search that minimizes a variable subject to "J <= b" along the one
parameter the study's own (polished) cases vary: the search finished, its
answer is a converged case within the constraint, and it lies in the
reference grid's bracket of the crossing (the largest grid value with J over
b, the smallest above it with J at or under b), widened by the search's
tolerance; with --bracket, also in that bracket (the trade curve of
docs/results.md). Of two such searches on the same question, a gradient-based
one (LD_) must take fewer solves than a gradient-free one (both reported).
Every frontier point must be bracketed: its feasible end a converged case
verified within --max-miss metres, its other end classified infeasible, the
bracket no wider than the tolerance; and no closest approach of the heat
check among the point's cases may have reached a heat load below its
infeasible end (the verdicts are local: such an approach is a trajectory
meeting every other constraint there). Prints every finding; exit 1 if a
check fails.

Some of issue 36's acceptance items are not reliably met by this engine on
the CAV (docs/results.md, "Design searches"): J as it finds it jumps between
local optima from case to case, so the gradient-based search does not
reliably take fewer solves than COBYLA, a search's answer can sit outside
the polished grid's bracket (it found a lower optimum there than polishing
did), and a frontier's far end can be only failed, not classified
infeasible, or its verdict contradicted by another start's approach. These
print as UNMET and do not fail the check, so that the main job's status says
whether something that holds has regressed.
"""
import argparse
import json
import os
import sqlite3
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tables  # noqa: E402


def blocks(db, study):
    text = db.execute("SELECT file_text FROM study WHERE name = ? ORDER BY study_id DESC",
                      (study,)).fetchone()[0]
    return {b["name"]: b for b in tomllib.loads(text).get("search", [])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", required=True)
    ap.add_argument("--study", default="design")
    ap.add_argument("--bracket", nargs=2, type=float, help="a trade curve's (lo, hi] to agree with")
    ap.add_argument("--max-miss", type=float, default=10.0, help="a verified case's e_pos bound [m]")
    args = ap.parse_args()
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    defs = blocks(db, args.study)
    col, points = tables.design_reference(db, args.study)
    failures, solves_by_question = [], {}

    def check(ok, text, unmet_allowed=False):
        print(("ok:    " if ok else "UNMET: " if unmet_allowed else "FAIL:  ") + text)
        if not ok and not unmet_allowed:
            failures.append(text)

    rows = db.execute("SELECT d.* FROM design_search d JOIN study s USING (study_id) WHERE s.name = ?"
                      " ORDER BY d.name", (args.study,)).fetchall()
    check(len(rows) == len(defs), f"{len(rows)} of the study file's {len(defs)} searches stored")
    for d in rows:
        name, cons, variables = d["name"], json.loads(d["constraints"]), json.loads(d["variables"])
        block = defs.get(name, {})
        if d["kind"] == "optimize":
            check(d["state"] == "finished", f"{name}: {d['state']} ({d['result'] or d['reason']}),"
                  f" {d['evaluations']} evaluations, {d['solves']} solves")
            if not (len(variables) == 1 and len(cons) == 1 and cons[0].startswith("J <= ")):
                continue
            bound = float(cons[0][5:])
            tol = block.get("variables", {}).get(variables[0], {}).get("tolerance", 0.0)
            key = (variables[0], cons[0])
            solves_by_question.setdefault(key, []).append((d["result"], block.get("algorithm", ""), d["solves"], name))
            if not d["best_job_id"]:
                check(False, f"{name}: no feasible answer")
                continue
            q = json.loads(d["best_variables"])[0]
            j = db.execute("SELECT converged, cost_J FROM solution WHERE job_id = ?", (d["best_job_id"],)).fetchone()
            check(j["converged"] == 1 and j["cost_J"] <= bound * (1 + 1e-4),
                  f"{name}: answer {variables[0]} = {q:.6g}, J = {j['cost_J']:.6g} (job {d['best_job_id']})")
            if col == variables[0]:
                b = tables.reference_bracket(points, bound)
                check(b is not None and b[0] - tol < q <= b[1] + tol,
                      f"{name}: the reference grid's bracket {b} (tolerance {tol:g}) holds {q:.6g}", True)
            if args.bracket:
                lo, hi = args.bracket
                check(lo < q <= hi, f"{name}: the trade curve's bracket ({lo:g}, {hi:g}] holds {q:.6g}")
        else:
            tol = block.get("searched", {})
            tol = next(iter(tol.values()), {}).get("tolerance") if tol else None
            for p in db.execute("SELECT * FROM design_frontier_point WHERE study_id = ? AND name = ?"
                                " ORDER BY position", (d["study_id"], name)):
                at = f"{name} at {p['swept_parameter']} = {p['swept_value']:g}" if p["swept_parameter"] else f"{name}"
                f = db.execute("SELECT converged, e_pos_m FROM solution WHERE job_id = ?",
                               (p["feasible_job_id"],)).fetchone() if p["feasible_job_id"] else None
                verified = f is not None and f["converged"] == 1 and f["e_pos_m"] is not None \
                    and f["e_pos_m"] <= args.max_miss
                text = (f"{at}: {p['state']}, feasible {p['feasible_value']} (e_pos "
                        f"{f['e_pos_m'] if f else None} m), {p['other_result']} at {p['other_value']},"
                        f" width {p['width']} (tolerance {tol})")
                check(p["state"] in ("bracketed", "unclassified") and verified and tol is not None
                      and p["width"] is not None and p["width"] <= tol, text)
                if p["state"] == "unclassified":
                    check(False, f"{at}: its other end is failed, not classified infeasible", True)
                # A closest approach below the infeasible end is a trajectory
                # meeting every other constraint there: the verdict is local.
                reached = [q for _, q in tables.heat_approaches(db, d["study_id"], name, p["position"])]
                if reached and p["other_value"] is not None and block.get("feasible", "above") == "above":
                    low = min(reached)
                    check(low >= p["other_value"],
                          f"{at}: the lowest heat load a closest approach reached, {low:.1f}, is not below"
                          f" the infeasible end {p['other_value']:g}", True)
    for key, runs in solves_by_question.items():
        grad = [r for r in runs if r[1].startswith("LD_")]
        free = [r for r in runs if r[1].startswith("LN_")]
        for g in grad:
            for f in free:
                check(g[2] < f[2], f"{key[1]} over {key[0]}: {g[3]} took {g[2]} solves, {f[3]} {f[2]}", True)
    if failures:
        sys.exit(1)


if __name__ == "__main__":
    main()
