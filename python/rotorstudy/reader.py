"""The Reader: a study's evaluations, EGO progress, Pareto sets, fits and samples read from a
rotorstudy store through its documented views and tables (docs/schema.md), typed, as pandas
DataFrames or, without pandas, as lists of dicts with the same keys and values.
"""

import difflib
import os

from . import columns as _columns
from .backend import open_backend
from .errors import NotADatabaseError, SchemaVersionError, StudyNotFoundError

# The schema versions this reader was written against (migrations/0001 … 0011; 0011 adds the
# active_run tables, which it does not read). It reads the
# latest only, as the rotorstudy binary does: an older file needs `rotorstudy db upgrade`.
SCHEMA_VERSION = 11
KNOWN_SCHEMA_VERSIONS = tuple(range(1, SCHEMA_VERSION + 1))

# Environment variable that hides pandas (any value but "", "0"): every method returns lists.
NO_PANDAS_ENV = "ROTORSTUDY_NO_PANDAS"


def view_slug(study_name):
    """The suffix of a study's views: '.' and '-' become '_' (store/views.cc StudySlug); view
    names compare without case in SQLite, and the store refuses two studies with one slug."""
    return study_name.replace(".", "_").replace("-", "_")


def evaluations_view(study_name):
    return "v_evaluations_" + view_slug(study_name)


def _quote(identifier):
    return '"' + identifier.replace('"', '""') + '"'


# Kinds of the fixed columns of v_evaluations_<study> (docs/schema.md, Views); every other column
# is a design variable or an output, REAL.
_EVALUATION_KINDS = {
    "evaluation_id": "int", "status": "str", "condition": "str", "origin": "str",
    "sample_id": "int?", "priority": "int", "attempts": "int", "cached": "bool",
    "feasible": "bool", "wall_time_s": "float", "worker": "str", "host": "str",
    "queued_at": "time", "started_at": "time", "finished_at": "time", "error": "str",
    "point_id": "int", "result_id": "int?",
}

_STUDY_KINDS = {
    "study_id": "int", "name": "str", "kind": "str", "description": "str", "seed": "seed",
    "fidelity": "str", "evaluator_identity": "str", "max_attempts": "int", "created_at": "time",
    "spec_path": "str", "spec_sha256": "str", "evaluations_view": "str", "total": "int",
    "queued": "int", "running": "int", "done": "int", "failed": "int", "cancelled": "int",
}

_VARIABLE_KINDS = {
    "position": "int", "name": "str", "lower_bound": "float", "upper_bound": "float",
    "units": "str", "description": "str",
}

_OUTPUT_KINDS = {"position": "int", "name": "str", "role": "str", "units": "str",
                 "description": "str"}

_EGO_KINDS = {
    "study": "str", "run": "int", "iteration": "int", "state": "str", "w": "float",
    "best_before": "float", "best_value": "float", "improved": "bool",
    "max_expected_improvement": "float", "max_criterion": "float", "batch_size": "int?",
    "done": "int", "failed": "int", "proposal_status": "str", "message": "str",
}

_PARETO_KINDS = {
    "pareto_set_id": "int", "created_at": "time", "objectives": "json", "source": "str",
    "reference_point": "json", "reference_rule": "str", "hypervolume": "float", "size": "int?",
    "evaluation_id": "int", "rank": "int?", "crowding": "float", "contribution": "float",
}

_FIT_KINDS = {
    "fit_id": "int", "study": "str", "ordinal": "int", "response": "str", "surrogate": "str",
    "kind": "str", "condition": "str", "n_train": "int", "n_inputs": "int", "seed": "seed",
    "termination": "str", "message": "str", "fit_time_s": "float", "error_normalizer": "float",
    "loo_mode": "str", "loo_mean_error": "float", "loo_max_error": "float",
    "loo_min_error": "float", "loo_rmse": "float", "loo_mae": "float", "loo_max_abs": "float",
    "loo_r2": "float", "loo_press": "float", "test_sample_id": "int?", "test_n": "int?",
    "test_mean_error": "float", "test_max_error": "float", "test_min_error": "float",
    "test_rmse": "float", "test_mae": "float", "test_max_abs": "float", "test_r2": "float",
    "parent_fit_id": "int?", "fixed_variables": "json", "fixed_source": "str",
    "loo_mean_ratio": "float", "loo_max_ratio": "float", "test_mean_ratio": "float",
    "test_max_ratio": "float", "has_variance": "bool", "inputs": "json",
    "hyperparameters": "json", "fit_options": "json", "data_fingerprint": "str",
    "created_at": "time",
}

