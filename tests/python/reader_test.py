#!/usr/bin/env python3
"""Tests of the Python reader (python/rotorstudy) on databases made by the real binary.

Every value the reader returns is checked against the same data read with plain sqlite3, in the
pandas mode and in the list-of-dicts mode, and the two modes against each other. Run by ctest
(tests/python/CMakeLists.txt) with ROTORSTUDY_BINARY, ROTORSTUDY_SOURCE_DIR and PYTHONPATH set.
"""

import datetime
import json
import math
import os
import pathlib
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

SOURCE_DIR = pathlib.Path(os.environ.get("ROTORSTUDY_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("ROTORSTUDY_BINARY", str(SOURCE_DIR / "build/cli/rotorstudy"))
sys.path.insert(0, str(SOURCE_DIR / "python"))

import rotorstudy  # noqa: E402
from rotorstudy.columns import is_missing  # noqa: E402

try:
    import pandas as pd
except ImportError:  # bootstrap installs python3-pandas; CI must have it
    pd = None

UTC = datetime.timezone.utc
BENCH = SOURCE_DIR / "examples" / "benchmarks"

# A command study whose program returns a detail JSON, and fails (as data) where x1 > 1.5.
MODEL = r'''
import json, sys
d = json.load(sys.stdin)
x1, x2 = d["x"]
if x1 > 1.5:
    json.dump({"failed": "x1 above 1.5"}, sys.stdout)
else:
    json.dump({"f": x1 * x1 + x2 * x2, "g": x1 + x2 - 0.5,
               "detail": {"history": [x1, x2, 0.5], "label": "run", "nested": {"n": 3}}},
              sys.stdout)
'''

COMMAND_SPEC = '''
[study]
name = "detail.cmd-study"
seed = 11
description = "command study with detail JSON"

[problem]
kind = "command"
argv = ["/usr/bin/python3", "model.py"]
version = "1"
objectives = ["f"]
constraints = ["g"]

[[design_variables]]
name = "x1"
lower = -2.0
upper = 2.0
units = "m"

[[design_variables]]
name = "x2"
lower = -2.0
upper = 2.0
units = "m"

[[outputs]]
name = "f"
units = "m^2"

[[outputs]]
name = "g"
units = "m"
'''

_tmp = None
DB = None


def rs(*args):
    """Runs `rotorstudy --quiet --db DB args…` and returns stdout; fails the setup otherwise."""
    r = subprocess.run([BINARY, "--quiet", "--db", str(DB), *map(str, args)],
                       cwd=_tmp.name, capture_output=True, text=True, timeout=240)
    if r.returncode != 0:
        raise RuntimeError(f"rotorstudy {' '.join(map(str, args))} exited {r.returncode}:\n"
                           f"{r.stdout}\n{r.stderr}")
    return r.stdout


def setUpModule():
    global _tmp, DB
    _tmp = tempfile.TemporaryDirectory(prefix="rotorstudy-pyreader-")
    DB = pathlib.Path(_tmp.name) / "study.db"
    # A benchmark study: a sample and a test sample drained by a worker, and a kriging fit.
    rs("study", "create", "--spec", BENCH / "branin.toml")
    rs("sample", "branin", "--olh", 20)
    rs("sample", "branin", "--olh", 8)
    rs("worker", "--study", "branin", "--until-idle")
    rs("fit", "branin", "--surrogate", "kriging", "--response", "f", "--test-sample", 2)
    rs("fit", "branin", "--surrogate", "poly", "--response", "f")
    # EGO on Branin, and multi-objective EGO on ZDT1 with two recorded Pareto sets.
    rs("study", "create", "--spec", BENCH / "branin_ego.toml")
    rs("ego", "run", "branin-ego", "--jobs", 1)
    rs("study", "create", "--spec", BENCH / "zdt1_ego.toml")
    rs("ego", "run", "zdt1-ego", "--jobs", 1)
    rs("pareto", "zdt1-ego")
    rs("pareto", "zdt1-ego", "--reference", "2,12")
    # A command study: results with detail, a failure, and one evaluation left queued.
    (pathlib.Path(_tmp.name) / "model.py").write_text(MODEL)
    (pathlib.Path(_tmp.name) / "cmd.toml").write_text(COMMAND_SPEC)
    rs("study", "create", "--spec", pathlib.Path(_tmp.name) / "cmd.toml")
    rs("enqueue", "detail.cmd-study", "--point", "0.25,0.5", "--point", "1.75,0", "--point",
       "0.5,0.5")
    rs("worker", "--study", "detail.cmd-study", "--until-idle")
    rs("enqueue", "detail.cmd-study", "--point", "-1,-1")


def tearDownModule():
    _tmp.cleanup()


def raw(sql, params=()):
    """Plain sqlite3: column names and rows."""
    with sqlite3.connect(f"file:{DB}?mode=ro", uri=True) as c:
        cur = c.execute(sql, params)
        return [d[0] for d in cur.description], cur.fetchall()


def raw_dicts(sql, params=()):
    columns, rows = raw(sql, params)
    return [dict(zip(columns, r)) for r in rows]


def records(result):
    """Rows of either mode as a list of dicts with None for every missing value and plain
    Python values (Timestamp -> datetime, numpy scalars -> Python)."""
    if isinstance(result, list):
        return [{k: (None if is_missing(v) else v) for k, v in r.items()} for r in result]
    out = []
    for row in result.to_dict("records"):
        rec = {}
        for k, v in row.items():
            if not isinstance(v, (list, dict)) and is_missing(v):
                v = None
            elif hasattr(v, "to_pydatetime"):
                v = v.to_pydatetime()
            elif hasattr(v, "item"):
                v = v.item()
            rec[k] = v
        out.append(rec)
    return out


def iso(text):
    return None if text is None else datetime.datetime.fromisoformat(
        text.replace("Z", "+00:00"))


def unix(seconds):
    return None if seconds is None else datetime.datetime.fromtimestamp(seconds, tz=UTC)


def same(a, b):
    """Equal values of equal kinds: True is not 1, and datetimes agree to the microsecond."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, float) and isinstance(b, float) and math.isinf(a) and math.isinf(b):
        return a == b
    if isinstance(a, datetime.datetime) and isinstance(b, datetime.datetime):
        return abs((a - b).total_seconds()) < 1e-6
    return a == b


class ReaderChecks:
    """Checks shared by both modes; the test classes below open the reader in one mode each."""

    pandas = False

    def setUp(self):
        if self.pandas and pd is None:
            if os.environ.get("CI"):
                self.fail("pandas is missing (scripts/bootstrap.sh installs python3-pandas)")
            self.skipTest("pandas is not installed (scripts/bootstrap.sh installs python3-pandas)")
        self.db = rotorstudy.open(DB, pandas=self.pandas)
        self.addCleanup(self.db.close)

    def check_rows(self, result, expected, label):
        got = records(result)
        self.assertEqual(len(got), len(expected), label)
        for i, (g, e) in enumerate(zip(got, expected)):
            self.assertEqual(list(g.keys()), list(e.keys()), f"{label} row {i} keys")
            for k in e:
                self.assertTrue(same(g[k], e[k]), f"{label} row {i} {k}: {g[k]!r} != {e[k]!r}")
        return got

    def check_frame_dtypes(self, result, dtypes):
        if not self.pandas:
            return
        self.assertIsInstance(result, pd.DataFrame)
        for column, dtype in dtypes.items():
            self.assertEqual(str(result[column].dtype), dtype, column)

    def check_types(self, result, types):
        """List mode: every non-missing value of a column has the Python type."""
        if self.pandas:
            return
        self.assertIsInstance(result, list)
        for row in result:
            for column, t in types.items():
                if row[column] is not None:
                    self.assertIsInstance(row[column], t, f"{column}: {row[column]!r}")

    # ---------------------------------------------------------------------------------- studies
    def test_studies_match_the_study_table_with_unsigned_seeds_and_progress(self):
        rows = raw_dicts("SELECT s.*, p.* FROM study s JOIN v_study_progress p ON p.study = s.name "
                         "ORDER BY s.study_id")
        expected = [{
            "study_id": r["study_id"], "name": r["name"], "kind": r["kind"],
            "description": r["description"], "seed": r["seed"] % 2**64,
            "fidelity": r["fidelity"], "evaluator_identity": r["evaluator_identity"],
            "max_attempts": r["max_attempts"], "created_at": unix(r["created_at"]),
            "spec_path": r["spec_path"], "spec_sha256": r["spec_sha256"],
            "evaluations_view": "v_evaluations_" + r["name"].replace("-", "_").replace(".", "_"),
            "total": r["total"], "queued": r["queued"], "running": r["running"],
            "done": r["done"], "failed": r["failed"], "cancelled": r["cancelled"]}
            for r in rows]
        result = self.db.studies()
        got = self.check_rows(result, expected, "studies")
        self.assertEqual([g["name"] for g in got],
                         ["branin", "branin-ego", "zdt1-ego", "detail.cmd-study"])
        self.check_frame_dtypes(result, {"seed": "uint64", "created_at": "datetime64[ns, UTC]",
                                         "total": "int64"})
        self.check_types(result, {"seed": int, "created_at": datetime.datetime})
        # Every named view exists in the file.
        for g in got:
            self.assertEqual(len(raw(f'SELECT * FROM "{g["evaluations_view"]}" LIMIT 0')[1]), 0)

    def test_variables_and_outputs_with_units_and_roles(self):
        variables = records(self.db.variables("detail.cmd-study"))
        self.assertEqual([(v["name"], v["lower_bound"], v["upper_bound"], v["units"])
                          for v in variables], [("x1", -2.0, 2.0, "m"), ("x2", -2.0, 2.0, "m")])
        outputs = records(self.db.outputs("detail.cmd-study"))
        self.assertEqual([(o["name"], o["role"], o["units"]) for o in outputs],
                         [("f", "objective", "m^2"), ("g", "constraint", "m")])

    # ------------------------------------------------------------------------------ evaluations
    def expected_evaluations(self, study, view, detail):
        sql = f'SELECT v.*, r.detail_json FROM "{view}" v LEFT JOIN result r ' \
              "ON r.result_id = v.result_id ORDER BY v.evaluation_id"
        out = []
        for r in raw_dicts(sql):
            e = {}
            for k, v in r.items():
                if k == "detail_json":
                    continue
                if k in ("cached", "feasible"):
                    v = None if v is None else bool(v)
                elif k in ("queued_at", "started_at", "finished_at"):
                    v = iso(v)
                e[k] = v
            if detail:
                e["detail"] = None if r["detail_json"] is None else json.loads(r["detail_json"])
            out.append(e)
        return out

    def test_evaluations_match_each_study_view_in_rows_values_and_types(self):
        for study, view in [("branin", "v_evaluations_branin"),
                            ("branin-ego", "v_evaluations_branin_ego"),
                            ("zdt1-ego", "v_evaluations_zdt1_ego"),
                            ("detail.cmd-study", "v_evaluations_detail_cmd_study")]:
            with self.subTest(study=study):
                count = raw(f'SELECT count(*) FROM "{view}"')[1][0][0]
                self.assertGreater(count, 0)
                result = self.db.evaluations(study)
                self.check_rows(result, self.expected_evaluations(study, view, False), study)
                self.check_frame_dtypes(result, {
                    "evaluation_id": "int64", "sample_id": "Int64", "result_id": "Int64",
                    "cached": "boolean", "feasible": "boolean", "wall_time_s": "float64",
                    "queued_at": "datetime64[ns, UTC]", "finished_at": "datetime64[ns, UTC]",
                    "x1": "float64", "x2": "float64", "status": "object"})
                self.check_types(result, {
                    "evaluation_id": int, "cached": bool, "feasible": bool, "x1": float,
                    "queued_at": datetime.datetime, "status": str})

    def test_evaluations_columns_are_the_views_in_order(self):
        columns, _ = raw('SELECT * FROM "v_evaluations_zdt1_ego" LIMIT 0')
        result = self.db.evaluations("zdt1-ego")
        keys = list(result.columns) if self.pandas else list(result[0].keys())
        self.assertEqual(keys, columns)
        self.assertEqual(keys[-6:], ["x1", "x2", "x3", "x4", "f1", "f2"])

    def test_evaluations_parse_the_detail_json_when_asked(self):
        result = self.db.evaluations("detail.cmd-study", detail=True)
        expected = self.expected_evaluations("detail.cmd-study",
                                             "v_evaluations_detail_cmd_study", True)
        got = self.check_rows(result, expected, "detail")
        by_x = {(g["x1"], g["x2"]): g for g in got}
        ok = by_x[(0.25, 0.5)]
        self.assertEqual(ok["detail"], {"history": [0.25, 0.5, 0.5], "label": "run",
                                        "nested": {"n": 3}})
        self.assertIs(ok["feasible"], False)  # g = 0.25 > 0
        self.assertIs(by_x[(0.5, 0.5)]["feasible"], False)
        failed = by_x[(1.75, 0.0)]
        self.assertEqual(failed["status"], "failed")
        self.assertIsNone(failed["feasible"])
        self.assertIsNone(failed["f"])
        self.assertIn("x1 above 1.5", failed["error"])
        queued = by_x[(-1.0, -1.0)]
        self.assertEqual(queued["status"], "queued")
        self.assertIsNone(queued["started_at"])
        self.assertIsNone(queued["result_id"])
        self.assertIsNone(queued["detail"])
        if self.pandas:
            self.assertTrue(pd.isna(result.loc[result.status == "queued", "started_at"]).all())
            self.assertEqual(str(result["detail"].dtype), "object")
        plain = self.db.evaluations("detail.cmd-study")
        self.assertNotIn("detail", list(plain.columns) if self.pandas else plain[0])

    def test_the_detail_column_can_be_named_and_never_shadows_a_study_column(self):
        named = records(self.db.evaluations("detail.cmd-study", detail="detail_json"))
        self.assertEqual(list(named[0])[-1], "detail_json")
        by_x = {(r["x1"], r["x2"]): r for r in named}
        self.assertEqual(by_x[(0.25, 0.5)]["detail_json"]["nested"], {"n": 3})
        for taken in ("x1", "F", "status"):
            with self.subTest(column=taken):
                with self.assertRaises(ValueError) as ctx:
                    self.db.evaluations("detail.cmd-study", detail=taken)
                self.assertIn("already has a column", str(ctx.exception))

    def test_feasible_rows_filter_as_booleans(self):
        result = self.db.evaluations("branin")
        expected = raw("SELECT count(*) FROM v_evaluations_branin WHERE feasible = 1")[1][0][0]
        if self.pandas:
            self.assertEqual(int(result["feasible"].fillna(False).sum()), expected)
            best = result[result.feasible.fillna(False)].sort_values("f").iloc[0]
        else:
            self.assertEqual(sum(1 for r in result if r["feasible"]), expected)
            best = min((r for r in result if r["feasible"]), key=lambda r: r["f"])
        v_best = raw_dicts("SELECT evaluation_id, value FROM v_best_branin")[0]
        self.assertEqual(int(best["evaluation_id"]), v_best["evaluation_id"])
        self.assertEqual(float(best["f"]), v_best["value"])

    # ----------------------------------------------------------------------------- EGO, Pareto
    def test_ego_progress_matches_v_ego_progress(self):
        expected = raw_dicts("SELECT * FROM v_ego_progress WHERE study = 'branin-ego' "
                             "ORDER BY run, iteration")
        for e in expected:
            e["improved"] = None if e["improved"] is None else bool(e["improved"])
        iterations = raw("SELECT count(*) FROM ego_iteration i JOIN ego_run r USING (ego_run_id) "
                         "JOIN study s USING (study_id) WHERE s.name = 'branin-ego'")[1][0][0]
        self.assertEqual(len(expected), iterations)
        self.assertGreaterEqual(iterations, 2)
        result = self.db.ego_progress("branin-ego")
        self.check_rows(result, expected, "ego_progress")
        self.check_frame_dtypes(result, {"improved": "boolean", "w": "float64", "run": "int64"})
        self.check_types(result, {"improved": bool, "w": float, "iteration": int})
        self.assertEqual(records(self.db.ego_progress("branin")), [])

    def test_pareto_returns_every_recorded_set_with_parsed_json(self):
        sets = raw_dicts("SELECT ps.* FROM pareto_set ps JOIN study s USING (study_id) "
                         "WHERE s.name = 'zdt1-ego' ORDER BY pareto_set_id")
        self.assertEqual(len(sets), 2)
        result = self.db.pareto("zdt1-ego")
        got = records(result)
        self.assertEqual(len(got), sum(s["size"] for s in sets))
        members = raw_dicts("SELECT * FROM pareto_member ORDER BY pareto_set_id, evaluation_id")
        for g, m in zip(got, members):
            s = next(s for s in sets if s["pareto_set_id"] == m["pareto_set_id"])
            self.assertEqual(g["pareto_set_id"], m["pareto_set_id"])
            self.assertEqual(g["evaluation_id"], m["evaluation_id"])
            self.assertTrue(same(g["crowding"], m["crowding"]))
            self.assertEqual(g["contribution"], m["contribution"])
            self.assertEqual(g["hypervolume"], s["hypervolume"])
            self.assertEqual(g["objectives"], ["f1", "f2"])
            self.assertEqual(g["reference_point"], json.loads(s["reference_point"]))
            self.assertTrue(same(g["created_at"], unix(s["created_at"])))
        self.assertEqual(got[-1]["reference_point"], [2.0, 12.0])
        self.assertEqual(got[-1]["reference_rule"], "explicit")
        self.assertTrue(any(math.isinf(g["crowding"]) for g in got))
        self.check_frame_dtypes(result, {"crowding": "float64", "objectives": "object",
                                         "created_at": "datetime64[ns, UTC]"})

    def test_pareto_latest_is_v_pareto(self):
        expected = raw_dicts("SELECT pareto_set_id, evaluation_id, hypervolume, crowding "
                             "FROM v_pareto WHERE study = 'zdt1-ego' ORDER BY evaluation_id")
        got = records(self.db.pareto("zdt1-ego", latest=True))
        self.assertEqual([(g["pareto_set_id"], g["evaluation_id"], g["hypervolume"])
                          for g in got],
                         [(e["pareto_set_id"], e["evaluation_id"], e["hypervolume"])
                          for e in expected])
        self.assertEqual(records(self.db.pareto("branin")), [])

    # ------------------------------------------------------------------------------ fits, samples
    def test_fits_match_surrogate_fit_with_errors_and_parsed_hyperparameters(self):
        rows = raw_dicts("SELECT f.*, v.loo_mean_ratio FROM surrogate_fit f "
                         "JOIN v_fits v USING (fit_id) WHERE v.study = 'branin' ORDER BY fit_id")
        self.assertEqual(len(rows), 2)
        result = self.db.fits("branin")
        got = records(result)
        self.assertEqual(len(got), 2)
        for g, r in zip(got, rows):
            for k in ("fit_id", "response", "surrogate", "n_train", "loo_mean_error",
                      "loo_max_error", "loo_rmse", "loo_r2", "test_mean_error", "test_max_error",
                      "test_rmse", "test_r2", "test_n", "test_sample_id", "error_normalizer",
                      "termination", "message", "data_fingerprint"):
                self.assertEqual(g[k], r[k], k)
            self.assertEqual(g["seed"], r["seed"] % 2**64)
            self.assertEqual(g["hyperparameters"], json.loads(r["hyperparameters"]))
            self.assertEqual(g["fit_options"], json.loads(r["fit_options"]))
            self.assertEqual(g["inputs"], ["x1", "x2"])
            self.assertIs(g["has_variance"], bool(r["has_variance"]))
            self.assertTrue(same(g["created_at"], unix(r["created_at"])))
        self.assertEqual(got[0]["hyperparameters"]["type"], "kriging")
        self.assertIsInstance(got[0]["hyperparameters"]["theta"], list)
        self.assertEqual(got[0]["test_sample_id"], 2)
        self.assertIsNone(got[1]["test_sample_id"])
        self.check_frame_dtypes(result, {"has_variance": "boolean", "loo_r2": "float64",
                                         "test_sample_id": "Int64", "seed": "uint64"})
        self.assertEqual(records(self.db.fits("zdt1-ego")), [])

    def test_samples_match_the_sample_table(self):
        for study in ("branin", "zdt1-ego"):
            with self.subTest(study=study):
                rows = raw_dicts("SELECT sa.*, (SELECT count(*) FROM sample_point sp WHERE "
                                 "sp.sample_id = sa.sample_id) AS points FROM sample sa JOIN "
                                 "study s USING (study_id) WHERE s.name = ? ORDER BY ordinal",
                                 (study,))
                expected = [{
                    "sample_id": r["sample_id"], "ordinal": r["ordinal"],
                    "generator": r["generator"], "seed": r["seed"] % 2**64, "size": r["size"],
                    "settings": json.loads(r["settings"]), "phi_p": r["phi_p"],
                    "min_distance": r["min_distance"], "created_at": unix(r["created_at"]),
                    "points": r["points"]} for r in rows]
                result = self.db.samples(study)
                self.check_rows(result, expected, study)
                self.check_frame_dtypes(result, {"seed": "uint64", "settings": "object"})
        # ZDT1's sample seed has the top bit set: stored negative, read as its unsigned value.
        stored = raw("SELECT sample.seed FROM sample JOIN study USING (study_id) "
                     "WHERE name = 'zdt1-ego'")[1][0][0]
        self.assertLess(stored, 0)
        self.assertEqual(records(self.db.samples("zdt1-ego"))[0]["seed"], stored + 2**64)
        self.assertEqual([s["size"] for s in records(self.db.samples("branin"))], [20, 8])

    # --------------------------------------------------------------------------------- refusals
    def test_unknown_study_is_refused_with_the_close_names(self):
        for method in ("evaluations", "ego_progress", "pareto", "fits", "samples", "variables"):
            with self.subTest(method=method):
                with self.assertRaises(rotorstudy.StudyNotFoundError) as ctx:
                    getattr(self.db, method)("branin-eg")
                self.assertIn("no study 'branin-eg'", str(ctx.exception))
                self.assertIn("did you mean 'branin-ego'", str(ctx.exception))
                self.assertIsInstance(ctx.exception, LookupError)

    def test_study_names_are_not_view_slugs(self):
        # The view of "detail.cmd-study" is v_evaluations_detail_cmd_study; the slug is no name.
        with self.assertRaises(rotorstudy.StudyNotFoundError):
            self.db.evaluations("detail_cmd_study")

    def test_hhc_updates_of_a_study_without_hhc_is_empty(self):
        rows = self.db.hhc_updates("branin")
        self.assertEqual(len(rows), 0)

    def test_the_connection_is_read_only(self):
        before = DB.read_bytes()
        with self.assertRaises(sqlite3.OperationalError):
            self.db.sql("DELETE FROM evaluation")
        self.assertEqual(DB.read_bytes(), before)
        self.assertEqual(records(self.db.sql("SELECT count(*) AS n FROM study")), [{"n": 4}])


class PandasModeTest(ReaderChecks, unittest.TestCase):
    pandas = True

    def test_returns_dataframes(self):
        self.assertTrue(self.db.uses_pandas)
        self.assertIsInstance(self.db.evaluations("branin"), pd.DataFrame)

    def test_empty_results_keep_their_columns_and_dtypes(self):
        empty = self.db.pareto("branin")
        self.assertEqual(len(empty), 0)
        self.assertEqual(str(empty["crowding"].dtype), "float64")
        self.assertEqual(str(empty["created_at"].dtype), "datetime64[ns, UTC]")

    def test_both_modes_give_the_same_keys_and_values(self):
        with rotorstudy.open(DB, pandas=False) as plain:
            for name, call in [
                    ("studies", lambda db: db.studies()),
                    ("evaluations", lambda db: db.evaluations("detail.cmd-study", detail=True)),
                    ("evaluations", lambda db: db.evaluations("zdt1-ego")),
                    ("ego_progress", lambda db: db.ego_progress("zdt1-ego")),
                    ("pareto", lambda db: db.pareto("zdt1-ego")),
                    ("fits", lambda db: db.fits("branin")),
                    ("samples", lambda db: db.samples("branin"))]:
                with self.subTest(method=name):
                    a, b = records(call(self.db)), records(call(plain))
                    self.assertEqual(len(a), len(b))
                    for x, y in zip(a, b):
                        self.assertEqual(list(x), list(y))
                        for k in x:
                            self.assertTrue(same(x[k], y[k]), f"{name}.{k}: {x[k]!r} {y[k]!r}")


class ListModeTest(ReaderChecks, unittest.TestCase):
    pandas = False

    def test_returns_lists_of_dicts(self):
        self.assertFalse(self.db.uses_pandas)
        result = self.db.evaluations("branin")
        self.assertIsInstance(result, list)
        self.assertIsInstance(result[0], dict)


class OpenTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="rotorstudy-pyreader-open-")
        self.addCleanup(self.dir.cleanup)

    def copy_with_version(self, version):
        path = pathlib.Path(self.dir.name) / f"v{version}.db"
        with sqlite3.connect(f"file:{DB}?mode=ro", uri=True) as src, \
                sqlite3.connect(path) as dst:
            src.backup(dst)
            dst.execute(f"PRAGMA user_version = {version}")
        return path

    def test_missing_file_is_refused_and_not_created(self):
        path = pathlib.Path(self.dir.name) / "nothing.db"
        with self.assertRaises(rotorstudy.DatabaseNotFoundError) as ctx:
            rotorstudy.open(path)
        self.assertIn("no database at", str(ctx.exception))
        self.assertIsInstance(ctx.exception, FileNotFoundError)
        self.assertFalse(path.exists())

    def test_directory_and_empty_file_are_refused(self):
        with self.assertRaises(rotorstudy.NotADatabaseError):
            rotorstudy.open(self.dir.name)
        empty = pathlib.Path(self.dir.name) / "empty.db"
        empty.touch()
        with self.assertRaises(rotorstudy.NotADatabaseError) as ctx:
            rotorstudy.open(empty)
        self.assertIn("is empty", str(ctx.exception))
        self.assertEqual(empty.stat().st_size, 0)
        text = pathlib.Path(self.dir.name) / "text.db"
        text.write_text("not sqlite at all, just some text that is long enough " * 20)
        with self.assertRaises(rotorstudy.NotADatabaseError):
            rotorstudy.open(text)
        foreign = pathlib.Path(self.dir.name) / "foreign.db"
        with sqlite3.connect(foreign) as c:
            c.execute("CREATE TABLE t (x)")
        with self.assertRaises(rotorstudy.NotADatabaseError) as ctx:
            rotorstudy.open(foreign)
        self.assertIn("not a rotorstudy database", str(ctx.exception))

    def test_newer_schema_is_refused_naming_both_versions(self):
        path = self.copy_with_version(rotorstudy.SCHEMA_VERSION + 1)
        with self.assertRaises(rotorstudy.SchemaVersionError) as ctx:
            rotorstudy.open(path)
        message = str(ctx.exception)
        self.assertIn(f"schema version {rotorstudy.SCHEMA_VERSION + 1}, newer", message)
        self.assertIn(str(rotorstudy.SCHEMA_VERSION), message)

    def test_older_schema_is_refused_with_the_upgrade_command(self):
        path = self.copy_with_version(rotorstudy.SCHEMA_VERSION - 1)
        with self.assertRaises(rotorstudy.SchemaVersionError) as ctx:
            rotorstudy.open(path)
        self.assertIn("older", str(ctx.exception))
        self.assertIn("rotorstudy db upgrade", str(ctx.exception))

    def test_the_fixture_databases_of_past_versions_are_refused_as_older(self):
        for fixture in sorted((SOURCE_DIR / "tests" / "data").glob("schema_v*.db")):
            with self.subTest(fixture=fixture.name):
                path = pathlib.Path(self.dir.name) / fixture.name  # a copy: the tree stays clean
                shutil.copy(fixture, path)
                with self.assertRaises(rotorstudy.SchemaVersionError) as ctx:
                    rotorstudy.open(path)
                version = int(fixture.stem.split("_v")[1])
                self.assertIn(f"schema version {version}, older", str(ctx.exception))

    def test_the_reader_knows_the_binarys_schema(self):
        # A new migration must be checked against the reader: raise SCHEMA_VERSION in
        # python/rotorstudy/reader.py once its queries read the new schema.
        latest = max(int(p.name[:4]) for p in (SOURCE_DIR / "migrations").glob("[0-9]*.sql"))
        self.assertEqual(rotorstudy.SCHEMA_VERSION, latest,
                         "migrations/ and python/rotorstudy disagree on the schema version")
        self.assertEqual(raw("PRAGMA user_version")[1][0][0], rotorstudy.SCHEMA_VERSION)
        with rotorstudy.open(DB, pandas=False) as db:
            self.assertEqual(db.schema_version, rotorstudy.SCHEMA_VERSION)

    def test_a_postgresql_url_without_a_server_is_refused_without_its_password(self):
        # Port 1 of the loopback: nothing listens, the connection is refused at once. The
        # reader on a real server is tests/python/reader_postgres_test.py.
        with self.assertRaises(rotorstudy.ConnectionFailedError) as ctx:
            rotorstudy.open("postgresql://reader:secret@127.0.0.1:1/rotor", timeout_s=5)
        self.assertIn("cannot connect to 'postgresql://reader:***@127.0.0.1:1/rotor'",
                      str(ctx.exception))
        self.assertNotIn("secret", str(ctx.exception))
        self.assertIsInstance(ctx.exception, ConnectionError)

    def test_the_environment_variable_hides_pandas(self):
        old = os.environ.get(rotorstudy.NO_PANDAS_ENV)
        os.environ[rotorstudy.NO_PANDAS_ENV] = "1"
        try:
            with rotorstudy.open(DB) as db:
                self.assertFalse(db.uses_pandas)
                self.assertIsInstance(db.studies(), list)
        finally:
            if old is None:
                del os.environ[rotorstudy.NO_PANDAS_ENV]
            else:
                os.environ[rotorstudy.NO_PANDAS_ENV] = old

    def test_without_pandas_installed_the_default_is_lists_and_pandas_true_says_why(self):
        saved = sys.modules.get("pandas")
        sys.modules["pandas"] = None  # makes `import pandas` raise ImportError
        try:
            with rotorstudy.open(DB) as db:
                self.assertFalse(db.uses_pandas)
                self.assertIsInstance(db.evaluations("branin"), list)
            with self.assertRaises(ImportError) as ctx:
                rotorstudy.open(DB, pandas=True)
            self.assertIn("python3-pandas", str(ctx.exception))
        finally:
            if saved is None:
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved

    def test_paths_with_spaces_and_uri_characters_open(self):
        path = pathlib.Path(self.dir.name) / "my study #1?.db"
        shutil.copy(self.copy_with_version(rotorstudy.SCHEMA_VERSION), path)
        with rotorstudy.open(path, pandas=False) as db:
            self.assertEqual(len(db.studies()), 4)


class ConcurrentReadTest(unittest.TestCase):
    def test_reading_while_workers_write_neither_fails_nor_blocks_them(self):
        with tempfile.TemporaryDirectory(prefix="rotorstudy-pyreader-live-") as tmp:
            db = pathlib.Path(tmp) / "live.db"

            def run(*args):
                return subprocess.run([BINARY, "--quiet", "--db", str(db), *map(str, args)],
                                      cwd=tmp, capture_output=True, text=True, timeout=240)

            self.assertEqual(run("study", "create", "--spec", BENCH / "branin.toml").returncode, 0)
            self.assertEqual(run("sample", "branin", "--olh", 400).returncode, 0)
            worker = subprocess.Popen(
                [BINARY, "--quiet", "--db", str(db), "worker", "--jobs", "2", "--until-idle"],
                cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            reads, done_counts = 0, []
            with rotorstudy.open(db, pandas=False) as reader:
                while worker.poll() is None or reads == 0:
                    rows = reader.evaluations("branin")
                    self.assertEqual(len(rows), 400)
                    done = [r for r in rows if r["status"] == "done"]
                    # One snapshot: every done evaluation has its result and its value.
                    for r in done:
                        self.assertIsNotNone(r["result_id"])
                        self.assertIsInstance(r["f"], float)
                        self.assertIs(r["feasible"], True)
                    done_counts.append(len(done))
                    reads += 1
                out, err = worker.communicate(timeout=240)
                self.assertEqual(worker.returncode, 0, err)
                final = reader.evaluations("branin")
            self.assertEqual(done_counts, sorted(done_counts))  # progress only moves forward
            self.assertEqual(sum(r["status"] == "done" for r in final), 400)
            self.assertGreater(reads, 1)


class ExampleTest(unittest.TestCase):
    def test_example_script_runs_in_both_modes(self):
        script = SOURCE_DIR / "examples" / "python" / "read_study.py"
        for extra_env in ({}, {rotorstudy.NO_PANDAS_ENV: "1"}):
            with self.subTest(env=extra_env):
                env = dict(os.environ, **extra_env)
                r = subprocess.run([sys.executable, str(script), str(DB), "branin"],
                                   capture_output=True, text=True, env=env, timeout=120)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn("branin", r.stdout)
                self.assertIn("best feasible", r.stdout)
        r = subprocess.run([sys.executable, str(script), str(DB), "zdt1-ego"],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("Pareto", r.stdout)
        r = subprocess.run([sys.executable, str(script), str(DB), "nope"],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no study 'nope'", r.stderr)


if __name__ == "__main__":
    unittest.main()
