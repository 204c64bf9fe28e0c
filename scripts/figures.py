#!/usr/bin/python3
"""Figures of each study in a cavopt results database, one PNG per figure.

    scripts/figures.py --db thesis.db --out figures [--study qmin] [--cavopt build/cli/cavopt]

For each study: altitude vs energy; altitude and q vs time; crosstrack vs
downtrack; speed vs time; alpha, sigma, u_alpha, u_sigma vs time; heating rate
and heat load vs time; J vs the swept parameter; and for a node-count study
the pseudospectral nodes against the RK4-propagated trajectory. One curve per
case, the legend naming the swept value. The trajectories come from
`cavopt export` (the solution's interpolant sampled every --dt seconds), whose
CSVs are kept in OUT/csv.
"""
import argparse
import csv
import math
import os
import sqlite3
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SWEPT = [("nodes", "M", ""), ("k1", "k1", ""), ("k2", "k2", ""), ("k3", "k3", ""),
         ("q_min_kpa", "q_min", " kPa"), ("heat_load_max_mj_m2", "Q_max", " MJ/m²"),
         ("ld_max", "(L/D)max", "")]


def has_design_searches(conn, name):
    if not conn.execute("SELECT count(*) FROM sqlite_schema WHERE name = 'design_search'").fetchone()[0]:
        return False
    return conn.execute("SELECT count(*) FROM design_search d JOIN study s USING (study_id)"
                        " WHERE s.name = ?", (name,)).fetchone()[0] > 0


def design_figures(conn, study, out, written):
    """A design study (issue 36): each optimizing search's path, each
    frontier's brackets, the reference grid's J with the answers on it."""
    import json
    p = os.path.join(out, study)
    rows = conn.execute("SELECT d.* FROM design_search d JOIN study s USING (study_id) WHERE s.name = ?"
                        " ORDER BY d.name", (study,)).fetchall()
    opt = [d for d in rows if d["kind"] == "optimize"]
    if opt:
        fig, axes = plt.subplots(len(opt), 1, figsize=(8, 3.2 * len(opt)), squeeze=False)
        for ax, d in zip(axes[:, 0], opt):
            steps = conn.execute("SELECT * FROM design_search_step WHERE study_id = ? AND name = ? AND"
                                 " evaluation > 0 ORDER BY step", (d["study_id"], d["name"])).fetchall()
            e = [s["evaluation"] for s in steps]
            ax.plot(e, [s["objective"] for s in steps], "-", color="C0")
            ax.scatter(e, [s["objective"] for s in steps], c=["C0" if s["feasible"] else "white" for s in steps],
                       edgecolors="C0", zorder=3, label="objective (filled: feasible)")
            ax.set_xlabel("evaluation [count]")
            ax.set_ylabel(d["definition"].split(" over ")[0].replace("minimize ", "").replace("maximize ", ""))
            cons = json.loads(d["constraints"])
            if cons:
                ax2 = ax.twinx()
                c0 = [json.loads(s["constraint_values"])[0] if s["constraint_values"] else None for s in steps]
                ax2.semilogy(e, c0, ":", marker="s", color="C1", label=cons[0])
                bound = float(cons[0].split()[-1])
                ax2.axhline(bound, color="C1", lw=0.8)
                ax2.set_ylabel(cons[0].split()[0])
            ax.set_title(f"{d['name']}: {d['evaluations']} evaluations, {d['solves']} solves", fontsize=10)
            ax.grid(alpha=0.3)
        save(fig, f"{p}_search_paths.png", written)
    footprint_maps(conn, study, p, written)
    for d in [d for d in rows if d["kind"] == "frontier"]:
        pts = conn.execute("SELECT * FROM design_frontier_point WHERE study_id = ? AND name = ? ORDER BY position",
                           (d["study_id"], d["name"])).fetchall()
        if not pts or not pts[0]["swept_parameter"] or pts[0]["searched_parameter"] == "ray_range_km":
            continue
        fig, ax = plt.subplots(figsize=(7, 4.5))
        x = [q["swept_value"] for q in pts]
        f = [q["feasible_value"] for q in pts]
        lo = [(q["feasible_value"] - q["other_value"]) if q["feasible_value"] is not None
              and q["other_value"] is not None else 0 for q in pts]
        ax.errorbar(x, f, yerr=[lo, [0] * len(lo)], fmt="o-", capsize=3, label="feasible end; bar to the other end")
        ax.set_xlabel(pts[0]["swept_parameter"])
        ax.set_ylabel(pts[0]["searched_parameter"] + " (lowest feasible)")
        ax.set_title(f"{d['name']}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, f"{p}_{d['name']}.png", written)


def footprint_maps(conn, study, p, written):
    """Each footprint (issue 37) on a ground map, downrange x crossrange:
    the entry point, the thesis's target, the reachable ends walked as a
    polygon, the unreachable ends, and the ground tracks of the boundary
    cases (their node tables)."""
    if conn.execute("SELECT count(*) FROM sqlite_master WHERE name = 'footprint_boundary'").fetchone()[0] == 0:
        return
    rows = conn.execute("SELECT * FROM footprint_boundary WHERE study = ? ORDER BY footprint, polygon_order",
                        (study,)).fetchall()
    for name in sorted({r["footprint"] for r in rows}):
        mine = [r for r in rows if r["footprint"] == name]
        fig, ax = plt.subplots(figsize=(8, 6))
        for r in mine:
            if r["feasible_job_id"] is None:
                continue
            track = conn.execute("SELECT downtrack_km, crosstrack_signed_km FROM node WHERE job_id = ? ORDER BY k",
                                 (r["feasible_job_id"],)).fetchall()
            ax.plot([t[0] for t in track], [t[1] for t in track], color="0.75", lw=0.7)
        ends = [r for r in mine if r["downrange_km"] is not None]
        xs = [r["downrange_km"] for r in ends] + [ends[0]["downrange_km"]] if ends else []
        ys = [r["crossrange_km"] for r in ends]
        ys = ys + [ys[0]] if ys else []
        ax.plot(xs, ys, "-o", color="C0", ms=3, label="reachable boundary (each ray's reachable end)")
        ax.plot([0], [0], "k^", label="entry point")
        ax.plot([2799.689], [0], "r*", ms=12, label="the thesis's target")
        ax.set_xlabel("downrange [km]")
        ax.set_ylabel("crossrange [km] (left of the heading positive)")
        states = ", ".join(sorted({r["state"] for r in mine}))
        ax.set_title(f"footprint {name}: {len(mine) // 2} rays ({states})", fontsize=10)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, f"{p}_footprint_{name}.png", written)


