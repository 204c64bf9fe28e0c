-- Schema v13: the terminal phase of the guidance re-solves (issue 35): in
-- the last terminal_phase_s of the plan they accept gamma(tf) in gamma_f -/+
-- terminal_gamma_window_deg. Flights stored before it had no window (0) and
-- the phase, then without effect, reads as its default.
ALTER TABLE job ADD COLUMN terminal_gamma_window_deg REAL NOT NULL DEFAULT 0;
ALTER TABLE job ADD COLUMN terminal_phase_s REAL NOT NULL DEFAULT 30;
