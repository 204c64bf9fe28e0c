#!/usr/bin/python3
"""Markdown tables of each study in a cavopt results database.

    scripts/tables.py --db thesis.db [--study qmin] > tables.md

One table per study, one row per case (in the study's order): the swept
parameters, J, Term1-3, alpha_max, the Table 4.6 "Total", tf, heat load,
maximum crosstrack, iterations, solve time, and RK4 terminal errors where the
case was verified. Generated from the database, never typed.
"""
import argparse
import json
import re
import sqlite3
import sys

# Parameters a study may sweep, with their column headers.
SWEPT = [("nodes", "M"), ("k1", "k1"), ("k2", "k2"), ("k3", "k3"),
         ("q_min_kpa", "q_min [kPa]"), ("heat_load_max_mj_m2", "Q_max [MJ/m²]"),
         ("ld_max", "(L/D)max")]

RESULTS = [("cost_J", "J", "{:.6g}"), ("term1", "Term1", "{:.5g}"),
           ("term2", "Term2", "{:.5g}"), ("term3", "Term3", "{:.5g}"),
           ("alpha_max_deg", "α_max [deg]", "{:.3f}"), ("total", "Total", "{:.3f}"),
           ("tf_s", "tf [s]", "{:.1f}"), ("heat_load_mj_m2", "Q [MJ/m²]", "{:.1f}"),
           ("max_crosstrack_km", "max crosstrack [km]", "{:.1f}"),
           ("total_iterations", "iterations", "{:d}"),
           ("total_seconds", "solve [s]", "{:.2f}")]
VERIFY = [("e_pos_m", "e_pos [m]", "{:.1f}"), ("e_speed_mps", "e_speed [m/s]", "{:.2f}")]
# What the search found (schema v6): distinct local optima among the case's
# converged attempts, and whether polishing ended at a fixed point.
SEARCH = [("distinct_optima", "optima", "{:d}"), ("optimum_check", "check", "{}")]
# The final mesh, for studies on segmented or adaptive meshes.
MESH = [("segments", "K", "{:d}"), ("mesh_nodes", "M final", "{:d}"),
        ("mesh_passes", "passes", "{:d}"), ("mesh_max_error", "mesh error", "{:.1e}")]


def fmt(value, pattern):
    if value is None:
        return "—"
    if pattern == "{:d}":
        return str(int(value))
    if pattern == "{}":
        return str(value).replace("_", " ")
    return pattern.format(value)


def swept_columns(rows):
    """The parameters that vary within the study (all of SWEPT that differ)."""
    cols = [(c, h) for c, h in SWEPT if len({r[c] for r in rows}) > 1]
    return cols or [("nodes", "M")]


def study_table(db, study):
    search = db.execute(
        "SELECT count(*) FROM sqlite_schema WHERE name = 'case_optima'").fetchone()[0] > 0
    if search:
        rows = db.execute(
            "SELECT ss.*, co.distinct_optima, j.optimum_check FROM study_summary ss"
            " JOIN job j ON j.job_id = ss.job_id LEFT JOIN case_optima co ON co.job_id = ss.job_id"
            " WHERE ss.study = ? ORDER BY ss.position", (study,)).fetchall()
    else:
        rows = db.execute(
            "SELECT * FROM study_summary WHERE study = ? ORDER BY position", (study,)).fetchall()
    failed = db.execute(
        "SELECT j.label, coalesce(j.failure_reason, j.status) FROM study s"
        " JOIN study_job USING (study_id) JOIN job j USING (job_id)"
        " WHERE s.name = ? AND j.status != 'done'", (study,)).fetchall()
    if not rows and not failed:
        return ""
    swept = swept_columns(rows) if rows else []
    results = RESULTS + (VERIFY if any(r["e_pos_m"] is not None for r in rows) else [])
    if any(r["mesh"] != "fixed" or r["segments"] > 1 for r in rows):
        results = results + MESH
    if search:
        results = results + SEARCH
    header = [h for _, h in swept] + [h for _, h, _ in results]
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join(["---:"] * len(header)) + "|"]
    for r in rows:
        cells = ["none" if r[c] is None else f"{r[c]:g}" for c, _ in swept]
        cells += [fmt(r[c], p) for c, _, p in results]
        if not r["converged"]:
            cells[len(swept)] += " (not converged)"
        elif r["mesh"] == "adaptive" and not r["mesh_tolerance_met"]:
            cells[len(swept)] += " (mesh tolerance not met)"
        out.append("| " + " | ".join(cells) + " |")
    for label, reason in failed:
        out.append(f"\nFailed: `{label}`: {reason}")
    return "\n".join(out) + "\n"