def default_studies(conn, max_cases):
    """Every study with at most max_cases cases, every guidance study, and
    every design study."""
    has_guidance = conn.execute(
        "SELECT count(*) FROM sqlite_schema WHERE name = 'study_guidance'").fetchone()[0]
    names = []
    for name, n in conn.execute("SELECT s.name, count(*) FROM study s JOIN study_job"
                                " USING (study_id) GROUP BY s.study_id ORDER BY s.study_id"):
        guided = has_guidance and conn.execute(
            "SELECT count(*) FROM study_guidance WHERE study = ?", (name,)).fetchone()[0]
        if n <= max_cases or guided or has_design_searches(conn, name):
            names.append(name)
    return names


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def export(cavopt, db, study, what, out, dt=None):
    cmd = [cavopt, "export", "--db", db, "--study", study, "--what", what, "-o", out]
    if dt:
        cmd += ["--dt", str(dt)]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    return read_csv(out)


def by_job(rows):
    jobs = {}
    for r in rows:
        jobs.setdefault(int(r["job_id"]), []).append(r)
    return jobs


def col(rows, name):
    return [float(r[name]) for r in rows]


def swept(cases):
    """(column, name, unit) of the parameters that vary over the study's cases."""
    out = [s for s in SWEPT if len({c[s[0]] for c in cases}) > 1]
    return out or [SWEPT[0]]


def legend_label(case, params):
    parts = []
    for c, name, unit in params:
        v = case[c]
        parts.append(f"{name} = {'none' if v is None else f'{v:g}'}{unit if v is not None else ''}")
    return ", ".join(parts)


def save(fig, path, written):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def panel_plot(traj, labels, panels, title, path, written):
    """panels: list of (x column, y column, x label, y label)."""
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 3.2 * len(panels)), squeeze=False)
    for ax, (xc, yc, xl, yl) in zip(axes[:, 0], panels):
        for job, rows in traj.items():
            ax.plot(col(rows, xc), col(rows, yc), label=labels[job], lw=1.3)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title)
    axes[0, 0].legend(fontsize=8, loc="best")
    save(fig, path, written)


