-- Schema v10: which factorization solved a case and what it did (issue 32):
-- our KKT factorization or MUMPS, its factorizations and their time, the
-- calls that fell back from ours to MUMPS and why, and a start the watchdog
-- ended. For the stored solution and for every attempt. Rows written before
-- v10 say nothing (NULL; fallbacks 0: there was no fallback then).
ALTER TABLE solution ADD COLUMN linear_solver TEXT;           -- 'cavopt' or 'mumps', as given
ALTER TABLE solution ADD COLUMN factorizations INTEGER;       -- ours, every call of the solve
ALTER TABLE solution ADD COLUMN factorization_seconds REAL;
ALTER TABLE solution ADD COLUMN fallbacks INTEGER NOT NULL DEFAULT 0;  -- calls re-solved by MUMPS
ALTER TABLE solution ADD COLUMN fallback_reason TEXT;         -- the first one's
ALTER TABLE solution ADD COLUMN watchdog_reason TEXT;         -- NULL: the watchdog did not fire

ALTER TABLE attempt ADD COLUMN linear_solver TEXT;
ALTER TABLE attempt ADD COLUMN factorizations INTEGER;
ALTER TABLE attempt ADD COLUMN factorization_seconds REAL;
ALTER TABLE attempt ADD COLUMN fallbacks INTEGER NOT NULL DEFAULT 0;
ALTER TABLE attempt ADD COLUMN fallback_reason TEXT;
ALTER TABLE attempt ADD COLUMN watchdog_reason TEXT;
