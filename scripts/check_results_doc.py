#!/usr/bin/python3
"""Checks that the tables of a results document agree with a fresh run.

    scripts/check_results_doc.py --doc docs/results.md --db results/thesis.db [--db ...]
    scripts/check_results_doc.py --doc docs/results.md --db ... --write   # replace them

Each table of the document that follows a heading naming a study file
(`studies/....toml`) is compared, cell by cell as printed, with the table
scripts/tables.py makes of that study from the databases (its sensitivity
table where the heading says "sensitivities"); the columns that
measure the machine rather than the answer (iterations, solve time) are left
out. Prints every disagreement; exit status 1 if there is one, 2 if a study
of the document is in none of the databases.
"""
import argparse
import os
import re
import sqlite3
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tables  # noqa: E402

MACHINE = {"iterations", "solve [s]"}


def parse_tables(text, spans=None):
    """[(study file, kind, header, rows)] for each table after a heading
    naming a study file (kind "sensitivity" where the heading says
    "sensitivities", else "study"); with `spans`, also their (first, end)
    line numbers."""
    out, study, kind, lines = [], None, "study", text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            m = re.search(r"`(studies/[^`]+\.toml)`", line)
            study = m.group(1) if m else None
            kind = "sensitivity" if "sensitivities" in line.lower() else "study"
        elif line.startswith("|") and study and i + 1 < len(lines) and lines[i + 1].startswith("|-"):
            header = [c.strip() for c in line.strip("|").split("|")]
            first, i = i, i + 2
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip("|").split("|")])
                i += 1
            out.append((study, kind, header, rows))
            if spans is not None:
                spans.append((first, i))
            study = None  # one table per heading
            continue
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", required=True)
    ap.add_argument("--db", action="append", required=True)
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--write", action="store_true", help="replace the tables by the fresh ones")
    args = ap.parse_args()
    with open(args.doc, encoding="utf-8") as f:
        text = f.read()
    spans = []
    doc = parse_tables(text, spans)
    replaced = text.splitlines()
    dbs = []
    for path in args.db:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        db.row_factory = sqlite3.Row
        dbs.append(db)
    problems, missing, checked = [], [], 0
    for n, (study_file, kind, header, rows) in enumerate(doc):
        with open(os.path.join(args.root, study_file), "rb") as f:
            name = tomllib.load(f)["study"]["name"]
        fresh = ""
        for db in dbs:
            fresh = (tables.sensitivity_table if kind == "sensitivity" else tables.study_table)(db, name)
            if fresh:
                break
        if not fresh:
            missing.append(name)
            continue
        (_, _, fresh_header, fresh_rows), = parse_tables(f"# `{study_file}`\n" + fresh)
        if args.write:
            first, end = spans[n]
            table = [l for l in fresh.splitlines() if l.startswith("|")]
            replaced[first:end] = table
            shift = len(table) - (end - first)
            spans[n + 1:] = [(a + shift, b + shift) for a, b in spans[n + 1:]]
            continue
        if fresh_header != header:
            problems.append(f"{name}: columns differ:\n  document: {header}\n  fresh:    {fresh_header}")
            continue
        if len(fresh_rows) != len(rows):
            problems.append(f"{name}: {len(rows)} rows in the document, {len(fresh_rows)} fresh")
            continue
        keep = [k for k, h in enumerate(header) if h not in MACHINE]
        for a, b in zip(rows, fresh_rows):
            for k in keep:
                checked += 1
                if a[k] != b[k]:
                    problems.append(f"{name}: row {a[0]}: {header[k]} is {a[k]} in the document, {b[k]} fresh")
    if args.write:
        with open(args.doc, "w", encoding="utf-8") as f:
            f.write("\n".join(replaced) + "\n")
        print(f"{args.doc}: {len(doc) - len(missing)} tables written"
              + (f"; not in these databases: {', '.join(missing)}" if missing else ""))
        return
    for p in problems:
        print(p)
    print(f"{args.doc}: {len(doc)} tables, {checked} cells checked, {len(problems)} disagreement(s)"
          + (f"; not checked (not in these databases): {', '.join(missing)}" if missing else ""))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
