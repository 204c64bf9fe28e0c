#!/usr/bin/env python3
"""The same study run with two linear solvers, case by case, as a Markdown table.

Issue 32 asks for the time and iteration columns of both factorizations. Run
a study twice, once as it is and once with `linear_solver` set in each
`[base]`, then:

    scripts/compare_solvers.py --db ours.db --db mumps.db

Cases are matched by their label without its `linear_solver=` term (the
solver is part of a case's identity, so the case hashes differ). Per case:
the two J and their relative difference, then, over every attempt the study
made for the case (first solves and polishing starts), the Ipopt iterations
and the wall seconds. The last row sums them. Exits 1 if a case is missing
from either run, 0 otherwise.
"""
import argparse
import sqlite3
import sys


def cases(path):
    """{label without the solver: (J, iterations, seconds, solver)} of one run."""
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT j.label, s.cost_J, j.linear_solver,"
        " (SELECT COALESCE(SUM(a.iterations), 0) FROM attempt a WHERE a.job_id = j.job_id),"
        " (SELECT COALESCE(SUM(a.wall_seconds), 0) FROM attempt a WHERE a.job_id = j.job_id)"
        " FROM job j LEFT JOIN solution s USING (job_id) ORDER BY j.job_id").fetchall()
    out = {}
    for label, J, solver, its, secs in rows:
        key = " ".join(t for t in label.split() if not t.startswith("linear_solver="))
        out[key] = (J, its, secs, solver)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", action="append", required=True, help="two results databases")
    args = ap.parse_args()
    if len(args.db) != 2:
        ap.error("give --db twice")
    a, b = (cases(p) for p in args.db)
    sa = next(iter(a.values()))[3] if a else "1"
    sb = next(iter(b.values()))[3] if b else "2"
    print(f"| case | J ({sa}) | J ({sb}) | relative | iterations ({sa}) | iterations ({sb}) "
          f"| seconds ({sa}) | seconds ({sb}) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    fmt = lambda j: "failed" if j is None else f"{j:.9g}"  # a case without a solution
    missing = 0
    total = [0, 0, 0.0, 0.0]
    for key, (ja, ia, ta, _) in a.items():
        if key not in b:
            print(f"| {key} | {fmt(ja)} | missing | | {ia} | | {ta:.1f} | |")
            missing += 1
            continue
        jb, ib, tb, _ = b[key]
        rel = "" if ja is None or jb is None else f"{(ja - jb) / abs(jb):+.1e}"
        print(f"| {key} | {fmt(ja)} | {fmt(jb)} | {rel} | {ia} | {ib} | {ta:.1f} | {tb:.1f} |")
        total = [total[0] + ia, total[1] + ib, total[2] + ta, total[3] + tb]
    for key in b:
        if key not in a:
            print(f"| {key} | missing | {fmt(b[key][0])} | | | {b[key][1]} | | {b[key][2]:.1f} |")
            missing += 1
    print(f"| all cases | | | | {total[0]} | {total[1]} | {total[2]:.1f} | {total[3]:.1f} |")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
