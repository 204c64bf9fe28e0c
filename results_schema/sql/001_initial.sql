-- cavopt results store, schema version 1.
-- Units: SI with the unit in the column name; angles in degrees only where
-- the name says _deg. A limit that is not set (no Q_max) is NULL. In the
-- result tables a NULL number is a NaN of a solve that did not converge
-- (SQLite stores NaN as NULL).

-- A study file as it was run.
CREATE TABLE study (
  study_id    INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  description TEXT NOT NULL DEFAULT '',
  file_path   TEXT NOT NULL DEFAULT '',
  file_text   TEXT NOT NULL,
  file_hash   TEXT NOT NULL,               -- SHA-256 of file_text
  created_at  TEXT NOT NULL,               -- ISO 8601 UTC
  last_run_at TEXT,
  UNIQUE (name, file_hash)
);

-- One case: every parameter as a filterable column (core/case_spec.cpp's
-- table, same names and order), its identity, status and timings.
CREATE TABLE job (
  job_id               INTEGER PRIMARY KEY,
  case_hash            TEXT NOT NULL UNIQUE,  -- SHA-256 of the canonical parameters
  label                TEXT NOT NULL,         -- the parameters that differ from nominal
  nodes                INTEGER NOT NULL,
  k1                   REAL NOT NULL,
  k2                   REAL NOT NULL,
  k3                   REAL NOT NULL,
  q_min_kpa            REAL NOT NULL,
  heat_load_max_mj_m2  REAL,
  ld_max               REAL,
  mass_kg              REAL NOT NULL,
  area_m2              REAL NOT NULL,
  cd0                  REAL NOT NULL,
  k_polar              REAL NOT NULL,
  cl_alpha             REAL NOT NULL,
  rho0_kg_m3           REAL NOT NULL,
  scale_height_m       REAL NOT NULL,
  accel_max_g          REAL NOT NULL,
  alpha_max_deg        REAL NOT NULL,
  u_alpha_max_deg_s    REAL NOT NULL,
  u_sigma_max_deg_s    REAL NOT NULL,
  speed_f_mps          REAL NOT NULL,
  gamma_f_deg          REAL NOT NULL,
  tf_max_s             REAL NOT NULL,
  branch               TEXT NOT NULL,
  tolerance            REAL NOT NULL,
  constraint_tolerance REAL NOT NULL,
  max_iterations       INTEGER NOT NULL,
  hessian              TEXT NOT NULL,
  mu_strategy          TEXT NOT NULL,
  linear_solver        TEXT NOT NULL,
  verify               INTEGER NOT NULL,
  verify_step_s        REAL NOT NULL,
  params_json          TEXT NOT NULL,          -- the same parameters as JSON
  status               TEXT NOT NULL DEFAULT 'pending'
                       CHECK (status IN ('pending', 'running', 'done', 'failed')),
  attempts             INTEGER NOT NULL DEFAULT 0,
  seed_job_id          INTEGER REFERENCES job (job_id),  -- whose solution seeded it; NULL = own guess
  failure_reason       TEXT,
  created_at           TEXT NOT NULL,
  started_at           TEXT,
  finished_at          TEXT,
  wall_seconds         REAL                    -- of the last attempt
);
CREATE INDEX job_status ON job (status);

-- Which studies asked for which jobs (a job is shared by overlapping studies).
CREATE TABLE study_job (
  study_id INTEGER NOT NULL REFERENCES study (study_id) ON DELETE CASCADE,
  job_id   INTEGER NOT NULL REFERENCES job (job_id) ON DELETE CASCADE,
  position INTEGER NOT NULL,                   -- order in the study's expansion
  PRIMARY KEY (study_id, job_id)
) WITHOUT ROWID;

-- Every scalar of the core's JSON summary; written with the job's nodes in one
-- transaction. A solve that ran but did not converge has a row (converged = 0).
CREATE TABLE solution (
  job_id             INTEGER PRIMARY KEY REFERENCES job (job_id) ON DELETE CASCADE,
  converged          INTEGER NOT NULL,
  status             TEXT NOT NULL,            -- cavopt's SolveStatus
  ipopt_status       TEXT NOT NULL,            -- Ipopt's return code name
  seed               TEXT NOT NULL,            -- 'guess' or 'seed(M=..)'
  cost_J             REAL,
  term1              REAL,
  term2              REAL,
  term3              REAL,
  total              REAL,            -- Table 4.6: terms + alpha_max_deg
  tf_s               REAL,
  alpha_max_deg      REAL,            -- achieved
  heat_load_mj_m2    REAL,
  max_crosstrack_km  REAL,
  max_q_kpa          REAL,
  min_q_kpa          REAL,
  max_accel_g        REAL,
  max_heat_rate_w_m2 REAL,
  iterations         INTEGER NOT NULL,         -- of the final solve
  total_iterations   INTEGER NOT NULL,         -- all ladder rungs
  solve_seconds      REAL,            -- Ipopt, final solve
  total_seconds      REAL,            -- guess + rungs + verification
  objective          REAL,            -- Ipopt's (canonical units)
  max_violation      REAL,
  scaled_violation   REAL,
  dual_infeasibility REAL,
  e_pos_m            REAL,                     -- NULL when not verified
  e_speed_mps        REAL,
  impact_time_s      REAL,
  impacted           INTEGER,
  stages_json        TEXT NOT NULL             -- per-rung record
);

