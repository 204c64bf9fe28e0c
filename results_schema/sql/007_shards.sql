-- Schema v7: shards (issue 14). A study run in pieces (Slurm array tasks,
-- or several workstations) is merged into one database; each attempt and
-- run carries an identity that survives the copy, so that merging a shard
-- twice adds nothing.
ALTER TABLE attempt ADD COLUMN uid TEXT;
UPDATE attempt SET uid = lower(hex(randomblob(16)));
CREATE UNIQUE INDEX attempt_uid ON attempt (uid);

ALTER TABLE run ADD COLUMN uid TEXT;
UPDATE run SET uid = lower(hex(randomblob(16)));
CREATE UNIQUE INDEX run_uid ON run (uid);
-- Which shard a run was (1-based index of the count), NULL for a whole run.
ALTER TABLE run ADD COLUMN shard INTEGER;
ALTER TABLE run ADD COLUMN shard_count INTEGER;

-- One row per shard merged into this database.
CREATE TABLE shard_merge (
  merge_id             INTEGER PRIMARY KEY,
  source_path          TEXT NOT NULL,
  merged_at            TEXT NOT NULL,   -- ISO 8601 UTC
  jobs_added           INTEGER NOT NULL,
  attempts_added       INTEGER NOT NULL,
  attempts_present     INTEGER NOT NULL,  -- already here (merged before, or copied)
  solutions_added      INTEGER NOT NULL,
  solutions_replaced   INTEGER NOT NULL,  -- by the shard's better converged one
  solutions_kept       INTEGER NOT NULL   -- the shard's was not better
);