def sensitivity_table(db, study):
    """dJ/dp of each case of a one-parameter sweep (the envelope theorem's,
    stored with the solution, per unit of the swept key) against the secant
    through its neighbours, with the certificate's verdict (issue 15)."""
    if not db.execute("SELECT count(*) FROM sqlite_schema WHERE name = 'solution_sensitivity'").fetchone()[0]:
        return ""
    rows = db.execute(
        "SELECT * FROM study_summary WHERE study = ? AND converged ORDER BY position", (study,)).fetchall()
    swept = [(c, h) for c, h in swept_columns(rows) if c != "nodes"] if rows else []
    if len(swept) != 1:
        return ""
    (col, head), = swept
    line = sorted((r[col], r) for r in rows if r[col] is not None)
    if len(line) < 2:
        return ""
    header = [head, "J", "dJ/dp", "neighbours' secant", "ratio", "active", "H spread", "certificate"]
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(["---:"] * len(header)) + "|"]
    for i, (value, r) in enumerate(line):
        lo, hi = line[max(i - 1, 0)], line[min(i + 1, len(line) - 1)]
        secant = (hi[1]["cost_J"] - lo[1]["cost_J"]) / (hi[0] - lo[0])
        s = db.execute("SELECT dj_dp, active FROM solution_sensitivity WHERE job_id = ? AND parameter = ?",
                       (r["job_id"], col)).fetchone()
        c = db.execute("SELECT certified, hamiltonian_spread FROM solution WHERE job_id = ?",
                       (r["job_id"],)).fetchone()
        dj = s[0] if s else None
        ratio = dj / secant if dj is not None and secant != 0 else None
        verdict = "—" if c[0] is None else ("pass" if c[0] else "fail")
        out.append("| " + " | ".join([f"{value:g}", fmt(r["cost_J"], "{:.6g}"), fmt(dj, "{:.4g}"),
                                       fmt(secant, "{:.4g}"), fmt(ratio, "{:.3f}"),
                                       fmt(s[1] if s else None, "{:d}"), fmt(c[1], "{:.1e}"),
                                       verdict]) + " |")
    return "\n".join(out) + "\n"


GUIDANCE = [("e_pos_m", "e_pos [m]", "{:.1f}"), ("e_speed_mps", "e_speed [m/s]", "{:.2f}"),
            ("t_closed_loop_s", "T_CL [s]", "{:.0f}"), ("t_open_loop_s", "T_OL [s]", "{:.1f}"),
            ("dtf_s", "ΔTf [s]", "{:.2f}"), ("cycles", "cycles", "{:d}"),
            ("converged_cycles", "converged", "{:d}"),
            ("median_solve_s", "median solve [s]", "{:.3f}"),
            ("max_solve_s", "max solve [s]", "{:.3f}"),
            ("real_time_margin", "margin", "{:.1f}"),
            ("min_q_kpa", "min q flown [kPa]", "{:.2f}")]


# The terminal speed the mission accepts, V_f -/+ this (spec §8).
MISSION_SPEED_WINDOW_MPS = 500.0


