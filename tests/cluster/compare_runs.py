#!/usr/bin/env python3
"""Compares two results databases of one study case by case (issue 14):
the same cases, all converged, the same J (to a relative tolerance), the same
seed of each solution, the same polishing verdict, and the same starts made
(round, start, seed case, and the seed's start) -- matched by case hash, since
job ids and attempt numbers may differ between a local and a sharded run.
Exit 0 when they agree; otherwise prints each difference and exits 1.

    compare_runs.py A.db B.db [--rtol 1e-9]
"""
import argparse
import sqlite3
import sys


def load(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    hash_of = dict(db.execute("SELECT job_id, case_hash FROM job"))
    cases = {}
    for job, h, check, seed in db.execute("SELECT job_id, case_hash, optimum_check, seed_job_id FROM job"):
        cases[h] = {"check": check, "seed": hash_of.get(seed), "starts": [], "J": None, "converged": None}
    for job, conv, J in db.execute("SELECT job_id, converged, cost_J FROM solution"):
        cases[hash_of[job]].update(J=J, converged=conv)
    start_of = {}
    for job, n, rnd, start in db.execute("SELECT job_id, attempt, round, start FROM attempt"):
        start_of[(job, n)] = (rnd, start)
    for job, rnd, start, seed, seed_att, outcome, J in db.execute(
            "SELECT job_id, round, start, seed_job_id, seed_attempt, outcome, cost_J FROM attempt"):
        seed_start = start_of.get((seed, seed_att)) if seed is not None else None
        cases[hash_of[job]]["starts"].append((rnd, start, hash_of.get(seed), seed_start, outcome))
    for c in cases.values():
        c["starts"].sort(key=repr)
    integrity = db.execute("PRAGMA integrity_check").fetchone()[0]
    return cases, integrity


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=1e-9)
    args = ap.parse_args()
    a, ia = load(args.a)
    b, ib = load(args.b)
    bad = []
    for name, ic in ((args.a, ia), (args.b, ib)):
        if ic != "ok":
            bad.append(f"{name}: integrity_check says {ic}")
    if set(a) != set(b):
        bad.append(f"cases differ: {len(set(a) - set(b))} only in A, {len(set(b) - set(a))} only in B")
    for h in sorted(set(a) & set(b)):
        x, y = a[h], b[h]
        if not (x["converged"] and y["converged"]):
            bad.append(f"{h[:12]}: not converged in both (A {x['converged']}, B {y['converged']})")
            continue
        if abs(x["J"] - y["J"]) > args.rtol * abs(x["J"]):
            bad.append(f"{h[:12]}: J {x['J']!r} against {y['J']!r}")
        for key in ("seed", "check"):
            if x[key] != y[key]:
                bad.append(f"{h[:12]}: {key} {x[key]} against {y[key]}")
        if x["starts"] != y["starts"]:
            bad.append(f"{h[:12]}: starts differ:\n    A {x['starts']}\n    B {y['starts']}")
    for line in bad:
        print(line)
    print(f"{len(a)} cases compared, {len(bad)} difference(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
