-- Schema v11: solutions imported as starts (issue 34). A case also starts
-- from a stored solution of the same problem (every case parameter but the
-- mesh's and the solver's equal): from a database its study names
-- (seeds_from), or, for an adaptive case, from another mesh in this one. The
-- solution is copied here once, with its origin, so that the start it gives
-- stays a function of what was imported whatever becomes of its source; its
-- key is the source attempt's uid, the same in every copy of that database.
CREATE TABLE imported_point (
  uid              TEXT PRIMARY KEY,  -- the source attempt's uid
  source_file      TEXT NOT NULL,     -- the database it came from, absolute
  source_job_id    INTEGER NOT NULL,  -- there
  source_attempt   INTEGER NOT NULL,
  source_case_hash TEXT NOT NULL,
  problem_hash     TEXT NOT NULL,     -- the case without its mesh and solver keys
  spec_json        TEXT NOT NULL,     -- the source case
  cost_J           REAL NOT NULL,
  tf_s             REAL,
  x                BLOB NOT NULL,
  lambda           BLOB NOT NULL,
  z_lower          BLOB NOT NULL,
  z_upper          BLOB NOT NULL,
  breaks_json      TEXT NOT NULL,
  degrees_json     TEXT NOT NULL,
  zero_mode        INTEGER NOT NULL,
  scheme           TEXT NOT NULL,
  layout           INTEGER NOT NULL,
  imported_at      TEXT NOT NULL
) WITHOUT ROWID;
CREATE INDEX imported_point_problem ON imported_point (problem_hash);

-- Which imported solution an attempt started from (start = 'imported').
ALTER TABLE attempt ADD COLUMN seed_import TEXT REFERENCES imported_point (uid);

-- Every attempt with what it started from and what it found; an imported
-- start is warm, and names its origin.
DROP VIEW attempt_summary;
CREATE VIEW attempt_summary AS
SELECT a.job_id, j.label, a.attempt, a.seed_job_id,
       CASE WHEN a.seed_job_id IS NULL AND a.seed_import IS NULL THEN 'cold' ELSE 'warm' END AS start,
       a.outcome, a.reason, a.iterations, a.wall_seconds, a.ipopt_log,
       a.round, coalesce(a.start, CASE WHEN a.seed_job_id IS NULL THEN 'guess' ELSE 'neighbour' END)
         AS start_kind, a.seed_attempt, a.cost_J, a.tf_s, a.converged, a.kept,
       a.seed_import, i.source_file AS seed_import_file, i.source_job_id AS seed_import_job,
       i.cost_J AS seed_import_J
FROM attempt a JOIN job j USING (job_id) LEFT JOIN imported_point i ON i.uid = a.seed_import;

-- How a refinement pass started when not from the pass before: a damped
-- step after a failed pass (issue 34; NULL = from the pass before).
ALTER TABLE mesh_pass ADD COLUMN start TEXT;
