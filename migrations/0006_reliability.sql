-- Migration 0006: reliability (issue 10).
--
-- 1. Command studies' evaluator identities (command:v1: program, version tag and working
--    directory only) gain the variable names in order, the declared outputs and the environment
--    passed to the program (command:v2). The migration's code step (store/migration_code.cc)
--    re-keys each such study's design points under its new identity and queues again any
--    evaluation whose cached result came from a study that is not the same problem (say, the
--    same program with its variables declared in another order).
-- 2. ego_driver: the lock that keeps a second `ego run` / `ego resume` from driving a study's EGO
--    runs while one does (store/ego_driver_store.h).

CREATE TABLE ego_driver (
  study_id    INTEGER PRIMARY KEY REFERENCES study (study_id) ON DELETE CASCADE,
  host        TEXT NOT NULL,
  pid         INTEGER NOT NULL,
  lease_until REAL NOT NULL,  -- unix seconds; the holder renews it every lease/3
  acquired_at REAL NOT NULL
);
