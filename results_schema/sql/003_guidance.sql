-- cavopt results store, schema version 3: closed-loop guidance (spec §10,
-- thesis Chapter 6). A guidance job is a job with mode = 'guidance'; its
-- `solution` and `node` rows are the initial plan (the predicted
-- trajectory), these tables the flight.

ALTER TABLE job ADD COLUMN mode TEXT NOT NULL DEFAULT 'optimize';
ALTER TABLE job ADD COLUMN guidance_cycle_s REAL NOT NULL DEFAULT 10.0;
ALTER TABLE job ADD COLUMN guidance_step_s REAL NOT NULL DEFAULT 1.0;
ALTER TABLE job ADD COLUMN speed_window_mps REAL NOT NULL DEFAULT 0.0;
ALTER TABLE job ADD COLUMN mass_offset REAL NOT NULL DEFAULT 0.0;
ALTER TABLE job ADD COLUMN ld_offset REAL NOT NULL DEFAULT 0.0;
ALTER TABLE job ADD COLUMN density_offset REAL NOT NULL DEFAULT 0.0;
ALTER TABLE job ADD COLUMN resolve_retries INTEGER NOT NULL DEFAULT 0;

-- One closed-loop flight.
CREATE TABLE guidance_run (
  job_id             INTEGER PRIMARY KEY REFERENCES job (job_id) ON DELETE CASCADE,
  mass_offset        REAL NOT NULL,     -- the dispersion flown (fractions, 0.01 = +1 %)
  ld_offset          REAL NOT NULL,
  density_offset     REAL NOT NULL,
  speed_window_mps   REAL NOT NULL,
  impacted           INTEGER NOT NULL,
  impact_time_s      REAL,
  e_pos_m            REAL,              -- |r(impact) - r_f|
  e_speed_mps        REAL,              -- | |v(impact)| - V_f |
  downtrack_miss_km  REAL,              -- impact minus target, along and across track
  crosstrack_miss_km REAL,
  t_closed_loop_s    REAL,              -- T_CL: the last converged re-solve
  t_open_loop_s      REAL,              -- T_OL: impact - T_CL
  dtf_s              REAL,              -- dTf: actual - predicted final time
  predicted_tf_s     REAL,
  initial_tf_s       REAL,
  cycles             INTEGER NOT NULL,  -- re-solves made
  converged_cycles   INTEGER NOT NULL,
  median_solve_s     REAL,
  max_solve_s        REAL,
  real_time_margin   REAL               -- cycle length / max_solve_s
);

-- Every re-solve: when, from which true state, how it went.
CREATE TABLE guidance_cycle (
  job_id         INTEGER NOT NULL REFERENCES guidance_run (job_id) ON DELETE CASCADE,
  cycle          INTEGER NOT NULL,
  t_s            REAL NOT NULL,
  x_m            REAL, y_m REAL, z_m REAL,
  vx_mps         REAL, vy_mps REAL, vz_mps REAL,
  alpha_deg      REAL, sigma_deg REAL,
  altitude_km    REAL,
  status         TEXT NOT NULL,
  iterations     INTEGER NOT NULL,
  solve_seconds  REAL NOT NULL,
  predicted_tf_s REAL,                  -- NULL when the re-solve failed
  PRIMARY KEY (job_id, cycle)
) WITHOUT ROWID;

-- The true (flown) trajectory at the environment's step.
CREATE TABLE guidance_sample (
  job_id        INTEGER NOT NULL REFERENCES guidance_run (job_id) ON DELETE CASCADE,
  i             INTEGER NOT NULL,
  t_s           REAL NOT NULL,
  x_m           REAL, y_m REAL, z_m REAL,
  vx_mps        REAL, vy_mps REAL, vz_mps REAL,
  alpha_deg     REAL, sigma_deg REAL,
  altitude_km   REAL, speed_mps REAL,
  downtrack_km  REAL, crosstrack_km REAL,
  PRIMARY KEY (job_id, i)
) WITHOUT ROWID;

-- One row per flight with its case.
CREATE VIEW guidance_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.nodes, j.guidance_cycle_s,
       g.mass_offset, g.ld_offset, g.density_offset, g.speed_window_mps,
       g.impacted, g.e_pos_m, g.e_speed_mps, g.downtrack_miss_km, g.crosstrack_miss_km,
       g.t_closed_loop_s, g.t_open_loop_s, g.dtf_s, g.impact_time_s, g.predicted_tf_s,
       g.cycles, g.converged_cycles, g.median_solve_s, g.max_solve_s, g.real_time_margin
FROM job j JOIN guidance_run g USING (job_id);

CREATE VIEW study_guidance AS
SELECT st.name AS study, sj.position, gs.*
FROM study st JOIN study_job sj USING (study_id) JOIN guidance_summary gs USING (job_id);

-- The one-row-per-case views gain the job's mode, so "J versus q_min" can
-- leave the guided flights' initial plans out (WHERE mode = 'optimize').
DROP VIEW study_summary;
DROP VIEW solution_summary;
CREATE VIEW solution_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.attempts, j.seed_job_id,
       j.nodes, j.k1, j.k2, j.k3, j.q_min_kpa, j.heat_load_max_mj_m2, j.ld_max, j.branch,
       s.converged, s.status, s.cost_J, s.term1, s.term2, s.term3, s.total, s.tf_s,
       s.alpha_max_deg, s.heat_load_mj_m2, s.max_crosstrack_km, s.max_q_kpa, s.min_q_kpa,
       s.max_accel_g, s.max_heat_rate_w_m2, s.iterations, s.total_iterations,
       s.solve_seconds, s.total_seconds, s.max_violation, s.e_pos_m, s.e_speed_mps,
       s.ipopt_status, j.wall_seconds, j.case_hash, j.mode
FROM job j JOIN solution s USING (job_id);
CREATE VIEW study_summary AS
SELECT st.name AS study, sj.position, ss.*
FROM study st JOIN study_job sj USING (study_id) JOIN solution_summary ss USING (job_id);
