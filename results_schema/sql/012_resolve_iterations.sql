-- Schema v12: the iteration budget of one guidance re-solve (issue 35), a
-- budget in work that makes a flight the same on any machine. Flights stored
-- before it had none: 0, no cap (the wall clock was their only budget).
ALTER TABLE job ADD COLUMN resolve_max_iterations INTEGER NOT NULL DEFAULT 0;
