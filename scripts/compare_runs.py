#!/usr/bin/env python3
"""Compare the chosen optima of two runs of one study, case by case.

Issue 13 asks that the same study file give the same optima (J within 1e-6
relative) on another machine. One machine can stand in for another by making
OpenBLAS use other kernels (scripts/machine_check.sh); this script says
which cases then moved:

    scripts/compare_runs.py --db a.db --db b.db [--rel 1e-6]

Cases are matched by case hash. Prints every case, the two J and tf, the
relative difference, and "moved" where it exceeds --rel; exits 1 if any case
moved or is missing from either run, 0 otherwise.
"""
import argparse
import sqlite3
import sys


def optima(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT j.case_hash, j.label, s.cost_J, s.tf_s, s.converged"
        " FROM job j JOIN solution s USING (job_id) ORDER BY j.job_id").fetchall()
    return {h: (label, J, tf, conv) for h, label, J, tf, conv in rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", action="append", required=True, help="two results databases")
    ap.add_argument("--rel", type=float, default=1e-6, help="largest relative J difference")
    args = ap.parse_args()
    if len(args.db) != 2:
        ap.error("give --db twice")
    a, b = (optima(p) for p in args.db)
    moved = 0
    print(f"{'case':<56} {'J (1)':>12} {'J (2)':>12} {'rel':>9} {'tf_s (1)':>9} {'tf_s (2)':>9}")
    for h, (label, ja, tfa, ca) in a.items():
        if h not in b:
            print(f"{label:<56} {ja:12.6g} {'missing':>12}")
            moved += 1
            continue
        _, jb, tfb, cb = b[h]
        rel = abs(jb - ja) / abs(ja) if ja else abs(jb)
        bad = rel > args.rel or not (ca and cb)
        moved += bad
        print(f"{label:<56} {ja:12.6g} {jb:12.6g} {rel:9.1e} {tfa:9.1f} {tfb:9.1f}"
              + ("  moved" if bad else ""))
    for h, (label, jb, _, _) in b.items():
        if h not in a:
            print(f"{label:<56} {'missing':>12} {jb:12.6g}")
            moved += 1
    print(f"{moved} of {len(set(a) | set(b))} cases differ by more than {args.rel:g} (or are missing)")
    return 1 if moved else 0


if __name__ == "__main__":
    sys.exit(main())
