#!/usr/bin/python3
"""`cavopt report` on a small real run, opened in headless Chromium.

    report_page_test.py CAVOPT STUDY.toml REPORT_DIR WORK_DIR

Runs the study (three optimizations along q_min, one that fails, one on an
adaptive mesh, two guided flights, an adaptive sweep of three cases), writes its report, and has probe_report.mjs open it in Debian's
Chromium. Checks: no console or page errors; no network request; every plot
box drawn, and as many as the study calls for; the case table has a row
per case; sorting and ticking a case work; axis titles carry units;
failures show their Ipopt logs; a screenshot is taken. Then the command's
errors: a missing database, an unknown study, a missing plotting library
(which must leave an earlier report as it was).
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys

cavopt, study, report_dir, work = sys.argv[1:5]
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
db = os.path.join(work, "r.db")
page = os.path.join(work, "report.html")
run = subprocess.run([cavopt, "run", study, "--db", db], capture_output=True, text=True)
check(run.returncode in (0, 1), f"the study ran (exit {run.returncode})")

with sqlite3.connect(db) as c:
    cases = dict(c.execute("SELECT s.name, count(*) FROM study s JOIN study_job USING (study_id)"
                           " GROUP BY s.name"))
    failed = c.execute("SELECT count(*) FROM job j LEFT JOIN solution s USING (job_id)"
                       " WHERE j.status = 'failed' OR s.converged = 0").fetchone()[0]
    flights = c.execute("SELECT count(*) FROM guidance_run").fetchone()[0]
    converged_opt = c.execute("SELECT count(*) FROM job JOIN solution USING (job_id)"
                              " WHERE mode = 'optimize' AND converged = 1").fetchone()[0]
    refined = c.execute("SELECT count(DISTINCT job_id) FROM mesh_pass WHERE pass > 0").fetchone()[0]
check(failed == 1 and flights == 2 and converged_opt == 7 and refined == 1,
      f"the run has 1 failed case, 2 flights, 7 converged optimizations, 1 refined mesh"
      f" ({failed}, {flights}, {converged_opt}, {refined})")

rep = subprocess.run([cavopt, "report", "--db", db, "-o", page], capture_output=True, text=True)
check(rep.returncode == 0 and os.path.exists(page), f"cavopt report wrote the page: {rep.stderr.strip()}")
html = open(page, encoding="utf-8").read()
check("<script src" not in html and "<link" not in html and "@import" not in html,
      "the page loads no script or style from anywhere")
check("Content-Security-Policy" in html and "default-src 'none'" in html,
      "the page forbids every fetch (CSP default-src 'none')")

probe = subprocess.run(["node", os.path.join(os.path.dirname(__file__), "probe_report.mjs"),
                        report_dir, page, os.path.join(work, "shots")],
                       capture_output=True, text=True, timeout=240)
check(probe.returncode == 0, "the page opened in headless Chromium" +
      ("" if probe.returncode == 0 else ": " + probe.stderr[-2000:]))
if probe.returncode == 0:
    p = json.loads(probe.stdout)
    check(not p["console_errors"] and not p["page_errors"] and not p["report_errors"],
          f"no console errors ({p['console_errors']}, {p['page_errors']}, {p['report_errors']})")
    check(not p["requests"], f"no network request ({p['requests']})")
    # Two trade curves (q_min, and Q_max of the adaptive sweep; the other
    # swept keys have no line of two optimizations), 8 trajectory plots, 2
    # of the mesh refinement, the adaptive sweep's curve, 3 of the flights,
    # 2 of the solver.
    expected_plots = 2 + 8 + 2 + 1 + 3 + 2
    check(p["plot_boxes"] == expected_plots and p["plots_drawn"] == expected_plots
          and p["plots_with_svg"] == expected_plots,
          f"{expected_plots} plots drawn (boxes {p['plot_boxes']}, drawn {p['plots_drawn']},"
          f" with SVG {p['plots_with_svg']})")
    check(set(p["studies"]) == set(cases), f"a section per study ({sorted(p['studies'])})")
    for name, s in p["studies"].items():
        check(s["rows"] == cases.get(name), f"{name}: {s['rows']} table rows = {cases.get(name)} cases")
        check(s["failures"] == failed and s["logs"] == failed,
              f"{name}: {s['failures']} failed case(s) shown, {s['logs']} with its Ipopt log")
        j = s.get("sorted_J", [])
        check(len(j) >= 3 and j == sorted(j), f"{name}: sorting by J orders the rows ({j})")
        check(s.get("traces_after") == s.get("traces_before", -9) + 1,
              f"{name}: ticking a case adds its trajectory ({s.get('traces_before')} -> {s.get('traces_after')})")
        titles = [t for pair in s.get("axis_titles", []) for t in pair]
        unitless = [t for t in titles if not t or ("[" not in t and "dimensionless" not in t
                                                   and t != "case")]
        check(titles and not unitless, f"{name}: every axis title has its unit ({unitless})")
    shot = os.path.join(work, "shots", "study-report_small.png")
    check(os.path.exists(shot) and os.path.getsize(shot) > 50_000, f"a screenshot was taken ({shot})")

# Errors: named, exit 2, nothing lost.
before = open(page, "rb").read()
bad = subprocess.run([cavopt, "report", "--db", db, "-o", page, "--plotting-library",
                      os.path.join(work, "no-such-plotly.js")], capture_output=True, text=True)
check(bad.returncode == 2 and "no-such-plotly.js" in bad.stderr and open(page, "rb").read() == before
      and not os.path.exists(page + ".partial"),
      f"a missing plotting library is named and the earlier report kept: {bad.stderr.strip()}")
bad = subprocess.run([cavopt, "report", "--db", os.path.join(work, "none.db"), "-o", page],
                     capture_output=True, text=True)
check(bad.returncode == 2 and "none.db" in bad.stderr, f"a missing database is named: {bad.stderr.strip()}")
bad = subprocess.run([cavopt, "report", "--db", db, "--study", "nosuch", "-o", page],
                     capture_output=True, text=True)
check(bad.returncode == 2 and "nosuch" in bad.stderr, f"an unknown study is named: {bad.stderr.strip()}")
one = subprocess.run([cavopt, "report", "--db", db, "--study", "report_small", "-o",
                      os.path.join(work, "one.html")], capture_output=True, text=True)
check(one.returncode == 0 and "1 studies, 10 cases" in one.stderr, f"--study: {one.stderr.strip()}")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
