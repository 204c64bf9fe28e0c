#!/usr/bin/env python3
"""`cavopt submit` on a real single-node Slurm cluster (issue 14), started by
the `cluster.start` ctest fixture (tests/cluster/slurm_cluster.sh).

1. The 12-case study submitted as 4 array tasks per wave gives the same
   cases, all converged, with the same seeds, starts and J (1e-9 relative)
   as the same study run locally; a second submit while the study is queued
   is refused (exit 3).
2. One array task cancelled with `scancel` while its worker solves: the
   wave's merge job can never run; submitting again cancels it, merges the
   shards that finished and completes the study, the same as the local run,
   with no start made twice and `PRAGMA integrity_check` ok.

    submit_test.py CAVOPT STUDY WORKDIR
"""
import hashlib
import os
import re
import shutil
import sqlite3
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def job_name(db):
    return "cavopt-" + hashlib.sha256(os.path.abspath(db).encode()).hexdigest()[:10]


def queue(db):
    out = subprocess.run(["squeue", "--noheader", "--name=" + job_name(db), "--format=%i|%T|%r"],
                         check=True, capture_output=True, text=True).stdout
    return [tuple(line.split("|")) for line in out.splitlines() if line.strip()]


def wait(predicate, timeout, what):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if predicate():
            return time.time() - t0
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def submit(cavopt, study, db, expect_rc=0):
    r = subprocess.run([cavopt, "submit", study, "--db", db, "--tasks", "4"], capture_output=True, text=True)
    print(r.stdout + r.stderr, end="")
    assert r.returncode == expect_rc, f"cavopt submit exited {r.returncode}, expected {expect_rc}"
    return r.stdout + r.stderr


def finished_study(db):
    """Waits until the study's jobs have left the queue; the last merge said complete."""
    wait(lambda: not queue(db), 900, "the study's jobs to leave Slurm's queue")
    folder = db + ".slurm"
    waves = sorted(int(m.group(1)) for m in (re.match(r"wave-(\d+)$", n) for n in os.listdir(folder)) if m)
    last = open(os.path.join(folder, f"wave-{waves[-1]}", "merge.out")).read()
    assert "The study is complete" in last, f"the last wave's merge says:\n{last}"
    return waves


def compare(a, b):
    r = subprocess.run([sys.executable, os.path.join(HERE, "compare_runs.py"), a, b, "--rtol", "1e-9"],
                       capture_output=True, text=True)
    print(r.stdout, end="")
    assert r.returncode == 0, "the sharded run differs from the local run"


def shard_worker():
    """A shard's worker process that is solving, in a wave of two tasks or
    more: (pid, array job id, array task id, tasks in the array), or None."""
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            argv = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
            if b"worker" not in argv or not any(b"cavopt-shard-" in a for a in argv):
                continue
            env = dict(e.split(b"=", 1) for e in open(f"/proc/{pid}/environ", "rb").read().split(b"\0") if b"=" in e)
            count = int(env[b"SLURM_ARRAY_TASK_COUNT"])
            if count >= 2:
                return int(pid), env[b"SLURM_ARRAY_JOB_ID"].decode(), int(env[b"SLURM_ARRAY_TASK_ID"]), count
        except (OSError, ValueError, KeyError):
            continue
    return None


def main():
    cavopt, study, work = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    if os.geteuid() != 0:
        print("needs root (a Slurm cluster of its own)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    local = os.path.join(work, "local.db")
    subprocess.run([cavopt, "run", study, "--db", local, "--quiet"], check=True)

    # 1. The whole study on the cluster, against the local run.
    db = os.path.join(work, "cluster.db")
    t0 = time.time()
    out = submit(cavopt, study, db)
    assert "Submitted wave 1" in out
    again = submit(cavopt, study, db, expect_rc=3)
    assert "in Slurm's queue already" in again
    waves = finished_study(db)
    print(f"cluster run: {len(waves)} waves in {time.time() - t0:.1f} s")
    assert len(waves) >= 3, "the study should take several waves (chains cross shards; polishing rounds)"
    compare(local, db)
    status = subprocess.run([cavopt, "status", "--db", db], capture_output=True, text=True, check=True).stdout
    assert f"cluster: {len(waves)} wave(s) submitted" in status, status
    assert "in Slurm's queue: none" in status, status

    # 2. One array task cancelled mid-solve, then the study submitted again.
    db2 = os.path.join(work, "cancelled.db")
    submit(cavopt, study, db2)

    def stuck():
        q = queue(db2)
        return len(q) == 1 and q[0][1] == "PENDING" and "DependencyNeverSatisfied" in q[0][2]
    for _ in range(5):  # a task can end between being seen solving and the scancel: try a later wave
        wait(lambda: shard_worker() is not None, 300, "a shard's worker to be solving in a wave of 2 tasks or more")
        pid, array, task, count = shard_worker()
        print(f"cancelling array task {array}_{task} (of {count}) while its worker {pid} solves")
        subprocess.run(["scancel", f"{array}_{task}"])
        try:
            wait(stuck, 60, "the wave's merge job to wait on a dependency that cannot be met")
            break
        except AssertionError:
            print("the task had finished; trying a later wave")
    else:
        raise AssertionError("no array task could be cancelled mid-solve")
    published = [n for w in os.listdir(db2 + ".slurm") for n in os.listdir(os.path.join(db2 + ".slurm", w))
                 if re.match(r"shard-\d+\.db$", n)]
    assert len(published) == count - 1, f"{published}: the cancelled task published its shard, or another did not"
    out = submit(cavopt, study, db2)
    assert "cancelling job" in out and f"merged {count - 1} shard(s)" in out, out
    finished_study(db2)
    compare(local, db2)
    con = sqlite3.connect(db2)
    dup = con.execute("SELECT count(*) FROM (SELECT job_id, round, start, seed_job_id, seed_attempt, count(*) n"
                      " FROM attempt GROUP BY 1, 2, 3, 4, 5 HAVING n > 1)").fetchone()[0]
    assert dup == 0, f"{dup} start(s) made twice"
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    print("cluster tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
