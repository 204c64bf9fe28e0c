#!/usr/bin/python3
"""Checks that a fresh run is at or below every optimum the project has published.

    scripts/check_best_known.py --doc docs/results.md --db results/thesis.db [--db ...]

For each study table of the document (a heading naming `studies/....toml`,
as check_results_doc.py reads them), every version of the document in the
git history is read, and each case's lowest J any version printed is the
best known J of that case (issue 13: "at or below the lowest J any earlier
version of the program found"). The fresh run's J of the case, from the
databases, must not exceed it by more than half a unit in its last printed
digit. Only cases of the same NLP compare: use it on fixed meshes (an
adaptive mesh is chosen by the code, so a version that refines differently
solves another NLP). Prints each case above its best known J with the commit
that printed it; exit status 1 if there is one, 2 if no case was checked.
The document's studies that are in none of the databases are named and
skipped (pass only the fixed-mesh runs). Without git history (not a
checkout) it says so and checks nothing (exit 0).
"""
import argparse
import os
import sqlite3
import subprocess
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tables  # noqa: E402
from check_results_doc import parse_tables  # noqa: E402


def case_costs(text):
    """{(study file, case key): printed J} of the document's study tables;
    the key is the cells before the J column (the swept parameters)."""
    out, seen = {}, set()
    for study_file, kind, header, rows, heading in parse_tables(text):
        # A heading's first table is its study's (those after it are read
        # by people: comparisons, histories).
        if heading in seen:
            continue
        seen.add(heading)
        if kind != "study" or "J" not in header:
            continue
        j = header.index("J")
        for r in rows:
            out[(study_file, " ".join(r[:j]))] = r[j]
    return out


def number(s):
    try:
        return float(s)
    except ValueError:  # "—", "(not converged)"
        return None


def half_unit(printed):
    """Half a unit in the last printed digit of `printed` (e.g. 0.0138711)."""
    mantissa, _, exponent = printed.lower().partition("e")
    digits = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (int(exponent or 0) - digits)


def history(root, doc):
    """[(commit, text)] of every committed version of `doc`, newest first;
    None without git history."""
    rel = os.path.relpath(os.path.abspath(doc), root)
    log = subprocess.run(["git", "-C", root, "log", "--format=%h", "--", rel],
                         capture_output=True, text=True)
    if log.returncode != 0 or not log.stdout.split():
        return None
    return [(c, subprocess.run(["git", "-C", root, "show", f"{c}:{rel}"], check=True,
                               capture_output=True, text=True).stdout)
            for c in log.stdout.split()]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", required=True)
    ap.add_argument("--db", action="append", required=True)
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    args = ap.parse_args()
    versions = history(args.root, args.doc)
    if versions is None:
        print(f"{args.doc}: no git history under {args.root}: best known optima not checked")
        return
    best = {}  # (study file, case) -> (J, printed, commit)
    for commit, text in versions:
        for key, printed in case_costs(text).items():
            v = number(printed)
            if v is not None and (key not in best or v < best[key][0]):
                best[key] = (v, printed, commit)
    dbs = []
    for path in args.db:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        db.row_factory = sqlite3.Row
        dbs.append(db)
    with open(args.doc, encoding="utf-8") as f:
        studies = sorted({study_file for study_file, _ in case_costs(f.read())})
    above, missing, checked = [], [], 0
    for study_file in studies:
        with open(os.path.join(args.root, study_file), "rb") as f:
            name = tomllib.load(f)["study"]["name"]
        fresh = next((t for t in (tables.study_table(db, name) for db in dbs) if t), "")
        if not fresh:
            missing.append(name)
            continue
        for (sf, case), printed in case_costs(f"# `{study_file}`\n" + fresh).items():
            known = best.get((sf, case))
            if known is None:
                continue  # a case no version printed
            checked += 1
            v = number(printed)
            if v is None or v > known[0] + half_unit(known[1]):
                above.append(f"{name}: {case}: J {printed} in this run, {known[1]} printed at {known[2]}")
    for line in above:
        print(line)
    print(f"{args.doc}: {len(versions)} versions, {checked} cases checked, {len(above)} above"
          " their best known J"
          + (f"; not checked (not in these databases): {', '.join(missing)}" if missing else ""))
    sys.exit(1 if above else 2 if checked == 0 else 0)


if __name__ == "__main__":
    main()
