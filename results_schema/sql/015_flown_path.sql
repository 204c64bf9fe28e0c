-- Schema v15: the path constraints a guided flight met (issue 35), in the
-- true environment (dispersions included), from its flown record: least and
-- largest q, largest sensed acceleration and heating rate, and the heat load
-- (trapezoid rule over the record's steps). A re-solve whose fallback
-- relieved q_min can plan, and so fly, below the mission's q_min; this says
-- by how much. Flights stored before have NULL.
ALTER TABLE guidance_run ADD COLUMN min_q_kpa REAL;
ALTER TABLE guidance_run ADD COLUMN max_q_kpa REAL;
ALTER TABLE guidance_run ADD COLUMN max_accel_g REAL;
ALTER TABLE guidance_run ADD COLUMN max_heat_rate_w_m2 REAL;
ALTER TABLE guidance_run ADD COLUMN heat_load_mj_m2 REAL;

DROP VIEW study_guidance;
DROP VIEW guidance_summary;
CREATE VIEW guidance_summary AS
SELECT j.job_id, j.label, j.status AS job_status, j.nodes, j.guidance_cycle_s,
       g.mass_offset, g.ld_offset, g.density_offset, g.speed_window_mps,
       g.impacted, g.e_pos_m, g.e_speed_mps, g.downtrack_miss_km, g.crosstrack_miss_km,
       g.t_closed_loop_s, g.t_open_loop_s, g.dtf_s, g.impact_time_s, g.predicted_tf_s,
       g.cycles, g.converged_cycles, g.median_solve_s, g.max_solve_s, g.real_time_margin,
       g.min_q_kpa, g.max_q_kpa, g.max_accel_g, g.max_heat_rate_w_m2, g.heat_load_mj_m2
FROM job j JOIN guidance_run g USING (job_id);
CREATE VIEW study_guidance AS
SELECT st.name AS study, sj.position, gs.*
FROM study st JOIN study_job sj USING (study_id) JOIN guidance_summary gs USING (job_id);
