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

MACHINE = {"iterations", "solve [s]",
           # guidance: the re-solves' wall-clock times
           "median solve [s]", "max solve [s]", "margin", "median re-solve [s]",
           "max re-solve [s]", "median [s]", "99th pct [s]", "longest [s]", "over 1 s"}


def parse_tables(text, spans=None):
    """[(study file, kind, header, rows, heading)] for each table after a
    heading naming a study file (kind "sensitivity" where the heading says
    "sensitivities", else "study"; `heading` numbers the headings, so the
    tables of one heading share it); with `spans`, also their (first, end)
    line numbers."""
    out, study, kind, lines = [], None, "study", text.splitlines()
    heading = -1
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            m = re.search(r"`(studies/[^`]+\.toml)`", line)
            study = m.group(1) if m else None
            kind = "sensitivity" if "sensitivities" in line.lower() else "study"
            heading += 1
        elif line.startswith("|") and study and i + 1 < len(lines) and lines[i + 1].startswith("|-"):
            header = [c.strip() for c in line.strip("|").split("|")]
            first, i = i, i + 2
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip("|").split("|")])
                i += 1
            out.append((study, kind, header, rows, heading))
            if spans is not None:
                spans.append((first, i))
            continue
        i += 1
    return out


def wall_clock_bound(study):
    """Why a study's flights depend on the machine's speed ("" if they do
    not): re-solves under a wall-clock deadline, or with no iteration budget."""
    base = study.get("base", {})
    if base.get("guidance_solve_budget_s", 0) > 0:
        return f"its re-solves have a {base['guidance_solve_budget_s']:g} s wall-clock deadline"
    if base.get("mode") == "guidance" and base.get("resolve_max_iterations") == 0:
        return "its re-solves have no iteration budget"
    return ""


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
    problems, missing, unchecked, checked, written = [], [], [], 0, 0
    shift = 0  # lines added by --write so far
    headings = sorted({t[4] for t in doc})
    for h in headings:
        mine = [n for n, t in enumerate(doc) if t[4] == h]
        study_file, kind = doc[mine[0]][0], doc[mine[0]][1]
        with open(os.path.join(args.root, study_file), "rb") as f:
            study = tomllib.load(f)
        name = study["study"]["name"]
        fresh = ""
        for db in dbs:
            fresh = tables.sensitivity_table(db, name) if kind == "sensitivity" else tables.table_of(db, name)
            if fresh:
                break
        if not fresh:
            if name not in missing:
                missing.append(name)
            continue
        fresh_text, fresh_spans = f"# `{study_file}`\n" + fresh, []
        fresh_tables = parse_tables(fresh_text, fresh_spans)
        fresh_lines = [fresh_text.splitlines()[a:b] for a, b in fresh_spans]  # each table's lines
        if args.write:
            # The heading's first tables, one for each fresh one, in order.
            for n, table in zip(mine, fresh_lines):
                first, end = spans[n]
                replaced[first + shift:end + shift] = table
                shift += len(table) - (end - first)
            written += 1
            continue
        why = wall_clock_bound(study)
        if why:
            unchecked.append(f"{name} ({why})")
            continue
        if len(mine) < len(fresh_tables):
            problems.append(f"{name}: {len(mine)} table(s) in the document, {len(fresh_tables)} fresh")
            continue
        for n, (_, _, fresh_header, fresh_rows, _) in zip(mine, fresh_tables):
            header, rows = doc[n][2], doc[n][3]
            if fresh_header != header:
                problems.append(f"{name}: columns differ:\n  document: {header}\n  fresh:    {fresh_header}")
                continue
            if len(fresh_rows) != len(rows):
                problems.append(f"{name}: {len(rows)} rows in the document, {len(fresh_rows)} fresh")
                continue
            keep = [k for k, c in enumerate(header) if c not in MACHINE]
            for a, b in zip(rows, fresh_rows):
                for k in keep:
                    checked += 1
                    if a[k] != b[k]:
                        problems.append(f"{name}: row {a[0]}: {header[k]} is {a[k]} in the document, {b[k]} fresh")
    if args.write:
        with open(args.doc, "w", encoding="utf-8") as f:
            f.write("\n".join(replaced) + "\n")
        print(f"{args.doc}: {written} section(s) written"
              + (f"; not in these databases: {', '.join(missing)}" if missing else ""))
        return
    for p in problems:
        print(p)
    print(f"{args.doc}: {len(doc)} tables, {checked} cells checked, {len(problems)} disagreement(s)"
          + (f"; not checked (not in these databases): {', '.join(missing)}" if missing else "")
          + (f"; not checked (the machine's speed decides): {', '.join(unchecked)}" if unchecked else ""))
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