def tangent_marks(ax, cases, column, finite):
    """A short tangent at each case with the slope dJ/dp of its certificate
    (solution_sensitivity, schema v8): where it leaves the curve, the case
    or a neighbour sits on another local optimum."""
    if not finite or "dj_dp" not in cases[0]:
        return
    span = (finite[-1][0] - finite[0][0]) or 1.0
    first = True
    for x in cases:
        if x[column] is None or x.get("dj_dp") is None:
            continue
        dx = 0.05 * span
        xs = [x[column] - dx, x[column] + dx]
        ax.plot(xs, [x["cost_J"] - x["dj_dp"] * dx, x["cost_J"] + x["dj_dp"] * dx], "-",
                color="tab:red", lw=1.2, alpha=0.8, label="dJ/dp (envelope theorem)" if first else None)
        first = False


def cost_plot(cases, params, study, path, written):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if len(params) > 1 and all(p[0] in ("k1", "k2", "k3") for p in params):
        # One-at-a-time weights: one curve per weight, the others at their base.
        for c, name, _ in params:
            others = [p[0] for p in params if p[0] != c]
            base = {o: max(set(x[o] for x in cases), key=[x[o] for x in cases].count) for o in others}
            pts = sorted((x[c], x["cost_J"]) for x in cases if all(x[o] == base[o] for o in others))
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"{name} varied")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("weight value")
        ax.legend()
    else:
        c, name, unit = params[0]
        pts = sorted((x[c] if x[c] is not None else float("inf"), x["cost_J"]) for x in cases)
        finite = [p for p in pts if p[0] != float("inf")]
        ax.plot([p[0] for p in finite], [p[1] for p in finite], "o-", label="optimum J")
        tangent_marks(ax, cases, c, finite)
        if len(finite) < len(pts):
            ax.axhline(pts[-1][1], ls="--", color="gray", label=f"{name} = none")
        ax.set_xlabel(f"{name}{' [' + unit.strip() + ']' if unit else ''}")
        ax.legend()
    ax.set_ylabel("J")
    ax.set_title(f"{study}: cost J against the swept parameter")
    ax.grid(alpha=0.3, which="both")
    save(fig, path, written)


def node_vs_propagated(cavopt, db, study, csv_dir, labels, path, written):
    nodes = by_job(export(cavopt, db, study, "nodes", f"{csv_dir}/{study}_nodes.csv"))
    prop = by_job(export(cavopt, db, study, "propagated", f"{csv_dir}/{study}_propagated.csv"))
    if not prop:
        return
    fig, axes = plt.subplots(2, 1, figsize=(8, 7.5))
    for i, job in enumerate(sorted(nodes)):
        color = f"C{i}"
        n, p = nodes[job], prop.get(job, [])
        axes[0].plot(col(n, "downtrack_km"), col(n, "altitude_km"), "o", ms=3, color=color,
                     label=f"{labels[job]}: LGL nodes")
        axes[1].plot(col(n, "downtrack_km"), col(n, "crosstrack_km"), "o", ms=3, color=color)
        if p:
            axes[0].plot(col(p, "downtrack_km"), col(p, "altitude_km"), "-", lw=1, color=color,
                         label=f"{labels[job]}: RK4 propagation")
            axes[1].plot(col(p, "downtrack_km"), col(p, "crosstrack_km"), "-", lw=1, color=color)
    axes[0].set_ylabel("altitude [km]")
    axes[1].set_ylabel("crosstrack [km]")
    for ax in axes:
        ax.set_xlabel("downtrack [km]")
        ax.grid(alpha=0.3)
    axes[0].set_ylim(bottom=0)
    axes[0].set_title(f"{study}: pseudospectral solution (dots) against its RK4 propagation (lines)")
    axes[0].legend(fontsize=7)
    save(fig, path, written)