_HHC_UPDATE_KINDS = {
    "study": "str", "evaluation_id": "int", "result_id": "int", "update": "int", "cost": "float",
    "c_wu": "float", "peak_deg": "float", "j_v": "float", "j_p": "float", "wake_updates": "int?",
    "wake_residual": "float", "trim_residual": "float", "periodicity_residual": "float",
    "revolutions": "int?", "u_deg": "json", "z": "json", "z_predicted": "json",
    "accepted": "bool", "step_factor": "float",
}

_SAMPLE_KINDS = {
    "sample_id": "int", "ordinal": "int", "generator": "str", "seed": "seed", "size": "int",
    "settings": "json", "phi_p": "float", "min_distance": "float", "created_at": "time",
    "points": "int",
}


def _load_pandas(requested):
    """pandas when requested (True), when allowed and importable (None), else None."""
    if requested is False:
        return None
    if requested is None and os.environ.get(NO_PANDAS_ENV, "") not in ("", "0"):
        return None
    try:
        import pandas  # noqa: PLC0415 (optional dependency)
    except ImportError as e:
        if requested:
            raise ImportError(
                "rotorstudy.open(..., pandas=True) needs pandas (Debian: python3-pandas); "
                "pandas=False returns lists of dicts") from e
        return None
    return pandas


