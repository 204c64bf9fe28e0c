-- cavopt results store, schema version 2: what the sweep engine records.

-- Every try at a job: which seed it started from, how it ended, where its
-- Ipopt log is. A job's attempts are numbered 1, 2, ... (job.attempts is the last).
CREATE TABLE attempt (
  job_id       INTEGER NOT NULL REFERENCES job (job_id) ON DELETE CASCADE,
  attempt      INTEGER NOT NULL,
  seed_job_id  INTEGER REFERENCES job (job_id),   -- NULL = the program's own guess
  started_at   TEXT NOT NULL,
  finished_at  TEXT,
  outcome      TEXT NOT NULL DEFAULT 'running'
               CHECK (outcome IN ('running', 'converged', 'not_converged', 'crashed',
                                  'timeout', 'interrupted')),
  reason       TEXT,
  iterations   INTEGER,                          -- all continuation rungs
  wall_seconds REAL,
  ipopt_log    TEXT,                             -- file, relative to the database's folder
  PRIMARY KEY (job_id, attempt)
) WITHOUT ROWID;

-- The seed the planner chose before the run (the actual one is job.seed_job_id).
ALTER TABLE job ADD COLUMN planned_seed_job_id INTEGER REFERENCES job (job_id);

-- One row per `cavopt run` invocation.
CREATE TABLE run (
  run_id      INTEGER PRIMARY KEY,
  study_id    INTEGER REFERENCES study (study_id),
  started_at  TEXT NOT NULL,
  finished_at TEXT,
  workers     INTEGER NOT NULL,
  outcome     TEXT NOT NULL DEFAULT 'running'
              CHECK (outcome IN ('running', 'finished', 'interrupted', 'aborted')),
  jobs_done   INTEGER NOT NULL DEFAULT 0,
  jobs_failed INTEGER NOT NULL DEFAULT 0
);

-- Warm against cold: the iterations and time of each successful attempt.
CREATE VIEW attempt_summary AS
SELECT a.job_id, j.label, a.attempt, a.seed_job_id,
       CASE WHEN a.seed_job_id IS NULL THEN 'cold' ELSE 'warm' END AS start,
       a.outcome, a.reason, a.iterations, a.wall_seconds, a.ipopt_log
FROM attempt a JOIN job j USING (job_id);