def study_figures(cavopt, db, conn, study, out, dt, written):
    cases = [dict(r) for r in conn.execute(
        "SELECT * FROM study_summary WHERE study = ? AND converged ORDER BY position", (study,))]
    if not cases:
        return
    params = swept(cases)
    if len(params) == 1 and conn.execute(
            "SELECT count(*) FROM sqlite_schema WHERE name = 'solution_sensitivity'").fetchone()[0]:
        for x in cases:  # the slope along the swept parameter, per its unit
            row = conn.execute("SELECT dj_dp FROM solution_sensitivity WHERE job_id = ? AND"
                               " parameter = ?", (x["job_id"], params[0][0])).fetchone()
            x["dj_dp"] = row[0] if row else None
    labels = {c["job_id"]: legend_label(c, params) for c in cases}
    csv_dir = os.path.join(out, "csv")
    os.makedirs(csv_dir, exist_ok=True)
    traj = by_job(export(cavopt, db, study, "samples", f"{csv_dir}/{study}_samples.csv", dt))
    traj = {j: rows for j, rows in traj.items() if j in labels}
    export(cavopt, db, study, "summary", f"{csv_dir}/{study}_summary.csv")
    p = os.path.join(out, study)
    panel_plot(traj, labels, [("energy_gj", "altitude_km", "energy [GJ]", "altitude [km]")],
               f"{study}: altitude against energy", f"{p}_altitude_vs_energy.png", written)
    panel_plot(traj, labels, [("t_s", "altitude_km", "time [s]", "altitude [km]"),
                              ("t_s", "q_kpa", "time [s]", "dynamic pressure q [kPa]")],
               f"{study}: altitude and dynamic pressure", f"{p}_altitude_q_vs_time.png", written)
    panel_plot(traj, labels, [("downtrack_km", "crosstrack_signed_km", "downtrack [km]",
                               "crosstrack [km]")],
               f"{study}: ground track", f"{p}_crosstrack_vs_downtrack.png", written)
    panel_plot(traj, labels, [("t_s", "speed_mps", "time [s]", "speed [m/s]")],
               f"{study}: speed", f"{p}_speed_vs_time.png", written)
    panel_plot(traj, labels, [("t_s", "alpha_deg", "time [s]", "α [deg]"),
                              ("t_s", "sigma_deg", "time [s]", "σ [deg]"),
                              ("t_s", "u_alpha_deg_s", "time [s]", "u_α [deg/s]"),
                              ("t_s", "u_sigma_deg_s", "time [s]", "u_σ [deg/s]")],
               f"{study}: controls", f"{p}_controls_vs_time.png", written)
    panel_plot(traj, labels, [("t_s", "qdot_w_m2", "time [s]", "heating rate [W/m²]"),
                              ("t_s", "heat_load_mj_m2", "time [s]", "heat load [MJ/m²]")],
               f"{study}: heating", f"{p}_heating_vs_time.png", written)
    cost_plot(cases, params, study, f"{p}_cost.png", written)
    if params[0][0] == "nodes" and len(params) == 1:
        node_vs_propagated(cavopt, db, study, csv_dir, labels,
                           f"{p}_pseudospectral_vs_propagated.png", written)