-- Every node of every stored trajectory (the core's CSV columns).
CREATE TABLE node (
  job_id               INTEGER NOT NULL REFERENCES solution (job_id) ON DELETE CASCADE,
  k                    INTEGER NOT NULL,       -- 0 .. nodes-1
  t_s                  REAL,
  x_m                  REAL,
  y_m                  REAL,
  z_m                  REAL,
  vx_mps               REAL,
  vy_mps               REAL,
  vz_mps               REAL,
  alpha_deg            REAL,
  sigma_deg            REAL,
  u_alpha_deg_s        REAL,
  u_sigma_deg_s        REAL,
  altitude_km          REAL,
  speed_mps            REAL,
  gamma_deg            REAL,
  q_kpa                REAL,
  qdot_w_m2            REAL,
  heat_load_mj_m2      REAL,
  accel_g              REAL,
  energy_gj            REAL,
  downtrack_km         REAL,
  crosstrack_km        REAL,
  crosstrack_signed_km REAL,
  PRIMARY KEY (job_id, k)
) WITHOUT ROWID;

-- The RK4-propagated trajectory of a verified solution, at a fixed step.
CREATE TABLE sample (
  job_id        INTEGER NOT NULL REFERENCES solution (job_id) ON DELETE CASCADE,
  i             INTEGER NOT NULL,
  t_s           REAL,
  x_m           REAL,
  y_m           REAL,
  z_m           REAL,
  vx_mps        REAL,
  vy_mps        REAL,
  vz_mps        REAL,
  alpha_deg     REAL,
  sigma_deg     REAL,
  altitude_km   REAL,
  speed_mps     REAL,
  downtrack_km  REAL,
  crosstrack_km REAL,
  PRIMARY KEY (job_id, i)
) WITHOUT ROWID;

-- The NLP's final iterate and multipliers (canonical units, little-endian
-- float64 arrays), so any stored solution can warm-start a later solve.
CREATE TABLE nlp_point (
  job_id  INTEGER PRIMARY KEY REFERENCES solution (job_id) ON DELETE CASCADE,
  x       BLOB NOT NULL,
  lambda  BLOB NOT NULL,
  z_lower BLOB NOT NULL,
  z_upper BLOB NOT NULL
);

-- One row per case: its parameters and results under the solution's names.
CREATE VIEW solution_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.attempts, j.seed_job_id,
       j.nodes, j.k1, j.k2, j.k3, j.q_min_kpa, j.heat_load_max_mj_m2, j.ld_max, j.branch,
       s.converged, s.status, s.cost_J, s.term1, s.term2, s.term3, s.total, s.tf_s,
       s.alpha_max_deg, s.heat_load_mj_m2, s.max_crosstrack_km, s.max_q_kpa, s.min_q_kpa,
       s.max_accel_g, s.max_heat_rate_w_m2, s.iterations, s.total_iterations,
       s.solve_seconds, s.total_seconds, s.max_violation, s.e_pos_m, s.e_speed_mps,
       s.ipopt_status, j.wall_seconds, j.case_hash
FROM job j JOIN solution s USING (job_id);

-- The same per study (a job shared by two studies appears under both).
CREATE VIEW study_summary AS
SELECT st.name AS study, sj.position, ss.*
FROM study st JOIN study_job sj USING (study_id) JOIN solution_summary ss USING (job_id);

-- How close each case runs to each limit (positive = inside).
CREATE VIEW constraint_margins AS
SELECT j.job_id, j.label,
       s.min_q_kpa - j.q_min_kpa                 AS q_margin_kpa,
       j.accel_max_g - s.max_accel_g             AS load_margin_g,
       j.alpha_max_deg - s.alpha_max_deg         AS alpha_margin_deg,
       j.heat_load_max_mj_m2 - s.heat_load_mj_m2 AS heat_load_margin_mj_m2,
       s.max_violation
FROM job j JOIN solution s USING (job_id);

-- Cases that did not end converged, and why.
CREATE VIEW failed_jobs AS
SELECT j.job_id, j.label, j.status, j.attempts, j.failure_reason,
       s.status AS solve_status, s.ipopt_status, s.iterations
FROM job j LEFT JOIN solution s USING (job_id)
WHERE j.status = 'failed' OR s.converged = 0;