class Reader:
    """Read-only view of one rotorstudy store. Create it with rotorstudy.open(); close it with
    close() or a `with` block. Every method returns a pandas DataFrame when the reader uses
    pandas (`reader.uses_pandas`), else a list of dicts with the same keys, in the same order."""

    def __init__(self, backend, pandas_module):
        self._backend = backend
        self._pd = pandas_module

    # ------------------------------------------------------------------------------ plumbing
    @property
    def uses_pandas(self):
        return self._pd is not None

    @property
    def schema_version(self):
        return self._backend.schema_version()

    @property
    def location(self):
        return self._backend.location

    def close(self):
        self._backend.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _result(self, columns, rows, kinds):
        if self._pd is None:
            return _columns.convert_rows(columns, rows, kinds)
        return _columns.to_frame(self._pd, columns, rows, kinds)

    def _study(self, study):
        """(study_id, name) of a study given by name; StudyNotFoundError names the close ones."""
        _, rows = self._backend.query("SELECT study_id, name FROM study WHERE name = ?", (study,))
        if rows:
            return rows[0][0], rows[0][1]
        _, all_rows = self._backend.query("SELECT name FROM study ORDER BY name")
        names = [r[0] for r in all_rows]
        close = difflib.get_close_matches(str(study), names, n=3)
        hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
        known = ", ".join(names[:20]) + (f", … ({len(names)} in all)" if len(names) > 20 else "")
        known = known or "none"
        raise StudyNotFoundError(
            f"no study '{study}' in '{self.location}' (studies: {known}){hint}")

    # ------------------------------------------------------------------------------ queries
    def sql(self, statement, params=()):
        """One read-only SQL statement, values as the driver returns them (no typing)."""
        columns, rows = self._backend.query(statement, params)
        return self._result(columns, rows, {})

    def studies(self):
        """One row per study: identity, seed (unsigned), evaluator, its evaluations view and the
        counts by status (v_study_progress)."""
        columns, rows = self._backend.query(
            "SELECT s.study_id, s.name, s.kind, s.description, s.seed, s.fidelity, "
            "s.evaluator_identity, s.max_attempts, s.created_at, s.spec_path, s.spec_sha256, "
            "NULL AS evaluations_view, p.total, p.queued, p.running, p.done, p.failed, "
            "p.cancelled FROM study s JOIN v_study_progress p ON p.study = s.name "
            "ORDER BY s.study_id")
        rows = [r[:11] + (evaluations_view(r[1]),) + r[12:] for r in rows]
        return self._result(columns, rows, _STUDY_KINDS)

    def variables(self, study):
        """The study's design variables in design-vector order, with bounds and units."""
        study_id, _ = self._study(study)
        columns, rows = self._backend.query(
            "SELECT position, name, lower_bound, upper_bound, units, description "
            "FROM design_variable WHERE study_id = ? ORDER BY position", (study_id,))
        return self._result(columns, rows, _VARIABLE_KINDS)

    def outputs(self, study):
        """The study's declared outputs in order, with role (objective, constraint, output)."""
        study_id, _ = self._study(study)
        columns, rows = self._backend.query(
            "SELECT position, name, role, units, description "
            "FROM study_output WHERE study_id = ? ORDER BY position", (study_id,))
        return self._result(columns, rows, _OUTPUT_KINDS)

    def evaluations(self, study, detail=False):
        """Every evaluation of the study: the columns of v_evaluations_<study>, typed (times
        as UTC datetimes, `cached` and `feasible` as booleans, variables and outputs as floats),
        ordered by evaluation_id. detail=True adds a last column `detail`, the result's detail
        JSON parsed (None where the result has none); detail="NAME" names that column (for a
        study with a variable or output called `detail`, say detail="detail_json", a name the
        store reserves)."""
        _, name = self._study(study)
        view = evaluations_view(name)
        if not self._backend.has_relation(view):
            raise NotADatabaseError(
                f"'{self.location}' has no view {view} for study '{name}' (docs/schema.md)")
        detail_column = None
        if detail:
            detail_column = "detail" if detail is True else str(detail)
            view_columns, _ = self._backend.query(f"SELECT * FROM {_quote(view)} LIMIT 0")
            if detail_column.lower() in (c.lower() for c in view_columns):
                raise ValueError(
                    f"study '{name}' already has a column '{detail_column}'; name the parsed "
                    "detail otherwise, e.g. evaluations(study, detail=\"detail_json\")")
            sql = (f"SELECT v.*, r.detail_json AS {_quote(detail_column)} FROM {_quote(view)} v "
                   "LEFT JOIN result r ON r.result_id = v.result_id ORDER BY v.evaluation_id")
        else:
            sql = f"SELECT * FROM {_quote(view)} ORDER BY evaluation_id"
        columns, rows = self._backend.query(sql)
        kinds = {c: _EVALUATION_KINDS.get(c, "float") for c in columns}
        if detail_column:
            kinds[detail_column] = "json"
        return self._result(columns, rows, kinds)

    def ego_progress(self, study):
        """One row per EGO iteration of every run of the study (v_ego_progress), ordered by run
        and iteration; `improved` is a boolean."""
        _, name = self._study(study)
        columns, rows = self._backend.query(
            "SELECT * FROM v_ego_progress WHERE study = ? ORDER BY run, iteration", (name,))
        return self._result(columns, rows, _EGO_KINDS)

    def pareto(self, study, latest=False):
        """One row per member of every recorded Pareto set of the study (only the newest set
        with latest=True, as v_pareto), ordered by set and evaluation; `objectives` and
        `reference_point` are parsed lists; `crowding` is infinite at the ends of a front. A set
        without members has no row."""
        study_id, _ = self._study(study)
        where = "ps.study_id = ?"
        if latest:
            where += (" AND ps.pareto_set_id = (SELECT max(p2.pareto_set_id) FROM pareto_set p2 "
                      "WHERE p2.study_id = ps.study_id)")
        columns, rows = self._backend.query(
            "SELECT ps.pareto_set_id, ps.created_at, ps.objectives, ps.source, "
            "ps.reference_point, ps.reference_rule, ps.hypervolume, ps.size, pm.evaluation_id, "
            "pm.rank, pm.crowding, pm.contribution FROM pareto_set ps "
            "JOIN pareto_member pm ON pm.pareto_set_id = ps.pareto_set_id "
            f"WHERE {where} ORDER BY ps.pareto_set_id, pm.evaluation_id", (study_id,))
        return self._result(columns, rows, _PARETO_KINDS)

    def fits(self, study):
        """One row per surrogate fit of the study: the columns of v_fits with the remaining error
        measures, `has_variance` as a boolean, and the JSON columns parsed (`inputs`,
        `hyperparameters`, `fit_options`, `fixed_variables`); the seed unsigned."""
        _, name = self._study(study)
        columns, rows = self._backend.query(
            "SELECT v.fit_id, v.study, v.ordinal, v.response, v.surrogate, v.kind, v.condition, "
            "v.n_train, v.n_inputs, v.seed, v.termination, f.message, v.fit_time_s, "
            "v.error_normalizer, v.loo_mode, v.loo_mean_error, v.loo_max_error, "
            "v.loo_min_error, v.loo_rmse, v.loo_mae, f.loo_max_abs, v.loo_r2, v.loo_press, "
            "v.test_sample_id, v.test_n, v.test_mean_error, v.test_max_error, "
            "v.test_min_error, v.test_rmse, f.test_mae, f.test_max_abs, v.test_r2, "
            "v.parent_fit_id, v.fixed_variables, f.fixed_source, v.loo_mean_ratio, "
            "v.loo_max_ratio, v.test_mean_ratio, v.test_max_ratio, f.has_variance, f.inputs, "
            "f.hyperparameters, f.fit_options, f.data_fingerprint, f.created_at "
            "FROM v_fits v JOIN surrogate_fit f ON f.fit_id = v.fit_id "
            "WHERE v.study = ? ORDER BY v.fit_id", (name,))
        return self._result(columns, rows, _FIT_KINDS)

    def samples(self, study):
        """One row per sample (OLH or augmentation) of the study, ordered by ordinal: generator,
        seed (unsigned), size, settings (parsed), the space-filling measures, and `points`, the
        sample_point rows recorded for it."""
        study_id, _ = self._study(study)
        columns, rows = self._backend.query(
            "SELECT s.sample_id, s.ordinal, s.generator, s.seed, s.size, s.settings, s.phi_p, "
            "s.min_distance, s.created_at, (SELECT count(*) FROM sample_point sp "
            "WHERE sp.sample_id = s.sample_id) AS points FROM sample s WHERE s.study_id = ? "
            "ORDER BY s.ordinal", (study_id,))
        return self._result(columns, rows, _SAMPLE_KINDS)

    def hhc_updates(self, study):
        """One row per controller update of every HHC run of the study's evaluations (the view
        v_hhc_updates, ordered by evaluation and update; update 0 is the uncontrolled response):
        cost J, weight c_wu, peak deflection, j_v, j_p, the re-solve's residuals, and `u_deg`,
        `z` and `z_predicted` as parsed lists (docs/schema.md)."""
        self._study(study)
        columns, rows = self._backend.query(
            'SELECT * FROM v_hhc_updates WHERE study = ? ORDER BY evaluation_id, "update"',
            (study,))
        return self._result(columns, rows, _HHC_UPDATE_KINDS)


