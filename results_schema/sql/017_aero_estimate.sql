-- Schema v17: the re-solves plan with the lift and drag the vehicle is sensed
-- to fly (issue 35). Flights stored before it planned with the nominal model
-- (time constant 0), so each of their re-solves planned with scales 1 and 1.
ALTER TABLE job ADD COLUMN aero_estimate_time_constant_s REAL NOT NULL DEFAULT 0;
ALTER TABLE guidance_cycle ADD COLUMN drag_scale REAL NOT NULL DEFAULT 1;
ALTER TABLE guidance_cycle ADD COLUMN lift_scale REAL NOT NULL DEFAULT 1;

DROP VIEW study_guidance;
DROP VIEW guidance_summary;
CREATE VIEW guidance_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.nodes, j.guidance_cycle_s,
       g.mass_offset, g.ld_offset, g.density_offset, g.speed_window_mps,
       g.impacted, g.e_pos_m, g.e_speed_mps, g.downtrack_miss_km, g.crosstrack_miss_km,
       g.t_closed_loop_s, g.t_open_loop_s, g.dtf_s, g.impact_time_s, g.predicted_tf_s,
       g.cycles, g.converged_cycles, g.median_solve_s, g.max_solve_s, g.real_time_margin,
       g.min_q_kpa, g.max_q_kpa, g.max_accel_g, g.max_heat_rate_w_m2, g.heat_load_mj_m2,
       j.aero_estimate_time_constant_s
FROM job j JOIN guidance_run g USING (job_id);
CREATE VIEW study_guidance AS
SELECT st.name AS study, sj.position, gs.*
FROM study st JOIN study_job sj USING (study_id) JOIN guidance_summary gs USING (job_id);
