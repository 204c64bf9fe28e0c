#!/usr/bin/python3
"""The report scripts regenerate their tables and figures from a real run.

Runs a small study (6 cases at N = 30) into a fresh database, then
scripts/tables.py and scripts/figures.py on it, and checks what they wrote.
Usage: report_scripts_test.py CAVOPT_BINARY STUDY_FILE
"""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CAVOPT, STUDY = sys.argv[1], sys.argv[2]


class ReportScripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.db = os.path.join(cls.tmp.name, "r.db")
        subprocess.run([CAVOPT, "run", STUDY, "--db", cls.db, "--quiet"], check=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_tables_have_one_row_per_case_and_the_listed_columns(self):
        md = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "tables.py"),
                             "--db", self.db], check=True, capture_output=True, text=True).stdout
        self.assertIn("### Study `small`", md)
        lines = [l for l in md.splitlines() if l.startswith("|")]
        header = [c.strip() for c in lines[0].strip("|").split("|")]
        # The swept parameters first, then the results of the thesis's tables.
        self.assertEqual(header[:2], ["k3", "q_min [kPa]"])
        for name in ["J", "Term1", "Term2", "Term3", "α_max [deg]", "Total", "tf [s]",
                     "Q [MJ/m²]", "max crosstrack [km]", "iterations", "solve [s]"]:
            self.assertIn(name, header)
        self.assertTrue(set(lines[1]) <= set("|-:"))
        rows = lines[2:]
        self.assertEqual(len(rows), 6)
        for r in rows:
            cells = [c.strip() for c in r.strip("|").split("|")]
            self.assertEqual(len(cells), len(header))
            self.assertGreater(float(cells[header.index("J")]), 0.0)
        # The values are the database's.
        import sqlite3
        db = sqlite3.connect(self.db)
        j = db.execute("SELECT cost_J FROM study_summary WHERE study = 'small'"
                       " ORDER BY position LIMIT 1").fetchone()[0]
        first = [c.strip() for c in rows[0].strip("|").split("|")]
        self.assertAlmostEqual(float(first[header.index("J")]), j, delta=1e-5 * j)

    def test_figures_are_written_for_every_kind(self):
        out = os.path.join(self.tmp.name, "fig")
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "figures.py"), "--db",
                        self.db, "--out", out, "--cavopt", CAVOPT], check=True,
                       capture_output=True)
        for kind in ["altitude_vs_energy", "altitude_q_vs_time", "crosstrack_vs_downtrack",
                     "speed_vs_time", "controls_vs_time", "heating_vs_time", "cost"]:
            path = os.path.join(out, f"small_{kind}.png")
            self.assertTrue(os.path.exists(path), path)
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertGreater(os.path.getsize(path), 10000)
        self.assertTrue(os.path.exists(os.path.join(out, "csv", "small_samples.csv")))

    def test_a_one_parameter_sweep_gets_its_sensitivity_table(self):
        """dJ/dp of each case against the neighbours' secant (issue 15), on
        three q_min cases at N = 25; the secant is recomputed here from J."""
        study = os.path.join(self.tmp.name, "line.toml")
        with open(study, "w") as f:
            f.write('[study]\nname = "line"\n[base]\nnodes = 25\n'
                    '[[sweep]]\nkind = "grid"\nq_min_kpa = [11.97, 15.0, 18.0]\n')
        db = os.path.join(self.tmp.name, "line.db")
        subprocess.run([CAVOPT, "run", study, "--db", db, "--quiet"], check=True)
        md = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "tables.py"),
                             "--db", db], check=True, capture_output=True, text=True).stdout
        self.assertIn("#### Sensitivities of `line`", md)
        table = md.split("#### Sensitivities of `line`")[1]
        lines = [l for l in table.splitlines() if l.startswith("|")]
        header = [c.strip() for c in lines[0].strip("|").split("|")]
        self.assertEqual(header[:5], ["q_min [kPa]", "J", "dJ/dp", "neighbours' secant", "ratio"])
        rows = [[c.strip() for c in l.strip("|").split("|")] for l in lines[2:]]
        self.assertEqual(len(rows), 3)
        q = [float(r[0]) for r in rows]
        j = [float(r[1]) for r in rows]
        # From the printed J (6 digits) and secant (4 digits): 0.5 % is their precision.
        self.assertAlmostEqual(float(rows[1][3]), (j[2] - j[0]) / (q[2] - q[0]),
                               delta=5e-3 * abs(j[2] - j[0]) / (q[2] - q[0]))
        for r in rows:
            self.assertNotEqual(r[2], "—")  # every case has its dJ/dp
            self.assertIn(r[7], ("pass", "fail"))

    def test_compare_runs_names_the_cases_that_moved(self):
        import shutil
        import sqlite3
        script = os.path.join(ROOT, "scripts", "compare_runs.py")
        same = subprocess.run([sys.executable, script, "--db", self.db, "--db", self.db],
                              capture_output=True, text=True)
        self.assertEqual(same.returncode, 0, same.stdout + same.stderr)
        self.assertIn("0 of 6 cases differ", same.stdout)
        # A copy with one case's J 1e-5 higher: that case, and only it, moved.
        other = os.path.join(self.tmp.name, "other.db")
        shutil.copy(self.db, other)
        with sqlite3.connect(other) as db:
            (job,) = db.execute("SELECT min(job_id) FROM solution").fetchone()
            db.execute("UPDATE solution SET cost_J = cost_J * (1 + 1e-5) WHERE job_id = ?", (job,))
        moved = subprocess.run([sys.executable, script, "--db", self.db, "--db", other],
                               capture_output=True, text=True)
        self.assertEqual(moved.returncode, 1, moved.stdout + moved.stderr)
        self.assertIn("1 of 6 cases differ", moved.stdout)
        self.assertEqual(moved.stdout.count("  moved"), 1)
        loose = subprocess.run([sys.executable, script, "--db", self.db, "--db", other,
                                "--rel", "1e-4"], capture_output=True, text=True)
        self.assertEqual(loose.returncode, 0, loose.stdout)

    def test_compare_solvers_matches_cases_across_solvers_and_sums_the_attempts(self):
        import shutil
        import sqlite3
        script = os.path.join(ROOT, "scripts", "compare_solvers.py")
        # The same run as if solved with ours: the labels (and hashes) say
        # the solver; one case's J 1e-3 lower.
        other = os.path.join(self.tmp.name, "solver.db")
        shutil.copy(self.db, other)
        with sqlite3.connect(other) as db:
            db.execute("UPDATE job SET label = label || ' linear_solver=cavopt',"
                       " linear_solver = 'cavopt'")
            (job,) = db.execute("SELECT min(job_id) FROM solution").fetchone()
            db.execute("UPDATE solution SET cost_J = cost_J * (1 - 1e-3) WHERE job_id = ?", (job,))
            its, secs = db.execute("SELECT SUM(iterations), SUM(wall_seconds) FROM attempt"
                                   " WHERE job_id = ?", (job,)).fetchone()
        out = subprocess.run([sys.executable, script, "--db", other, "--db", self.db],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)
        rows = [[c.strip() for c in l.strip("|").split("|")]
                for l in out.stdout.splitlines() if l.startswith("|")]
        self.assertEqual(rows[0][1:3], ["J (cavopt)", "J (mumps)"])
        self.assertEqual(len(rows), 2 + 6 + 1)  # header, rule, cases, sum
        self.assertEqual([r[3] for r in rows[2:8]].count("+0.0e+00"), 5)
        first = rows[2]
        self.assertEqual(first[3], "-1.0e-03")
        self.assertEqual(int(first[4]), its)
        self.assertEqual(int(first[5]), its)
        self.assertAlmostEqual(float(first[6]), secs, delta=0.05)
        total = sum(int(r[5]) for r in rows[2:8])
        self.assertEqual(int(rows[-1][5]), total)
        # A case one run lacks is named, and the exit says so.
        with sqlite3.connect(other) as db:
            db.execute("DELETE FROM job WHERE job_id = (SELECT max(job_id) FROM job)")
        gone = subprocess.run([sys.executable, script, "--db", other, "--db", self.db],
                              capture_output=True, text=True)
        self.assertEqual(gone.returncode, 1, gone.stdout)
        self.assertIn("| missing |", gone.stdout)

    def _doc_repo(self, factor):
        """A git checkout holding studies/small.toml and two versions of a
        docs/results.md with its table: first with the first case's J times
        `factor`, then as this run printed it."""
        import shutil
        repo = tempfile.mkdtemp(dir=self.tmp.name)
        os.makedirs(os.path.join(repo, "studies"))
        os.makedirs(os.path.join(repo, "docs"))
        shutil.copy(STUDY, os.path.join(repo, "studies", "small.toml"))
        md = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "tables.py"),
                             "--db", self.db], check=True, capture_output=True, text=True).stdout
        table = [l for l in md.split("### Study `small`")[1].splitlines() if l.startswith("|")]
        header = [c.strip() for c in table[0].strip("|").split("|")]
        first = [c.strip() for c in table[2].strip("|").split("|")]
        first[header.index("J")] = f"{float(first[header.index('J')]) * factor:.6g}"
        edited = table[:2] + ["| " + " | ".join(first) + " |"] + table[3:]
        git = ["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@example.org"]
        subprocess.run(git + ["init", "-q"], check=True)
        shas = []
        for lines in (edited, table):
            with open(os.path.join(repo, "docs", "results.md"), "w") as f:
                f.write("## Small (`studies/small.toml`)\n\n" + "\n".join(lines) + "\n")
            subprocess.run(git + ["add", "-A"], check=True)
            subprocess.run(git + ["commit", "-q", "-m", "v"], check=True)
            shas.append(subprocess.run(git + ["rev-parse", "--short", "HEAD"], check=True,
                                       capture_output=True, text=True).stdout.strip())
        return repo, shas, " ".join(first[:header.index("J")])

    def _best_known(self, repo):
        return subprocess.run(
            [sys.executable, os.path.join(ROOT, "scripts", "check_best_known.py"), "--root", repo,
             "--doc", os.path.join(repo, "docs", "results.md"), "--db", self.db],
            capture_output=True, text=True)

    def test_best_known_flags_a_case_above_what_an_earlier_version_printed(self):
        """Issue 13: a case whose J is above the lowest J any committed
        version of the document printed fails the check, naming the case and
        the commit; higher J in the history, or no history, pass."""
        repo, shas, case = self._doc_repo(0.99)
        lower = self._best_known(repo)
        self.assertEqual(lower.returncode, 1, lower.stdout + lower.stderr)
        self.assertIn(f"small: {case}: J ", lower.stdout)
        self.assertIn(f"printed at {shas[0]}", lower.stdout)
        self.assertIn("2 versions, 6 cases checked, 1 above", lower.stdout)
        repo, _, _ = self._doc_repo(1.01)
        higher = self._best_known(repo)
        self.assertEqual(higher.returncode, 0, higher.stdout + higher.stderr)
        self.assertIn("2 versions, 6 cases checked, 0 above", higher.stdout)
        import shutil
        shutil.rmtree(os.path.join(repo, ".git"))
        none = self._best_known(repo)
        self.assertEqual(none.returncode, 0, none.stdout + none.stderr)
        self.assertIn("no git history", none.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]])
