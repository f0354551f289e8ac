-- The safeguarded HHC controller (issue 17, item 5; docs/physics.md §6.2): an update whose
-- measured cost exceeds that of the input it started from is rejected and the controller stays
-- where it was with half the step. Each update row says whether it was accepted and which step
-- factor it used; the result says which update's input is final.

ALTER TABLE result ADD COLUMN hhc_final_update REAL;  -- [-] the update whose input is final (the last accepted)

ALTER TABLE hhc_update ADD COLUMN accepted INTEGER;  -- 1: the controller moved to this input; 0: rejected
ALTER TABLE hhc_update ADD COLUMN step_factor REAL;  -- [-] the relaxation used (α_r, halved after a rejection)

DROP VIEW v_hhc_updates;
CREATE VIEW v_hhc_updates AS
SELECT s.name AS study, e.evaluation_id, u.result_id, u.update_index AS "update", u.cost, u.c_wu,
       u.peak_deg, u.j_v, u.j_p, u.wake_updates, u.wake_residual, u.trim_residual,
       u.periodicity_residual, u.revolutions, u.u_deg, u.z, u.z_predicted, u.accepted,
       u.step_factor
FROM hhc_update u
JOIN evaluation e ON e.result_id = u.result_id
JOIN study s ON s.study_id = e.study_id;
