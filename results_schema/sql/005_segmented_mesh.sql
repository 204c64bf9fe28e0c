-- cavopt results store, schema version 5: the segmented LGL mesh and its
-- refinement (issue 12). Rows written before it are single-segment solutions
-- of the thesis's transcription: one segment, no zero mode, no estimate.

ALTER TABLE job ADD COLUMN mesh TEXT NOT NULL DEFAULT 'fixed';
ALTER TABLE job ADD COLUMN segments INTEGER NOT NULL DEFAULT 1;
ALTER TABLE job ADD COLUMN mesh_tolerance REAL NOT NULL DEFAULT 1e-05;
ALTER TABLE job ADD COLUMN mesh_max_passes INTEGER NOT NULL DEFAULT 12;
ALTER TABLE job ADD COLUMN mesh_min_degree INTEGER NOT NULL DEFAULT 4;
ALTER TABLE job ADD COLUMN mesh_max_degree INTEGER NOT NULL DEFAULT 10;

ALTER TABLE solution ADD COLUMN segments INTEGER NOT NULL DEFAULT 1;  -- of the final mesh
ALTER TABLE solution ADD COLUMN zero_mode INTEGER NOT NULL DEFAULT 0;
ALTER TABLE solution ADD COLUMN mesh_max_error REAL;         -- largest segment error estimate
ALTER TABLE solution ADD COLUMN mesh_tolerance_met INTEGER;  -- 1 for a fixed mesh
ALTER TABLE solution ADD COLUMN mesh_passes INTEGER NOT NULL DEFAULT 1;
ALTER TABLE solution ADD COLUMN mesh_nodes INTEGER;          -- of the final mesh

-- Which segment a node belongs to (a shared node: the earlier one).
ALTER TABLE node ADD COLUMN segment REAL NOT NULL DEFAULT 0;

-- The final mesh of a solution, one row per segment.
CREATE TABLE mesh_segment (
  job_id       INTEGER NOT NULL REFERENCES solution (job_id) ON DELETE CASCADE,
  segment      INTEGER NOT NULL,
  break_start  REAL NOT NULL,     -- fractions of tf (exact: the mesh is rebuilt from them)
  break_end    REAL NOT NULL,
  t_start_s    REAL NOT NULL,
  t_end_s      REAL NOT NULL,
  degree       INTEGER NOT NULL,  -- N: N + 1 nodes, the first shared with the segment before
  first_node   INTEGER NOT NULL,  -- node.k of its first node
  max_error    REAL,              -- the estimate of mesh_error.hpp
  PRIMARY KEY (job_id, segment)
) WITHOUT ROWID;

-- Every solve of the refinement loop (pass 0: the starting mesh).
CREATE TABLE mesh_pass (
  job_id        INTEGER NOT NULL REFERENCES solution (job_id) ON DELETE CASCADE,
  pass          INTEGER NOT NULL,
  segments      INTEGER NOT NULL,
  nodes         INTEGER NOT NULL,
  status        TEXT NOT NULL,
  iterations    INTEGER NOT NULL,
  seconds       REAL NOT NULL,
  cost_J        REAL,
  max_error     REAL,
  breaks_json   TEXT NOT NULL,    -- the pass's mesh: K + 1 fractions of tf
  degrees_json  TEXT NOT NULL,    -- and K degrees
  PRIMARY KEY (job_id, pass)
) WITHOUT ROWID;

-- Older rows: the final mesh is the job's own single segment.
UPDATE solution SET mesh_nodes = (SELECT nodes FROM job WHERE job.job_id = solution.job_id);

-- The summaries gain the mesh: its kind, final segments, nodes and estimate.
DROP VIEW study_summary;
DROP VIEW solution_summary;
CREATE VIEW solution_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.attempts, j.seed_job_id,
       j.nodes, j.k1, j.k2, j.k3, j.q_min_kpa, j.heat_load_max_mj_m2, j.ld_max, j.branch,
       s.converged, s.status, s.cost_J, s.term1, s.term2, s.term3, s.total, s.tf_s,
       s.alpha_max_deg, s.heat_load_mj_m2, s.max_crosstrack_km, s.max_q_kpa, s.min_q_kpa,
       s.max_accel_g, s.max_heat_rate_w_m2, s.iterations, s.total_iterations,
       s.solve_seconds, s.total_seconds, s.max_violation, s.e_pos_m, s.e_speed_mps,
       s.ipopt_status, j.wall_seconds, j.case_hash, j.mode,
       j.mesh, s.segments, s.mesh_nodes, s.mesh_max_error, s.mesh_tolerance_met, s.mesh_passes
FROM job j JOIN solution s USING (job_id);
CREATE VIEW study_summary AS
SELECT st.name AS study, sj.position, ss.*
FROM study st JOIN study_job sj USING (study_id) JOIN solution_summary ss USING (job_id);

CREATE VIEW mesh_summary AS
SELECT j.job_id, j.label, j.mesh, j.nodes AS start_nodes, j.segments AS start_segments,
       j.mesh_tolerance, s.segments, s.mesh_nodes, s.mesh_passes, s.mesh_max_error,
       s.mesh_tolerance_met, s.cost_J, s.e_pos_m, s.total_seconds
FROM job j JOIN solution s USING (job_id);
