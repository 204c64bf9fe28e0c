-- Schema v16: the terminal phase's guidance cycle and speed window (issue
-- 35). Flights stored before it re-solved every guidance cycle to the end
-- (0: the guidance cycle) and kept the exact V_f in their terminal phase
-- (0: no window beyond speed_window_mps).
ALTER TABLE job ADD COLUMN terminal_cycle_s REAL NOT NULL DEFAULT 0;
ALTER TABLE job ADD COLUMN terminal_speed_window_mps REAL NOT NULL DEFAULT 0;
