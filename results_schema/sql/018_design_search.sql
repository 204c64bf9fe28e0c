-- Schema v18: design searches and feasibility frontiers (issue 36). A search
-- is a function of its evaluations (design/optimize_search.hpp); these rows
-- are its replay as of the run's last step, rewritten whole each time, so a
-- resumed run writes the same rows again. Every evaluation is a job of the
-- study (job_id); variables, constraints and gradients are JSON arrays in
-- the order `variables` and `constraints` name them (json_extract reads them).

-- The case key limit_path (core/limit_path.hpp): every case stored before
-- it went down the limit path where a start from the guess failed at its limit.
ALTER TABLE job ADD COLUMN limit_path INTEGER NOT NULL DEFAULT 1;
CREATE TABLE design_search (
  study_id            INTEGER NOT NULL REFERENCES study (study_id) ON DELETE CASCADE,
  name                TEXT NOT NULL,
  kind                TEXT NOT NULL CHECK (kind IN ('optimize', 'frontier')),
  definition          TEXT NOT NULL,            -- one line: objective, box, constraints, algorithm
  algorithm           TEXT,                     -- NLopt's name; NULL for a frontier
  variables           TEXT NOT NULL,            -- JSON array of case parameter names
  constraints         TEXT NOT NULL,            -- JSON array of "output <= bound" texts
  state               TEXT NOT NULL CHECK (state IN ('running', 'finished', 'stopped')),
  result              TEXT,                     -- NLopt's result ("XTOL_REACHED", ...)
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
  step                INTEGER NOT NULL,         -- 1.. in the order the search asked
  evaluation          INTEGER NOT NULL,         -- the search's count; 0 for a difference point
  frontier_position   INTEGER,                  -- a frontier's point (0-based); NULL otherwise
  job_id              INTEGER REFERENCES job (job_id),
  result              TEXT NOT NULL CHECK (result IN ('solved', 'infeasible', 'failed')),
  feasible            INTEGER NOT NULL,         -- solved and within every constraint
  objective           REAL,
  variables           TEXT NOT NULL,            -- JSON array of the point
  constraint_values   TEXT,                     -- JSON array of the constrained outputs
  gradient            TEXT,                     -- JSON array: d objective / d variables
  PRIMARY KEY (study_id, name, step),
  FOREIGN KEY (study_id, name) REFERENCES design_search (study_id, name) ON DELETE CASCADE
) WITHOUT ROWID;

-- A frontier's bracket at each swept value: the feasible end (a converged
-- case) and the other (classified infeasible when other_result says so).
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

-- Each step beside its case: the study, the case's label, J and its
-- verification and certificate.
CREATE VIEW design_search_path AS
SELECT st.name AS study, d.name AS search, d.kind, p.step, p.evaluation, p.frontier_position,
       p.job_id, j.label, p.result, p.feasible, p.objective, p.variables, p.constraint_values,
       p.gradient, s.cost_J, s.e_pos_m, s.certified
FROM design_search_step p
JOIN design_search d USING (study_id, name)
JOIN study st USING (study_id)
LEFT JOIN job j ON j.job_id = p.job_id
LEFT JOIN solution s ON s.job_id = p.job_id;
