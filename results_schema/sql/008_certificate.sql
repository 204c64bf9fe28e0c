-- Schema v8: the solution certificate and post-optimal sensitivities
-- (issue 15). Rows written before it have none (NULL).

-- The verdict and the figures it rests on (core/solution_certificate.hpp).
ALTER TABLE solution ADD COLUMN certified INTEGER;         -- 1 pass, 0 fail, NULL none
ALTER TABLE solution ADD COLUMN certificate TEXT;          -- 'pass' or 'fail: <checks>'
ALTER TABLE solution ADD COLUMN hamiltonian_spread REAL;   -- (max H - min H) / H scale
ALTER TABLE solution ADD COLUMN hamiltonian_deviation REAL;  -- max |H - target| / H scale
ALTER TABLE solution ADD COLUMN hamiltonian_scale_per_s REAL;  -- max |g| + sum |lambda_i f_i|
ALTER TABLE solution ADD COLUMN transversality_sigma_f REAL;
ALTER TABLE solution ADD COLUMN transversality_v_f REAL;
ALTER TABLE solution ADD COLUMN transversality_initial REAL;
ALTER TABLE solution ADD COLUMN breakpoint_jump REAL;

-- Costates (J per unit of the state), path-constraint multiplier densities
-- (J per unit of the constraint per second; > 0 upper bound, < 0 lower) and
-- the Hamiltonian (J/s) at every node.
ALTER TABLE node ADD COLUMN lambda_x_per_m REAL;
ALTER TABLE node ADD COLUMN lambda_y_per_m REAL;
ALTER TABLE node ADD COLUMN lambda_z_per_m REAL;
ALTER TABLE node ADD COLUMN lambda_vx_per_mps REAL;
ALTER TABLE node ADD COLUMN lambda_vy_per_mps REAL;
ALTER TABLE node ADD COLUMN lambda_vz_per_mps REAL;
ALTER TABLE node ADD COLUMN lambda_alpha_per_rad REAL;
ALTER TABLE node ADD COLUMN lambda_sigma_per_rad REAL;
ALTER TABLE node ADD COLUMN mu_radius_per_m_s REAL;
ALTER TABLE node ADD COLUMN mu_speed_per_mps_s REAL;
ALTER TABLE node ADD COLUMN mu_q_per_pa_s REAL;
ALTER TABLE node ADD COLUMN mu_accel_per_g_s REAL;
ALTER TABLE node ADD COLUMN hamiltonian_per_s REAL;

-- dJ*/dp of the stored solution for every numeric case parameter, under its
-- study-file name and per unit of it (q_min_kpa: dJ per kPa). For a bound,
-- how many of its constraints hold and their multipliers' share of dj_dp.
CREATE TABLE solution_sensitivity (
  job_id          INTEGER NOT NULL REFERENCES solution (job_id) ON DELETE CASCADE,
  position        INTEGER NOT NULL,  -- order of core/cost_sensitivity.hpp
  parameter       TEXT NOT NULL,
  dj_dp           REAL,              -- NULL: no multipliers to compute it from
  active          INTEGER NOT NULL,
  multiplier_sum  REAL,
  PRIMARY KEY (job_id, position),
  UNIQUE (job_id, parameter)
) WITHOUT ROWID;

-- One row per certified solution, wide: the verdict and the sensitivities
-- most studies sweep.
CREATE VIEW solution_certificate AS
SELECT j.job_id, j.label, s.cost_J, s.certified, s.certificate, s.hamiltonian_spread,
       s.transversality_sigma_f, s.transversality_v_f, s.transversality_initial,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'q_min_kpa') AS dj_dq_min_kpa,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'heat_load_max_mj_m2') AS dj_dheat_load_max_mj_m2,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'ld_max') AS dj_dld_max,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'k1') AS dj_dk1,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'k2') AS dj_dk2,
       (SELECT dj_dp FROM solution_sensitivity x WHERE x.job_id = j.job_id AND x.parameter = 'k3') AS dj_dk3
FROM job j JOIN solution s USING (job_id);