def open(path, pandas=None, timeout_s=30.0):  # noqa: A001 (rotorstudy.open is the API)
    """Opens the store at `path` read-only and checks its schema version.

    path: an SQLite file's path, or a postgresql:// (postgres://) URL of a PostgreSQL store, as
    the binary's --db takes it (docs/python.md).
    pandas: None (default) uses pandas when it is importable and ROTORSTUDY_NO_PANDAS is unset;
    False never does (lists of dicts); True requires it.
    Raises DatabaseNotFoundError (a missing file or database; none is created),
    ConnectionFailedError (a PostgreSQL server that cannot be reached), NotADatabaseError,
    SchemaVersionError (a newer schema than this reader knows, or an older one).
    """
    pandas_module = _load_pandas(pandas)
    backend = open_backend(path, timeout_s=timeout_s)
    where = backend.location  # a URL without its password
    try:
        version = backend.schema_version()
        if version == 0:
            raise NotADatabaseError(
                f"'{where}' is not a rotorstudy database (it records no schema version)")
        if version > SCHEMA_VERSION:
            raise SchemaVersionError(
                f"database '{where}' has schema version {version}, newer than this reader knows "
                f"(versions {KNOWN_SCHEMA_VERSIONS[0]}-{SCHEMA_VERSION}); use the python/ "
                "reader of the rotorstudy that wrote it")
        if version < SCHEMA_VERSION:
            raise SchemaVersionError(
                f"database '{where}' has schema version {version}, older than this reader reads "
                f"({SCHEMA_VERSION}); run `rotorstudy db upgrade --db {where}` first")
    except BaseException:
        backend.close()
        raise
    return Reader(backend, pandas_module)
