-- cavopt results store, schema version 4: the wall-clock budget of one
-- guidance re-solve (0 = one guidance cycle, as in schema v3).

ALTER TABLE job ADD COLUMN guidance_solve_budget_s REAL NOT NULL DEFAULT 0.0;
