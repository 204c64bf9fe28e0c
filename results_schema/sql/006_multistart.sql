-- cavopt results store, schema version 6: every case at its best known
-- optimum (issue 13). A case is solved from several starts in rounds: round 1
-- from its planned neighbour and the program's own guesses, later rounds
-- (polishing) from its neighbours' solutions; every converged attempt's J, tf
-- and seed are kept, `solution` holds the best. Attempts written before this
-- version have no round (NULL): they are not part of any plan.

ALTER TABLE attempt ADD COLUMN study_id INTEGER REFERENCES study (study_id);  -- whose plan
ALTER TABLE attempt ADD COLUMN round INTEGER;       -- 1 = first solve, 2... = polishing
ALTER TABLE attempt ADD COLUMN start TEXT;          -- 'neighbour', 'guess' or a guess variant
ALTER TABLE attempt ADD COLUMN seed_attempt INTEGER;  -- which solution of the seed job
ALTER TABLE attempt ADD COLUMN cost_J REAL;         -- of a solve that ran (converged or not)
ALTER TABLE attempt ADD COLUMN tf_s REAL;
ALTER TABLE attempt ADD COLUMN converged INTEGER;   -- the solve's own verdict
ALTER TABLE attempt ADD COLUMN kept INTEGER NOT NULL DEFAULT 0;  -- it became the solution

-- The NLP point of every solution a job has had (each attempt that was kept),
-- so that a later start can name exactly which solution of a neighbour it
-- began from, whatever that neighbour found since. The job's current one is
-- also in nlp_point.
CREATE TABLE attempt_point (
  job_id       INTEGER NOT NULL REFERENCES job (job_id) ON DELETE CASCADE,
  attempt      INTEGER NOT NULL,
  x            BLOB NOT NULL,
  lambda       BLOB NOT NULL,
  z_lower      BLOB NOT NULL,
  z_upper      BLOB NOT NULL,
  breaks_json  TEXT NOT NULL,   -- its mesh: K + 1 fractions of tf
  degrees_json TEXT NOT NULL,   -- K degrees
  zero_mode    INTEGER NOT NULL,
  PRIMARY KEY (job_id, attempt)
) WITHOUT ROWID;

-- After polishing: 'fixed_point' (every neighbour's final solution was tried
-- as a start and none is better), 'pass_limit' (polishing stopped at its
-- pass limit first), 'not_polished' (a cold study, or polishing off).
ALTER TABLE job ADD COLUMN optimum_check TEXT;

-- The converged attempts of each case, its distinct local optima (J values
-- more than 1e-6 apart, relative, count as distinct) and their spread.
CREATE VIEW case_optima AS
WITH conv AS (
  SELECT a.job_id, a.cost_J, a.tf_s FROM attempt a WHERE a.converged = 1 AND a.cost_J IS NOT NULL
), ranked AS (
  SELECT job_id, cost_J, tf_s,
         lag(cost_J) OVER (PARTITION BY job_id ORDER BY cost_J) AS prev_J
  FROM conv
)
SELECT j.job_id, j.label, j.optimum_check,
       count(*) AS converged_attempts,
       sum(prev_J IS NULL OR cost_J > prev_J * (1 + 1e-6)) AS distinct_optima,
       min(cost_J) AS best_J, max(cost_J) AS worst_J,
       (max(cost_J) - min(cost_J)) / min(cost_J) AS J_spread,
       (SELECT s.cost_J FROM solution s WHERE s.job_id = j.job_id) AS solution_J
FROM ranked JOIN job j USING (job_id)
GROUP BY j.job_id;

-- Every attempt with what it started from and what it found.
DROP VIEW attempt_summary;
CREATE VIEW attempt_summary AS
SELECT a.job_id, j.label, a.attempt, a.seed_job_id,
       CASE WHEN a.seed_job_id IS NULL THEN 'cold' ELSE 'warm' END AS start,
       a.outcome, a.reason, a.iterations, a.wall_seconds, a.ipopt_log,
       a.round, coalesce(a.start, CASE WHEN a.seed_job_id IS NULL THEN 'guess' ELSE 'neighbour' END)
         AS start_kind, a.seed_attempt, a.cost_J, a.tf_s, a.converged, a.kept
FROM attempt a JOIN job j USING (job_id);