def percentile(values, q):
    v = sorted(values)
    if not v:
        return None
    k = (len(v) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def guidance_table(db, study):
    """Per flight: the dispersion, terminal errors, T_CL, T_OL, dTf, solve times.
    Large (Monte Carlo) studies get their statistics and worst flights only."""
    rows = db.execute("SELECT * FROM study_guidance WHERE study = ? ORDER BY position",
                      (study,)).fetchall()
    if not rows:
        return ""
    out = []
    if len(rows) > 30:
        miss = [r["e_pos_m"] for r in rows if r["impacted"]]
        speed = [r["e_speed_mps"] for r in rows if r["impacted"]]
        solve_max = max(r["max_solve_s"] or 0 for r in rows)
        flown_q = [r["min_q_kpa"] for r in rows
                   if "min_q_kpa" in r.keys() and r["min_q_kpa"] is not None]
        out += ["| flights | impacted | median miss [m] | 90th pct miss [m] | CEP [m] |"
                " max miss [m] | median e_speed [m/s] | max e_speed [m/s] |"
                f" e_speed within ±{MISSION_SPEED_WINDOW_MPS:g} m/s |"
                " median re-solve [s] | max re-solve [s] | min q flown [kPa] |",
                "|" + "|".join(["---:"] * 12) + "|",
                f"| {len(rows)} | {len(miss)} | {percentile(miss, 0.5):.1f} |"
                f" {percentile(miss, 0.9):.1f} | {percentile(miss, 0.5):.1f} | {max(miss):.1f} |"
                f" {percentile(speed, 0.5):.2f} | {max(speed):.2f} |"
                f" {sum(v <= MISSION_SPEED_WINDOW_MPS for v in speed)} |"
                f" {percentile([r['median_solve_s'] for r in rows], 0.5):.3f} | {solve_max:.3f} |"
                f" {fmt(min(flown_q) if flown_q else None, '{:.2f}')} |",
                "", "The five largest misses:", ""]
        rows = sorted(rows, key=lambda r: -(r["e_pos_m"] or 0))[:5]
    # Schema v17: whether the re-solves planned with the sensed lift and drag
    # (the filter's time constant) or with the nominal model ("off").
    sensed = bool(rows) and "aero_estimate_time_constant_s" in rows[0].keys()
    header = (["mass", "L/D", "density", "V_f window [m/s]"] + (["sensed scales"] if sensed else [])
              + [h for _, h, _ in GUIDANCE])
    out += ["| " + " | ".join(header) + " |", "|" + "|".join(["---:"] * len(header)) + "|"]
    for r in rows:
        cells = [f"{100 * r['mass_offset']:+.2f} %", f"{100 * r['ld_offset']:+.2f} %",
                 f"{100 * r['density_offset']:+.2f} %", f"±{r['speed_window_mps']:g}"]
        if sensed:
            tau = r["aero_estimate_time_constant_s"]
            cells.append(f"τ {tau:g} s" if tau else "off")
        # A database before schema v15 has no flown path: its cells read "—".
        cells += [fmt(r[c] if c in r.keys() else None, p) for c, _, p in GUIDANCE]
        out.append("| " + " | ".join(cells) + " |")
    out += ["", resolve_statistics(db, study)]
    return "\n".join(out) + "\n"


# Every re-solve of a guidance study, counted by how it ended, then its work
# and (machine) times.
RESOLVES = ["re-solves", "converged", "iteration budget", "time budget", "abandoned",
            "other failures", "q_min relieved", "median iterations", "max iterations",
            "median [s]", "99th pct [s]", "longest [s]", "over 1 s"]


def resolve_statistics(db, study):
    """A one-row table of every re-solve of a guidance study: how many, how
    they ended (the iteration budget, the wall-clock safety or its deadline,
    other failures), how many went on in a fallback with q_min relieved
    (schema v14; 0 before), their iterations and their times (median, 99th
    pct, max)."""
    has_relief = any(r[1] == "q_min_relieved"
                     for r in db.execute("PRAGMA table_info(guidance_cycle)"))
    relieved = "c.q_min_relieved" if has_relief else "0"
    c = db.execute(f"SELECT c.status, c.iterations, c.solve_seconds, {relieved} AS relieved"
                   " FROM guidance_cycle c"
                   " JOIN study_job USING (job_id) JOIN study s USING (study_id)"
                   " WHERE s.name = ?", (study,)).fetchall()
    if not c:
        return ""
    t = [r["solve_seconds"] for r in c]
    it = [r["iterations"] for r in c]
    count = {k: sum(r["status"] == k for r in c)
             for k in ("converged", "max_iterations", "max_time", "abandoned")}
    cells = [len(c), count["converged"], count["max_iterations"], count["max_time"],
             count["abandoned"], len(c) - sum(count.values()), sum(r["relieved"] for r in c),
             f"{percentile(it, 0.5):.0f}",
             max(it), f"{percentile(t, 0.5):.3f}", f"{percentile(t, 0.99):.2f}",
             f"{max(t):.3f}", sum(x > 1.0 for x in t)]
    return ("Every re-solve of the study:\n\n"
            "| " + " | ".join(RESOLVES) + " |\n|" + "|".join(["---:"] * len(RESOLVES)) + "|\n"
            "| " + " | ".join(str(x) for x in cells) + " |\n")


def has_design_searches(db, study):
    if not db.execute("SELECT count(*) FROM sqlite_schema WHERE name = 'design_search'").fetchone()[0]:
        return False
    return db.execute("SELECT count(*) FROM design_search d JOIN study s USING (study_id) WHERE s.name = ?",
                      (study,)).fetchone()[0] > 0


def design_reference(db, study):
    """The study's own cases (polished, not a search's), by the one
    parameter they vary, with J: [(value, J or None)], and that parameter."""
    rows = db.execute(
        "SELECT ss.* FROM study_summary ss JOIN job j ON j.job_id = ss.job_id"
        " WHERE ss.study = ? AND coalesce(j.optimum_check, '') != 'not_polished' ORDER BY ss.position",
        (study,)).fetchall()
    swept = swept_columns(rows) if rows else []
    if len(swept) != 1:
        return None, []
    col = swept[0][0]
    return col, sorted((r[col], r["cost_J"] if r["converged"] else None) for r in rows)


def reference_bracket(points, bound):
    """Where the reference grid's J crosses `bound` going up the parameter:
    (the largest value with J over it, the smallest above that with J at or
    under it), or None."""
    over = [v for v, j in points if j is None or j > bound]
    if not over:
        return None
    top = max(over)
    under = [v for v, j in points if v > top and j is not None and j <= bound]
    return (top, min(under)) if under else None


APPROACH = re.compile(r"closest approach,? (\d+(?:\.\d+)?) MJ/m\^2 of heat load (above|below) Q_max")


def heat_approaches(db, study_id, name, position):
    """The heat check's closest approaches among a frontier point's cases
    (core/case_solver.hpp, HeatCheck): [(the case's Q_max, the heat load
    the approach reached)] in MJ/m^2, each a trajectory meeting every other
    constraint at that load."""
    out = []
    # A failed start's reason is in its attempt; a solved one's in its solution.
    for r in db.execute(
            "SELECT j.heat_load_max_mj_m2 AS limit_mj, a.reason AS text FROM design_search_step s"
            " JOIN job j ON j.job_id = s.job_id JOIN attempt a ON a.job_id = s.job_id"
            " WHERE s.study_id = ? AND s.name = ? AND s.frontier_position IS ? AND a.reason IS NOT NULL"
            " UNION SELECT j.heat_load_max_mj_m2, x.ipopt_status FROM design_search_step s"
            " JOIN job j ON j.job_id = s.job_id JOIN solution x ON x.job_id = s.job_id"
            " WHERE s.study_id = ? AND s.name = ? AND s.frontier_position IS ?",
            (study_id, name, position, study_id, name, position)):
        for m in APPROACH.finditer(r["text"] or ""):
            x = float(m.group(1)) * (1 if m.group(2) == "above" else -1)
            out.append((r[0], r[0] + x))
    return sorted(set(out))


def design_table(db, study):
    """A study's design searches: each answer and what it took, the
    reference grid's bracket beside a search whose constraint it crosses,
    and each frontier's brackets."""
    searches = db.execute(
        "SELECT d.* FROM design_search d JOIN study s USING (study_id) WHERE s.name = ?"
        " AND d.kind != 'adaptive' ORDER BY d.name", (study,)).fetchall()
    if not searches:
        return ""
    col, points = design_reference(db, study)
    out = ["| search | kind | question | state | NLopt | evaluations | solves | answer | J there"
           " | e_pos [m] | certificate | reference grid bracket |",
           "|---|---|---|---|---|---:|---:|---:|---:|---:|---|---|"]
    frontiers = []
    for d in searches:
        if d["kind"] == "frontier":
            frontiers.append(d)
        best = db.execute("SELECT cost_J, e_pos_m, certificate FROM solution WHERE job_id = ?",
                          (d["best_job_id"],)).fetchone() if d["best_job_id"] else None
        bracket = "—"
        cons = json.loads(d["constraints"])
        variables = json.loads(d["variables"])
        if d["kind"] == "optimize" and col and variables == [col] and len(cons) == 1 \
                and cons[0].startswith("J <= "):
            b = reference_bracket(points, float(cons[0][5:]))
            if b:
                bracket = f"({b[0]:g}, {b[1]:g}]"
        answer = "—"
        if d["best_variables"]:
            answer = ", ".join(f"{x:.6g}" for x in json.loads(d["best_variables"]))
        out.append("| " + " | ".join([
            d["name"], d["kind"], d["definition"].replace("|", "/"), d["state"], d["result"] or "—",
            str(d["evaluations"]), str(d["solves"]), answer,
            fmt(best["cost_J"], "{:.6g}") if best else "—",
            fmt(best["e_pos_m"], "{:.1f}") if best else "—",
            (best["certificate"] or "—") if best else "—", bracket]) + " |")
    for d in frontiers:
        pts = db.execute(
            "SELECT * FROM design_frontier_point WHERE study_id = ? AND name = ? ORDER BY position",
            (d["study_id"], d["name"])).fetchall()
        swept = pts[0]["swept_parameter"] if pts and pts[0]["swept_parameter"] else None
        out.append(f"\nFrontier `{d['name']}`: {d['definition']}.\n")
        out.append("| " + (swept or "at") + " | state | feasible | its J | its e_pos [m] | other end"
                   " | classified | width | evaluations | lowest heat load reached [MJ/m²] |")
        out.append("|---:|---|---:|---:|---:|---:|---|---:|---:|---:|")
        for p in pts:
            approaches = heat_approaches(db, d["study_id"], d["name"], p["position"])
            fj = db.execute("SELECT cost_J, e_pos_m FROM solution WHERE job_id = ?",
                            (p["feasible_job_id"],)).fetchone() if p["feasible_job_id"] else None
            out.append("| " + " | ".join([
                f"{p['swept_value']:g}" if swept else "base", p["state"].replace("_", " "),
                fmt(p["feasible_value"], "{:g}"), fmt(fj[0], "{:.6g}") if fj else "—",
                fmt(fj[1], "{:.1f}") if fj else "—", fmt(p["other_value"], "{:g}"),
                p["other_result"] or "—", fmt(p["width"], "{:g}"), str(p["evaluations"]),
                fmt(min((q for _, q in approaches), default=None), "{:.1f}")]) + " |")
    if col:
        out.append(f"\nThe reference grid (the study's own cases, polished), by {col}:\n")
        out.append("| " + col + " | J |")
        out.append("|---:|---:|")
        for v, j in points:
            out.append(f"| {v:g} | " + (fmt(j, "{:.6g}") if j is not None else "not converged") + " |")
    return "\n".join(out) + "\n"


def footprint_rows(db, study):
    """{footprint: {(azimuth, side): footprint_boundary row}} of a study."""
    if not db.execute("SELECT count(*) FROM sqlite_schema WHERE name = 'footprint_boundary'").fetchone()[0]:
        return {}
    out = {}
    for r in db.execute("SELECT * FROM footprint_boundary WHERE study = ? ORDER BY footprint, polygon_order",
                        (study,)):
        out.setdefault(r["footprint"], {})[(r["azimuth_deg"], r["side"])] = r
    return out


def footprint_table(db, study):
    """Each footprint of a study, one row per ray: the farthest and the
    nearest reachable range, each with the range shown (or not shown) out
    of reach beyond it, how that end was classified, and the reachable
    case's e_pos."""
    out = []
    for name, rows in footprint_rows(db, study).items():
        out.append(f"Footprint `{name}`:\n")
        out.append("| ray [deg] | far: reached [km] | not reached [km] | far state | its e_pos [m]"
                   " | near: reached [km] | not reached [km] | near state | its e_pos [m] | evaluations |")
        out.append("|---:|---:|---:|---|---:|---:|---:|---|---:|---:|")
        for az in sorted({a for a, _ in rows}):
            cells = [f"{az:g}"]
            solves = 0
            for side in ("far", "near"):
                r = rows.get((az, side))
                if r is None:
                    cells += ["—"] * 4
                    continue
                e = db.execute("SELECT e_pos_m FROM solution WHERE job_id = ?",
                               (r["feasible_job_id"],)).fetchone() if r["feasible_job_id"] else None
                state = r["state"].replace("_", " ")
                if r["other_result"]:
                    state += f" ({r['other_result']})"
                cells += [fmt(r["reachable_range_km"], "{:.1f}"), fmt(r["unreachable_range_km"], "{:.1f}"),
                          state, fmt(e[0], "{:.1f}") if e else "—"]
                solves += r["evaluations"]
            out.append("| " + " | ".join(cells + [str(solves)]) + " |")
        out.append("")
    return "\n".join(out)


def adaptive_sweeps(db, study):
    """A study's adaptive sweeps (design_search rows of kind 'adaptive')."""
    if not db.execute("SELECT count(*) FROM sqlite_schema WHERE name = 'design_breakpoint'").fetchone()[0]:
        return []
    return db.execute("SELECT d.* FROM design_search d JOIN study s USING (study_id) WHERE s.name = ?"
                      " AND d.kind = 'adaptive' ORDER BY d.name", (study,)).fetchall()


def adaptive_table(db, study):
    """Each adaptive sweep of a study: its state, its points by value (J
    and dJ/dp of the case's solution, polished; J as the sweep read it from
    the first solve; alpha_max, e_pos, the polishing verdict) and its
    breakpoints with J at each end."""
    out = []
    for d in adaptive_sweeps(db, study):
        col = json.loads(d["variables"])[0]
        out.append(f"Adaptive sweep `{d['name']}`: {d['definition']}; {d['state']}"
                   + (f", {d['result']}" if d["result"] else "") + f", {d['evaluations']} cases.\n")
        out.append(f"| {col} | J | as sampled | dJ/dp | alpha_max [deg] | e_pos [m] | check | inserted as |")
        out.append("|---:|---:|---:|---:|---:|---:|---|---:|")
        for p in db.execute(
                "SELECT p.*, s.cost_J, s.converged, s.alpha_max_deg, s.e_pos_m, j.optimum_check,"
                " (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = p.job_id AND x.parameter = ?) AS g"
                " FROM design_search_step p LEFT JOIN solution s ON s.job_id = p.job_id"
                " LEFT JOIN job j ON j.job_id = p.job_id WHERE p.study_id = ? AND p.name = ? ORDER BY p.step",
                (col, d["study_id"], d["name"])):
            solved = bool(p["converged"])
            out.append("| " + " | ".join([
                f"{json.loads(p['variables'])[0]:.6g}",
                fmt(p["cost_J"], "{:.6g}") if solved else (p["result"] if p["result"] != "solved" else "—"),
                fmt(p["objective"], "{:.6g}") if p["result"] == "solved" else p["result"],
                fmt(p["g"], "{:.4g}") if solved else "—",
                fmt(p["alpha_max_deg"], "{:.2f}") if solved else "—",
                fmt(p["e_pos_m"], "{:.1f}") if solved else "—",
                (p["optimum_check"] or "—").replace("_", " "),
                str(p["evaluation"])]) + " |")
        bps = db.execute(
            "SELECT * FROM adaptive_breakpoint WHERE sweep = ? AND study = ? ORDER BY position",
            (d["name"], study)).fetchall()
        if bps:
            out.append(f"\nBreakpoints of `{d['name']}`:\n")
            out.append(f"| kind | {col} from | to | width | resolved | what changes | J from | J to |")
            out.append("|---|---:|---:|---:|---|---|---:|---:|")
            for b in bps:
                if b["kind"] == "active_set":
                    what = ", ".join([f"{x} starts to hold" for x in json.loads(b["bounds_added"])]
                                     + [f"{x} stops holding" for x in json.loads(b["bounds_removed"])])
                elif b["kind"] == "feasibility":
                    what = f"solved {'below' if b['solved_end'] == 'lo' else 'above'}, {b['other_result']} beyond"
                else:
                    what = "J jumps between optima"
                out.append("| " + " | ".join([
                    b["kind"].replace("_", " "), f"{b['lo']:.6g}", f"{b['hi']:.6g}", f"{b['width']:.3g}",
                    "yes" if b["resolved"] else "no", what, fmt(b["lo_cost_J"], "{:.6g}"),
                    fmt(b["hi_cost_J"], "{:.6g}")]) + " |")
        out.append("")
    return "\n".join(out)


def table_of(db, study):
    """The table(s) of a study: a footprint study's boundaries, a design
    study's searches and adaptive sweeps, a guidance study's flights, else
    its cases."""
    if footprint_rows(db, study):
        return footprint_table(db, study)
    if has_design_searches(db, study):
        return "\n".join(t for t in (design_table(db, study), adaptive_table(db, study)) if t)
    has_guidance = db.execute(
        "SELECT count(*) FROM sqlite_schema WHERE name = 'study_guidance'").fetchone()[0]
    return (guidance_table(db, study) if has_guidance else "") or study_table(db, study)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", required=True)
    ap.add_argument("--study", action="append", help="only these studies (repeatable)")
    args = ap.parse_args()
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    studies = args.study or [r[0] for r in db.execute(
        "SELECT name FROM study ORDER BY study_id")]
    wrote = False
    for name in studies:
        desc = db.execute("SELECT description FROM study WHERE name = ? ORDER BY study_id DESC",
                          (name,)).fetchone()
        table = table_of(db, name)
        if not table:
            continue
        print(f"### Study `{name}`" + (f": {desc[0]}" if desc and desc[0] else "") + "\n")
        print(table)
        sens = sensitivity_table(db, name)
        if sens:
            print(f"#### Sensitivities of `{name}`: dJ/dp against the neighbours' secant\n")
            print(sens)
        wrote = True
    if not wrote:
        sys.exit(f"no solved study in {args.db}")


if __name__ == "__main__":
    main()
