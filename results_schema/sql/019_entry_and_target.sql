-- Schema v19: the entry state and the target as case keys (issue 37;
-- core/boundary_geometry.hpp). Every case stored before it entered at the
-- spec's state (37 km, 7137.9 m/s, level, due east) and flew to the spec's
-- target (NULL: 2799.7 km downrange, 0 crossrange).
ALTER TABLE job ADD COLUMN entry_altitude_km REAL NOT NULL DEFAULT 37;
ALTER TABLE job ADD COLUMN entry_speed_mps REAL NOT NULL DEFAULT 7137.9;
ALTER TABLE job ADD COLUMN entry_gamma_deg REAL NOT NULL DEFAULT 0;
ALTER TABLE job ADD COLUMN entry_heading_deg REAL NOT NULL DEFAULT 90;
ALTER TABLE job ADD COLUMN target_downrange_km REAL;
ALTER TABLE job ADD COLUMN target_crossrange_km REAL;

-- The summary export carries the ends (NULL target keys: the spec's target).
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
       j.mesh, s.segments, s.mesh_nodes, s.mesh_max_error, s.mesh_tolerance_met, s.mesh_passes,
       j.entry_altitude_km, j.entry_speed_mps, j.entry_gamma_deg, j.entry_heading_deg,
       j.target_downrange_km, j.target_crossrange_km
FROM job j JOIN solution s USING (job_id);
CREATE VIEW study_summary AS
SELECT st.name AS study, sj.position, ss.*
FROM study st JOIN study_job sj USING (study_id) JOIN solution_summary ss USING (job_id);

-- A footprint's boundary (issue 37): the two frontiers of a footprint
-- search ("<name>-far", "<name>-near") over its rays (ray_azimuth_deg,
-- ray_range_km; sweep/study_search.hpp), one row per ray and side, with
-- the target of the reachable end. Ordered by `polygon_order`, the rows walk
-- the boundary: the far ends by bearing, then the near ends back.
CREATE VIEW footprint_boundary AS
SELECT st.name AS study,
       substr(f.name, 1, length(f.name) - CASE WHEN f.name LIKE '%-far' THEN 4 ELSE 5 END) AS footprint,
       CASE WHEN f.name LIKE '%-far' THEN 'far' ELSE 'near' END AS side,
       f.position AS ray, f.swept_value AS azimuth_deg, f.state,
       f.feasible_value AS reachable_range_km, f.other_value AS unreachable_range_km, f.width AS width_km,
       jf.target_downrange_km AS downrange_km, jf.target_crossrange_km AS crossrange_km,
       f.feasible_job_id, f.other_job_id, f.other_result, f.evaluations,
       CASE WHEN f.name LIKE '%-far' THEN f.swept_value ELSE 1000 - f.swept_value END AS polygon_order
FROM design_frontier_point f JOIN study st USING (study_id)
LEFT JOIN job jf ON jf.job_id = f.feasible_job_id
WHERE f.searched_parameter = 'ray_range_km' AND (f.name LIKE '%-far' OR f.name LIKE '%-near');
