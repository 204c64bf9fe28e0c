#!/usr/bin/python3
"""scripts/check_footprint.py on footprints whose answers are known.

A database with the tables the script reads (footprint_boundary as the
view's columns, the base case's job and solution), filled with a square
outer footprint and an inner one that is inside it, then one that pokes out
on one ray: the script must pass the first and fail the second, naming the
ray; a target outside the polygon must fail; and the footprint table of
scripts/tables.py has one row per ray.
"""
import os
import sqlite3
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "check_footprint.py")

COLUMNS = ("study, footprint, side, ray, azimuth_deg, state, reachable_range_km, unreachable_range_km,"
           " width_km, downrange_km, crossrange_km, feasible_job_id, other_job_id, other_result,"
           " evaluations, polygon_order")


def make_db(path, inner_far_at_0, outer_result="infeasible"):
    db = sqlite3.connect(path)
    db.executescript(f"""
        CREATE TABLE footprint_boundary ({COLUMNS});
        CREATE TABLE study (study_id INTEGER PRIMARY KEY, name TEXT);
        CREATE TABLE job (job_id INTEGER PRIMARY KEY, target_downrange_km REAL, target_crossrange_km REAL);
        CREATE TABLE study_job (study_id INTEGER, job_id INTEGER);
        CREATE TABLE solution (job_id INTEGER, converged INTEGER, e_pos_m REAL, cost_J REAL);
        INSERT INTO study VALUES (1, 'footprint');
        INSERT INTO job VALUES (1, NULL, NULL);
        INSERT INTO study_job VALUES (1, 1);
        INSERT INTO solution VALUES (1, 1, 0.3, 0.0045);
    """)
    # Rays at -45, 0, 45 deg: the outer reaches 8000 km (not 8100) far and
    # 300 km (not 250) near; the inner reaches 6000 far, 400 near.
    import math
    rows = []
    for name, far, far_out, near, near_out in (("nominal", 8000, 8100, 300, 250),
                                                ("slow", 6000, 6050, 400, 350)):
        for i, az in enumerate((-45.0, 0.0, 45.0)):
            f = inner_far_at_0 if (name == "slow" and az == 0.0) else far
            for side, reach, out in (("far", f, far_out), ("near", near, near_out)):
                b = math.radians(az)
                result = outer_result if name == "nominal" else "infeasible"
                rows.append(("footprint", name, side, i, az, "bracketed", reach, out, abs(out - reach),
                             reach * math.cos(b), -reach * math.sin(b), None, None, result, 8,
                             az if side == "far" else 1000 - az))
    db.executemany(f"INSERT INTO footprint_boundary ({COLUMNS}) VALUES ({','.join('?' * 16)})", rows)
    db.commit()
    db.close()


def run(path, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--db", path, *extra], capture_output=True, text=True)


class CheckFootprint(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_an_inner_footprint_inside_passes_and_one_that_pokes_out_fails(self):
        good = os.path.join(self.tmp.name, "good.db")
        make_db(good, 6000)
        r = run(good)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("PASS thesis target", r.stdout)
        self.assertIn("PASS 'slow''s far boundary inside 'nominal''s", r.stdout)
        bad = os.path.join(self.tmp.name, "bad.db")
        make_db(bad, 8150)  # beyond the 8100 km the nominal was shown not to reach
        r = run(bad)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("FAIL 'slow''s far boundary inside 'nominal''s", r.stdout)
        self.assertIn("far 0 deg: slow reached 8150.0 km, nominal shown not to 8100.0", r.stdout)
        # Within the nominal's bracket (8000, 8100]: no violation, but noted.
        edge = os.path.join(self.tmp.name, "edge.db")
        make_db(edge, 8050)
        r = run(edge)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("reached beyond the outer's reached end: 1", r.stdout)
        # Beyond an end where the nominal's solve only failed: listed, not failed.
        failed = os.path.join(self.tmp.name, "failed.db")
        make_db(failed, 8150, outer_result="failed")
        r = run(failed)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("not shown unreachable): 1 (far 0: slow reached 8150.0, nominal failed at 8100.0)", r.stdout)

    def test_a_target_outside_the_polygon_fails(self):
        good = os.path.join(self.tmp.name, "good.db")
        make_db(good, 6000)
        self.assertEqual(run(good, "--target-km", "9000,0").returncode, 1)
        self.assertEqual(run(good, "--target-km", "5000,1000").returncode, 0)
        self.assertEqual(run(good, "--target-km", "none").returncode, 0)

    def test_left_and_right_are_differenced_per_bearing(self):
        good = os.path.join(self.tmp.name, "good.db")
        make_db(good, 6000)
        out = run(good).stdout
        self.assertIn("  45 | 8000.0 | 8000.0 | 0.0 | 300.0 | 300.0 | 0.0", out)

    def test_the_footprint_table_has_a_row_per_ray(self):
        good = os.path.join(self.tmp.name, "good.db")
        make_db(good, 6000)
        sys.path.insert(0, os.path.join(ROOT, "scripts"))
        import tables
        db = sqlite3.connect(good)
        db.row_factory = sqlite3.Row
        md = tables.footprint_table(db, "footprint")
        rows = [l for l in md.splitlines() if l.startswith("| -45") or l.startswith("| 0 ")
                or l.startswith("| 45")]
        self.assertEqual(len(rows), 6)  # 3 rays x 2 footprints
        self.assertIn("| 0 | 6000.0 | 6050.0 | bracketed (infeasible) |", md)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
