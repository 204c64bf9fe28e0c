#!/usr/bin/env python3
"""Compare every table of two results databases, floats exactly.

A refactoring that promises "behaviour unchanged" (issue 31) is held to this:
the same study run by two builds stores the same values, bit for bit, but for
what depends on the wall clock or on where the database lives:

    scripts/compare_stores.py --db before.db --db after.db [--show 5]

Left out: the `run` and `shard_merge` tables (when and how a run went), every
column that is a time stamp (`*_at`), a duration (`*seconds*`, `*_solve_s`,
`real_time_margin`), a process identity (`uid`) or a path (`ipopt_log`,
`file_path`, `source_path`), and each stage's `seconds` inside
`solution.stages_json`. Columns only one database has (a newer schema's) are
named, not compared. Rows are matched by the table's primary key. A guidance
flight whose re-solve was cut by its wall-clock budget differs between two
runs of the same build too: such differences are reported like any other.
Exits 1 if any compared cell differs or a row is missing, 0 otherwise.
"""
import argparse
import json
import math
import re
import sqlite3
import sys

SKIP_TABLES = {"run", "shard_merge", "sqlite_sequence", "schema_version"}
SKIP_COLUMN = re.compile(r"(_at$|seconds|_solve_s$|^real_time_margin$|^uid$|^ipopt_log$|"
                         r"^file_path$|^source_path$)")


def tables(db):
    return [r[0] for r in db.execute(
        "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")]


def columns(db, table):
    info = db.execute(f"PRAGMA table_info('{table}')").fetchall()
    cols = [r[1] for r in info]
    pk = [r[1] for r in sorted(info, key=lambda r: r[5]) if r[5] > 0]
    return cols, pk


def normalized(column, value):
    if column == "stages_json" and value:
        stages = json.loads(value)
        for s in stages:
            s.pop("seconds", None)
        return json.dumps(stages, sort_keys=True)
    return value


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def compare_table(da, db_, table, show):
    cols_a, pk = columns(da, table)
    cols_b, _ = columns(db_, table)
    only = sorted(set(cols_a) ^ set(cols_b))
    common = [c for c in cols_a if c in cols_b and not SKIP_COLUMN.search(c)]
    key = pk or common
    sel = ", ".join(f'"{c}"' for c in common)
    order = ", ".join(f'"{c}"' for c in key)
    rows_a = da.execute(f'SELECT {sel} FROM "{table}" ORDER BY {order}').fetchall()
    rows_b = db_.execute(f'SELECT {sel} FROM "{table}" ORDER BY {order}').fetchall()
    key_idx = [common.index(c) for c in key if c in common]
    index_b = {tuple(r[i] for i in key_idx): r for r in rows_b}
    diffs, missing, shown = 0, 0, 0
    for ra in rows_a:
        k = tuple(ra[i] for i in key_idx)
        rb = index_b.pop(k, None)
        if rb is None:
            missing += 1
            continue
        for c, x, y in zip(common, ra, rb):
            if not same(normalized(c, x), normalized(c, y)):
                diffs += 1
                if shown < show:
                    shown += 1
                    print(f"  {table} {dict(zip(key, k))} {c}: {x!r} != {y!r}")
    missing += len(index_b)
    note = f" (columns in one only: {', '.join(only)})" if only else ""
    cells = len(rows_a) * len(common)
    print(f"{table:<22} {len(rows_a):>7} rows {cells:>9} cells  {diffs:>6} differ"
          f"  {missing:>4} rows missing{note}")
    return diffs + missing


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", action="append", required=True, help="two results databases")
    ap.add_argument("--show", type=int, default=5, help="differences shown per table")
    args = ap.parse_args()
    if len(args.db) != 2:
        ap.error("give --db twice")
    da, db_ = (sqlite3.connect(f"file:{p}?mode=ro", uri=True) for p in args.db)
    ta, tb = set(tables(da)), set(tables(db_))
    bad = 0
    for t in sorted(ta & tb):
        if t not in SKIP_TABLES:
            bad += compare_table(da, db_, t, args.show)
    for t in sorted(ta ^ tb):
        print(f"{t:<22} in one database only")
    print(f"{'differences':<22} {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
