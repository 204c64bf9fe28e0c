#!/usr/bin/python3
"""Checks of a footprint study (issue 37) against its own database.

    scripts/check_footprint.py --db footprint.db [--study footprint]
        [--outer nominal --inner slow] [--target-km 2799.689,0 | none]

* The thesis's target lies inside the outer footprint: inside the polygon
  of its reachable ends (downrange x crossrange, polygon order), and its
  own case (the study's base case, no target keys) converged.
* The inner footprint's far boundary lies inside the outer one's, ray by
  ray, as far as the brackets can tell: the inner's farthest reached range
  is not beyond a range the outer was shown not to reach on that ray (its
  bracket's end classified infeasible). The near side is not checked: a
  slower entry has less energy to lose before a near target, so its near
  boundary may lie nearer (those rays are listed). Where the
  outer's end only failed (`unclassified`), nothing was shown: those rays
  are listed, not failed (an inner case beyond such an end says the
  outer's solver failed there). The point estimates (reached against
  reached) are printed too.
* Left against right: each pair of rays at -b and +b, the difference of
  their reached ranges (far and near), against the brackets' widths.

Prints each check; exit status 1 if a check fails.
"""
import argparse
import sqlite3
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tables  # noqa: E402


def inside_polygon(x, y, poly):
    """Even-odd rule: is (x, y) inside the closed polygon [(x, y), ...]?"""
    inside = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def polygon(rows):
    pts = sorted((r["polygon_order"], r["downrange_km"], r["crossrange_km"]) for r in rows.values()
                 if r["downrange_km"] is not None)
    return [(d, c) for _, d, c in pts]


def check_target(db, a, outer):
    """The thesis's target inside the outer footprint's polygon, and its
    own case (the study's base case, no target keys) converged."""
    td, tc = (float(x) for x in a.target_km.split(","))
    inside = inside_polygon(td, tc, polygon(outer))
    base = db.execute(
        "SELECT s.converged, s.e_pos_m, s.cost_J FROM job j JOIN study_job sj USING (job_id)"
        " JOIN study st USING (study_id) LEFT JOIN solution s USING (job_id)"
        " WHERE st.name = ? AND j.target_downrange_km IS NULL AND j.target_crossrange_km IS NULL"
        " ORDER BY j.job_id LIMIT 1", (a.study,)).fetchone()
    solved = base is not None and base["converged"] == 1
    ok = inside and solved
    print(f"{'PASS' if ok else 'FAIL'} thesis target ({td:g}, {tc:g}) km inside {a.outer!r}'s polygon:"
          f" {inside}; its case converged: {solved}"
          + (f" (J = {base['cost_J']:.6g}, e_pos {fmt(base['e_pos_m'])} m)" if solved else ""))
    return ok


def fmt(v):
    return "—" if v is None else f"{v:.1f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", required=True)
    ap.add_argument("--study", default="footprint")
    ap.add_argument("--outer", default="nominal")
    ap.add_argument("--inner", default="slow")
    ap.add_argument("--target-km", default="2799.689,0")
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.db}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    fps = tables.footprint_rows(db, a.study)
    if a.outer not in fps:
        sys.exit(f"no footprint {a.outer!r} in study {a.study!r} of {a.db}")
    outer = fps[a.outer]
    failed = False

    running = [k for f in fps.values() for k, r in f.items() if r["state"] in ("running", "budget")]
    if running:
        print(f"NOTE {len(running)} ray side(s) not finished: the checks below are provisional")

    if a.target_km != "none":
        failed |= not check_target(db, a, outer)

    if a.inner in fps:
        inner = fps[a.inner]
        bad, point, undecided, nearer = [], [], [], []
        for (az, side), r in sorted(inner.items()):
            o = outer.get((az, side))
            if o is None or r["reachable_range_km"] is None:
                continue
            reach, out = r["reachable_range_km"], o["unreachable_range_km"]
            past = out is not None and ((side == "far" and reach > out) or (side == "near" and reach < out))
            if past and side == "near":  # expected: less energy to lose before the target
                nearer.append(f"{az:g}: {a.inner} reached {reach:.1f}, {a.outer} "
                              + ("shown not to " if o["other_result"] == "infeasible" else "failed at ")
                              + f"{out:.1f}")
            elif past and o["other_result"] == "infeasible":
                bad.append(f"{side} {az:g} deg: {a.inner} reached {reach:.1f} km, {a.outer} shown not to {out:.1f}")
            elif past:  # the outer's solver failed there: nothing shown either way
                undecided.append(f"{side} {az:g}: {a.inner} reached {reach:.1f}, {a.outer} failed at {out:.1f}")
            if o["reachable_range_km"] is not None and (
                    (side == "far" and reach > o["reachable_range_km"]) or
                    (side == "near" and reach < o["reachable_range_km"])):
                point.append(f"{side} {az:g}: {reach:.1f} vs {o['reachable_range_km']:.1f}")
        failed |= bool(bad)
        print(f"{'PASS' if not bad else 'FAIL'} {a.inner!r}'s far boundary inside {a.outer!r}'s on"
              f" {len(inner) // 2} rays (against the outer's ends classified unreachable)"
              f"{': ' + '; '.join(bad) if bad else ''}")
        print(f"     beyond a range where the outer's solve failed (not shown unreachable): {len(undecided)}"
              + (f" ({'; '.join(undecided)})" if undecided else ""))
        print(f"     near side, reached nearer than the outer's unreachable end (a slower entry has less"
              f" energy to lose): {len(nearer)}" + (f" ({'; '.join(nearer)})" if nearer else ""))
        print(f"     reached beyond the outer's reached end: {len(point)}"
              + (f" ({'; '.join(point)})" if point else ""))

    for name, rows in fps.items():
        print(f"left (-b) against right (+b) in {name!r}, reached ranges [km]:")
        print("  b [deg] | far -b | far +b | diff | near -b | near +b | diff")
        for b in sorted({abs(az) for az, _ in rows if az > 0}):
            cells = [f"{b:g}"]
            for side in ("far", "near"):
                lft, rgt = rows.get((-b, side)), rows.get((b, side))
                x = lft["reachable_range_km"] if lft else None
                y = rgt["reachable_range_km"] if rgt else None
                cells += [fmt(x), fmt(y), fmt(x - y) if x is not None and y is not None else "—"]
            print("  " + " | ".join(cells))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
