-- 0011_active_run: runs of `rotorstudy active sequential` (issue 18, items 1 and 4; seed §7.6,
-- Fig. 7.7a). A run takes a passive optimum of a study (its parent evaluation) and evaluates it
-- and the baseline without flaps, with undeflected flaps and under HHC at each W_α, in companion
-- studies; every evaluation of the comparison is a member with its design, treatment and W_α.

CREATE TABLE active_run (
  active_run_id        INTEGER PRIMARY KEY,
  study_id             INTEGER NOT NULL REFERENCES study (study_id) ON DELETE CASCADE,
  approach             TEXT NOT NULL DEFAULT 'sequential' CHECK (approach IN ('sequential')),
  parent_evaluation_id INTEGER NOT NULL REFERENCES evaluation (evaluation_id) ON DELETE CASCADE,
  control              TEXT NOT NULL,  -- vibration+noise | vibration+power | … (rotor_plant.h)
  created_at           REAL NOT NULL  -- [s] since the Unix epoch
);
CREATE INDEX active_run_study ON active_run (study_id);

-- One row per evaluation of the comparison. design: 'baseline' (the spec's baseline design) or
-- 'optimum' (the parent's design); treatment: 'no_flaps' (the spec without [flaps]),
-- 'flaps_undeflected' (with [flaps], zero input, no control) or 'hhc' (under [active] control at
-- w_alpha; NULL for the uncontrolled ones). The evaluation belongs to a companion study.
CREATE TABLE active_run_member (
  active_run_id INTEGER NOT NULL REFERENCES active_run (active_run_id) ON DELETE CASCADE,
  position      INTEGER NOT NULL,
  design        TEXT NOT NULL CHECK (design IN ('baseline', 'optimum')),
  treatment     TEXT NOT NULL CHECK (treatment IN ('no_flaps', 'flaps_undeflected', 'hhc')),
  w_alpha       REAL,
  evaluation_id INTEGER NOT NULL REFERENCES evaluation (evaluation_id) ON DELETE CASCADE,
  PRIMARY KEY (active_run_id, position)
);
CREATE INDEX active_run_member_evaluation ON active_run_member (evaluation_id);

-- Every member of every run with the parent study and evaluation, the companion study the member
-- was evaluated in, its condition and status, and the compared outputs of its ok result (NULL
-- otherwise); join v_evaluations on evaluation_id for the rest.
CREATE VIEW v_active_runs AS
SELECT r.active_run_id AS run_id, s.name AS study, r.approach, r.control,
       r.parent_evaluation_id,
       strftime('%Y-%m-%dT%H:%M:%fZ', r.created_at, 'unixepoch') AS created_at,
       m.position, m.design, m.treatment, m.w_alpha,
       m.evaluation_id, cs.name AS companion_study, c.name AS condition, es.name AS status,
       res.j_v, res.j_n, res.j_p, res.flap_peak_deg
FROM active_run r
JOIN study s ON s.study_id = r.study_id
JOIN active_run_member m ON m.active_run_id = r.active_run_id
JOIN evaluation e ON e.evaluation_id = m.evaluation_id
JOIN study cs ON cs.study_id = e.study_id
JOIN condition c ON c.condition_id = e.condition_id
JOIN evaluation_status es ON es.code = e.status
LEFT JOIN result res ON res.result_id = e.result_id AND res.status = 'ok';