def percentile(sorted_values, q):
    """Linear interpolation between closest ranks (as scripts/tables.py)."""
    k = (len(sorted_values) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (k - lo)


def dispersion_label(r):
    parts = [f"{n} {100 * float(r[c]):+.1f} %" for c, n in
             (("mass_offset", "mass"), ("ld_offset", "L/D"), ("density_offset", "ρ0"))
             if float(r[c]) != 0.0]
    if float(r["speed_window_mps"]) > 0:
        parts.append(f"V_f ± {float(r['speed_window_mps']):g}")
    return ", ".join(parts) or "unperturbed"


def solve_budget(db, study):
    """The study's re-solve budget [s] (schema v4), or None (one cycle)."""
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    if "guidance_solve_budget_s" not in [r[1] for r in conn.execute("PRAGMA table_info(job)")]:
        return None
    v = conn.execute("SELECT max(j.guidance_solve_budget_s) FROM job j JOIN study_job"
                     " USING (job_id) JOIN study s USING (study_id) WHERE s.name = ?",
                     (study,)).fetchone()[0]
    return v if v and v > 0 else None


def guidance_figures(cavopt, db, study, out, written, max_tracks=14):
    csv_dir = os.path.join(out, "csv")
    os.makedirs(csv_dir, exist_ok=True)
    runs = export(cavopt, db, study, "guidance", f"{csv_dir}/{study}_guidance.csv")
    if not runs:
        return False
    labels = {int(r["job_id"]): dispersion_label(r) for r in runs}
    flown = by_job(export(cavopt, db, study, "flown", f"{csv_dir}/{study}_flown.csv"))
    plans = by_job(export(cavopt, db, study, "nodes", f"{csv_dir}/{study}_plans.csv"))
    cycles = by_job(export(cavopt, db, study, "cycles", f"{csv_dir}/{study}_cycles.csv"))
    p = os.path.join(out, study)
    shown = sorted(flown)[:max_tracks]

    fig, axes = plt.subplots(2, 1, figsize=(8, 8))
    plan = plans[shown[0]] if shown and shown[0] in plans else []
    if plan:  # every flight starts from the same plan: draw it once
        axes[0].plot(col(plan, "downtrack_km"), col(plan, "crosstrack_km"), "k--", lw=1.5,
                     label="predicted (initial plan)")
        axes[1].plot(col(plan, "t_s"), col(plan, "altitude_km"), "k--", lw=1.5,
                     label="predicted (initial plan)")
    for j in shown:
        f = flown[j]
        axes[0].plot(col(f, "downtrack_km"), col(f, "crosstrack_km"), lw=1,
                     label=f"flown: {labels[j]}")
        axes[1].plot(col(f, "t_s"), col(f, "altitude_km"), lw=1, label=f"flown: {labels[j]}")
    axes[0].set_xlabel("downtrack [km]")
    axes[0].set_ylabel("crosstrack [km]")
    axes[1].set_xlabel("time [s]")
    axes[1].set_ylabel("altitude [km]")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{study}: flown (closed loop) against predicted trajectories")
    axes[0].legend(fontsize=6, ncol=2)
    save(fig, f"{p}_flown_vs_predicted.png", written)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    cycle_s = float(runs[0]["guidance_cycle_s"])
    for j in sorted(cycles)[:max_tracks]:
        c = cycles[j]
        ax.semilogy(col(c, "t_s"), col(c, "solve_seconds"), ".-", lw=0.6, ms=3, label=labels[j])
    ax.axhline(cycle_s, color="red", ls="--", label=f"cycle length {cycle_s:g} s")
    ax.axhline(1.0, color="gray", ls=":", label="1 s")
    budget = solve_budget(db, study)
    if budget:
        ax.axhline(budget, color="orange", ls="-.", label=f"re-solve budget {budget:g} s")
    ax.set_xlabel("time of the re-solve [s]")
    ax.set_ylabel("solve time [s]")
    ax.set_title(f"{study}: re-solve time per guidance cycle (N = {runs[0]['nodes']})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6, ncol=2)
    save(fig, f"{p}_solve_times.png", written)

    if len(runs) > 20:  # Monte Carlo: the miss distances
        dx = [1e3 * float(r["downtrack_miss_km"]) for r in runs if r["impacted"] == "1"]
        dy = [1e3 * float(r["crosstrack_miss_km"]) for r in runs if r["impacted"] == "1"]
        miss = sorted(float(r["e_pos_m"]) for r in runs if r["impacted"] == "1")
        cep, p90 = percentile(miss, 0.5), percentile(miss, 0.9)
        fig, ax = plt.subplots(figsize=(6.5, 6.5))
        ax.plot(dx, dy, "o", ms=4, alpha=0.7, label=f"{len(miss)} impacts")
        for radius, name, style in ((cep, "CEP (median)", "-"), (p90, "90th percentile", "--")):
            t = [2 * math.pi * k / 200 for k in range(201)]
            ax.plot([radius * math.cos(a) for a in t], [radius * math.sin(a) for a in t], style,
                    color="gray", label=f"{name}: {radius:.0f} m")
        ax.plot([0], [0], "r+", ms=14, mew=2, label="target")
        ax.set_aspect("equal")
        ax.set_xlabel("downtrack miss [m]")
        ax.set_ylabel("crosstrack miss [m]")
        ax.set_title(f"{study}: impact points relative to the target")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, f"{p}_miss_scatter.png", written)
    return True


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", required=True)
    ap.add_argument("--out", default="figures")
    ap.add_argument("--study", action="append", help="only these studies (repeatable)")
    ap.add_argument("--cavopt", default=os.path.join(here, "..", "build", "cli", "cavopt"))
    ap.add_argument("--dt", type=float, default=2.0, help="sample step of the curves [s]")
    ap.add_argument("--max-cases", type=int, default=16,
                    help="skip studies with more cases (an all-in-one study such as thesis)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    conn = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    conn.row_factory = sqlite3.Row
    studies = args.study or default_studies(conn, args.max_cases)
    written = []
    has_guidance = conn.execute(
        "SELECT count(*) FROM sqlite_schema WHERE name = 'guidance_run'").fetchone()[0]
    for s in studies:
        if has_design_searches(conn, s):
            design_figures(conn, s, args.out, written)
        elif has_guidance and conn.execute(
                "SELECT count(*) FROM study_guidance WHERE study = ?", (s,)).fetchone()[0]:
            guidance_figures(args.cavopt, args.db, s, args.out, written)
        else:
            study_figures(args.cavopt, args.db, conn, s, args.out, args.dt, written)
    if not written:
        sys.exit(f"no figures: no solved study in {args.db}")
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
