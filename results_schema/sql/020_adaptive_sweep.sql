-- Schema v20: adaptive one-parameter sweeps (issue 38;
-- design/adaptive_sampler.hpp). An adaptive sweep is stored as a design
-- search of kind 'adaptive': its steps are the curve's points by value, as
-- the sampler read them from the first solves (objective J, gradient dJ/dp,
-- active: the watched bounds that hold; the cases are polished after the
-- sweep, and their solutions are the polished curve); its breakpoints are
-- the places where neighbours' active bounds differ or where the curve
-- ends or jumps, each bracketed by two of its cases.
--
-- The kind's CHECK is widened by rebuilding the three search tables. Their
-- rows are copied aside first: dropping a parent table deletes its
-- children's rows through ON DELETE CASCADE, foreign keys or not.
CREATE TEMP TABLE v20_search AS SELECT * FROM design_search;
CREATE TEMP TABLE v20_step AS SELECT * FROM design_search_step;
CREATE TEMP TABLE v20_frontier AS SELECT * FROM design_frontier_point;
DROP VIEW design_search_path;
DROP VIEW footprint_boundary;
DROP TABLE design_frontier_point;
DROP TABLE design_search_step;
DROP TABLE design_search;
CREATE TABLE design_search (
  study_id            INTEGER NOT NULL REFERENCES study (study_id) ON DELETE CASCADE,
  name                TEXT NOT NULL,
  kind                TEXT NOT NULL CHECK (kind IN ('optimize', 'frontier', 'adaptive')),
  definition          TEXT NOT NULL,            -- one line: objective, box, constraints, algorithm
  algorithm           TEXT,                     -- NLopt's name; NULL for a frontier or a sweep
  variables           TEXT NOT NULL,            -- JSON array of case parameter names
  constraints         TEXT NOT NULL,            -- JSON array of "output <= bound" texts
  state               TEXT NOT NULL CHECK (state IN ('running', 'finished', 'stopped')),
  result              TEXT,                     -- NLopt's result; an adaptive sweep's "resolved" or "budget"
  reason              TEXT,                     -- why a stopped search stopped
  evaluations         INTEGER NOT NULL,         -- the search's own count (no difference points)
  solves              INTEGER NOT NULL,         -- distinct cases it solved (difference points too)
  best_job_id         INTEGER REFERENCES job (job_id),
  best_objective      REAL,
  best_variables      TEXT,                     -- JSON array
  updated_at          TEXT NOT NULL,
  PRIMARY KEY (study_id, name)
) WITHOUT ROWID;
CREATE TABLE design_search_step (
  study_id            INTEGER NOT NULL,
  name                TEXT NOT NULL,
  step                INTEGER NOT NULL,         -- 1.. in the order the search asked (a sweep: by value)
  evaluation          INTEGER NOT NULL,         -- the search's count; 0 for a difference point
  frontier_position   INTEGER,                  -- a frontier's point (0-based); NULL otherwise
  job_id              INTEGER REFERENCES job (job_id),
  result              TEXT NOT NULL CHECK (result IN ('solved', 'infeasible', 'failed')),
  feasible            INTEGER NOT NULL,         -- solved and within every constraint
  objective           REAL,
  variables           TEXT NOT NULL,            -- JSON array of the point
  constraint_values   TEXT,                     -- JSON array of the constrained outputs
  gradient            TEXT,                     -- JSON array: d objective / d variables
  active              TEXT,                     -- an adaptive sweep's: JSON array of the watched bounds that hold
  PRIMARY KEY (study_id, name, step),
  FOREIGN KEY (study_id, name) REFERENCES design_search (study_id, name) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE TABLE design_frontier_point (
  study_id            INTEGER NOT NULL,
  name                TEXT NOT NULL,
  position            INTEGER NOT NULL,
  swept_parameter     TEXT,                     -- NULL: one point at the base
  swept_value         REAL,
  searched_parameter  TEXT NOT NULL,
  state               TEXT NOT NULL CHECK (state IN ('running', 'bracketed', 'unclassified',
                                                     'all_feasible', 'none_feasible', 'budget')),
  feasible_value      REAL,
  feasible_job_id     INTEGER REFERENCES job (job_id),
  other_value         REAL,
  other_job_id        INTEGER REFERENCES job (job_id),
  other_result        TEXT,
  width               REAL,
  evaluations         INTEGER NOT NULL,
  PRIMARY KEY (study_id, name, position),
  FOREIGN KEY (study_id, name) REFERENCES design_search (study_id, name) ON DELETE CASCADE
) WITHOUT ROWID;
INSERT INTO design_search SELECT * FROM v20_search;
INSERT INTO design_search_step (study_id, name, step, evaluation, frontier_position, job_id, result, feasible,
                                objective, variables, constraint_values, gradient)
  SELECT study_id, name, step, evaluation, frontier_position, job_id, result, feasible,
         objective, variables, constraint_values, gradient FROM v20_step;
INSERT INTO design_frontier_point SELECT * FROM v20_frontier;
DROP TABLE v20_search;
DROP TABLE v20_step;
DROP TABLE v20_frontier;

-- An adaptive sweep's breakpoints, by value: kind 'active_set' (the bounds
-- that hold differ between lo and hi: bounds_added hold at hi only,
-- bounds_removed at lo only, JSON arrays of case parameters),
-- 'feasibility' (one end solved, the other ended as other_result) or
-- 'jump' (both solved, as close as the resolution, and J still jumps
-- between them: different optima, or a bound not watched).
-- resolved: the bracket is no wider than the sweep's resolution.
CREATE TABLE design_breakpoint (
  study_id            INTEGER NOT NULL,
  name                TEXT NOT NULL,
  position            INTEGER NOT NULL,         -- 0.. by value
  parameter           TEXT NOT NULL,
  kind                TEXT NOT NULL CHECK (kind IN ('active_set', 'feasibility', 'jump')),
  lo                  REAL NOT NULL,
  hi                  REAL NOT NULL,
  lo_job_id           INTEGER REFERENCES job (job_id),
  hi_job_id           INTEGER REFERENCES job (job_id),
  width               REAL NOT NULL,
  resolved            INTEGER NOT NULL,
  bounds_added        TEXT,
  bounds_removed      TEXT,
  solved_end          TEXT CHECK (solved_end IN ('lo', 'hi')),  -- feasibility
  other_result        TEXT,                                     -- feasibility: the unsolved end's
  PRIMARY KEY (study_id, name, position),
  FOREIGN KEY (study_id, name) REFERENCES design_search (study_id, name) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE VIEW design_search_path AS
SELECT st.name AS study, d.name AS search, d.kind, p.step, p.evaluation, p.frontier_position,
       p.job_id, j.label, p.result, p.feasible, p.objective, p.variables, p.constraint_values,
       p.gradient, s.cost_J, s.e_pos_m, s.certified
FROM design_search_step p
JOIN design_search d USING (study_id, name)
JOIN study st USING (study_id)
LEFT JOIN job j ON j.job_id = p.job_id
LEFT JOIN solution s ON s.job_id = p.job_id;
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

-- Each breakpoint beside its study and the J at its ends.
CREATE VIEW adaptive_breakpoint AS
SELECT st.name AS study, b.name AS sweep, b.position, b.parameter, b.kind, b.lo, b.hi, b.width, b.resolved,
       b.bounds_added, b.bounds_removed, b.solved_end, b.other_result, b.lo_job_id, b.hi_job_id,
       slo.cost_J AS lo_cost_J, shi.cost_J AS hi_cost_J
FROM design_breakpoint b JOIN study st USING (study_id)
LEFT JOIN solution slo ON slo.job_id = b.lo_job_id
LEFT JOIN solution shi ON shi.job_id = b.hi_job_id;
