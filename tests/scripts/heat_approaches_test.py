#!/usr/bin/python3
"""scripts/tables.py's heat_approaches on a frontier whose approaches are known.

A database with the tables it reads (design_search_step, job, attempt,
solution): one frontier point whose cases are a verdict at 950 MJ/m^2 (the
approach 1.469 above), a verdict at 800 (150.146 above), a case solved from
its closest approach at 962.5 (11.047 below), a start with no approach, and
another point's verdict. The point's approaches are those three loads, and
no other point's.
"""
import os
import sqlite3
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import tables  # noqa: E402

VERDICT = ("not converged: infeasible (closest approach {:.3f} MJ/m^2 of heat load above Q_max (Q in the"
           " cost, its limit dropped: converged; the solve at the limit ended infeasible))")
FROM = ("Solve_Succeeded (from the closest approach, {:.3f} MJ/m^2 of heat load below Q_max, after the"
        " solve at the limit ended max_iterations)")


class HeatApproaches(unittest.TestCase):
    def test_a_points_approaches_are_its_cases_verdicts_and_solves(self):
        with tempfile.TemporaryDirectory() as d:
            db = sqlite3.connect(os.path.join(d, "t.db"))
            db.row_factory = sqlite3.Row
            db.executescript("""
                CREATE TABLE design_search_step (study_id INTEGER, name TEXT, frontier_position INTEGER,
                                                 job_id INTEGER);
                CREATE TABLE job (job_id INTEGER PRIMARY KEY, heat_load_max_mj_m2 REAL);
                CREATE TABLE attempt (job_id INTEGER, attempt INTEGER, reason TEXT);
                CREATE TABLE solution (job_id INTEGER, ipopt_status TEXT);
            """)
            for job, limit, position in [(1, 950.0, 0), (2, 800.0, 0), (3, 962.5, 0), (4, 1000.0, 0),
                                         (5, 1100.0, 1)]:
                db.execute("INSERT INTO job VALUES (?, ?)", (job, limit))
                db.execute("INSERT INTO design_search_step VALUES (1, 'f', ?, ?)", (position, job))
            db.execute("INSERT INTO attempt VALUES (1, 1, ?)", (VERDICT.format(1.469),))
            db.execute("INSERT INTO attempt VALUES (1, 2, ?)", (VERDICT.format(26.454),))
            db.execute("INSERT INTO attempt VALUES (2, 1, ?)", (VERDICT.format(150.146),))
            db.execute("INSERT INTO attempt VALUES (3, 1, NULL)")
            db.execute("INSERT INTO solution VALUES (3, ?)", (FROM.format(11.047),))
            db.execute("INSERT INTO attempt VALUES (4, 1, 'not converged: max_iterations')")
            db.execute("INSERT INTO attempt VALUES (5, 1, ?)", (VERDICT.format(3.0),))
            got = tables.heat_approaches(db, 1, "f", 0)
            want = [(800.0, 950.146), (950.0, 951.469), (950.0, 976.454), (962.5, 951.453)]
            self.assertEqual(len(got), len(want), got)
            for (gl, gq), (wl, wq) in zip(got, want):
                self.assertEqual(gl, wl)
                self.assertAlmostEqual(gq, wq, places=6)
            self.assertEqual([q for _, q in tables.heat_approaches(db, 1, "f", 1)], [1103.0])
            self.assertEqual(tables.heat_approaches(db, 1, "g", 0), [])


if __name__ == "__main__":
    unittest.main()
