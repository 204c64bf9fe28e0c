-- Schema v14: the guidance re-solves' barrier strategy and the q_min relief
-- of a re-solve found locally infeasible (issues 32 and 35). Flights stored
-- before it kept Ipopt's adaptive strategy, whose first barrier parameter
-- was the warm starts' 1e-5, and had no relief: each re-solve was one
-- Ipopt call.
ALTER TABLE job ADD COLUMN resolve_mu_strategy TEXT NOT NULL DEFAULT 'adaptive';
ALTER TABLE job ADD COLUMN resolve_mu_init REAL NOT NULL DEFAULT 1e-5;
ALTER TABLE job ADD COLUMN resolve_monotone_iterations INTEGER NOT NULL DEFAULT 0;
ALTER TABLE job ADD COLUMN resolve_fallback_iterations INTEGER NOT NULL DEFAULT 0;
ALTER TABLE job ADD COLUMN resolve_q_min_relief REAL NOT NULL DEFAULT 0;
ALTER TABLE guidance_cycle ADD COLUMN q_min_relieved INTEGER NOT NULL DEFAULT 0;
ALTER TABLE guidance_cycle ADD COLUMN adaptive_fallback INTEGER NOT NULL DEFAULT 0;
