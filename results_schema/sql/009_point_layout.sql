-- Schema v9: a stored NLP point says which transcription it is a point of
-- (issue 31): its collocation scheme (core/transcription.hpp) and the
-- version of that scheme's variable layout. A reader refuses a point it
-- cannot interpret instead of warm-starting from garbage. Every point
-- written before v9 is an LGL point of layout 1.
ALTER TABLE nlp_point ADD COLUMN scheme TEXT NOT NULL DEFAULT 'lgl';
ALTER TABLE nlp_point ADD COLUMN layout INTEGER NOT NULL DEFAULT 1;
ALTER TABLE attempt_point ADD COLUMN scheme TEXT NOT NULL DEFAULT 'lgl';
ALTER TABLE attempt_point ADD COLUMN layout INTEGER NOT NULL DEFAULT 1;
