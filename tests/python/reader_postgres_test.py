#!/usr/bin/env python3
"""The Python reader on a real PostgreSQL 15 store (issue 21 item 5): PostgresBackend.

The test starts its own cluster (postgres_cluster.py: initdb and pg_ctl on a Unix socket, as
`nobody` under root) and fails, never skips, when it cannot start or psycopg2 is missing. The
real binary makes the studies on PostgreSQL — Branin sampled twice, drained by a worker and
fitted (kriging with a test sample, and a polynomial); EGO on Branin; EHVI EGO on ZDT1 with two
Pareto sets; a `command` study with detail JSON, a failure, a cancelled and a queued evaluation;
an HHC study (one controlled rotor evaluation at fidelity "fast") — and `rotorstudy db copy`
copies them into an SQLite file. Every reader method must then return the same keys, values,
types and order on both stores, with pandas and without. Also: the connection is read-only (a
write, a second statement, a `COMMIT;` inside the text, a session that turns the default off),
placeholders and `%` are translated, each query sees the workers' newest commits, and a missing
database, an empty one and a newer schema are refused with their messages.
"""

import json
import os
import pathlib
import sqlite3
import subprocess
import sys
import tempfile
import unittest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import postgres_cluster  # noqa: E402
import reader_test as base  # noqa: E402  (MODEL, COMMAND_SPEC, records, same; no fixtures)

import rotorstudy  # noqa: E402  (reader_test puts python/ on the path)

pd = base.pd
BINARY = base.BINARY
BENCH = base.BENCH
ROTOR = base.SOURCE_DIR / "examples" / "rotor"

CLUSTER = None
TMP = None
PG = None   # the URI of the database the studies were made in
COPY = None  # the SQLite copy of it

STUDIES = ["branin", "branin-ego", "zdt1-ego", "detail.cmd-study", "baseline-dual-servo-hhc"]


def rs(db, *args):
    """Runs `rotorstudy --quiet --db DB args…`; stdout, or RuntimeError (fails the setup)."""
    r = subprocess.run([BINARY, "--quiet", "--db", str(db), *map(str, args)], cwd=TMP.name,
                       capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError(f"rotorstudy --db {db} {' '.join(map(str, args))} exited "
                           f"{r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r.stdout


def setUpModule():
    global CLUSTER, TMP, PG, COPY
    TMP = tempfile.TemporaryDirectory(prefix="rotorstudy-pyreader-pg-")
    unittest.addModuleCleanup(TMP.cleanup)
    try:
        import psycopg2  # noqa: F401, PLC0415
    except ImportError as e:
        raise RuntimeError("psycopg2 is missing (scripts/bootstrap.sh installs "
                           "python3-psycopg2)") from e
    CLUSTER = postgres_cluster.PostgresCluster()
    # Registered before the start: the server is stopped even when the setup fails half-way
    # (unittest runs module cleanups after a failed setUpModule).
    unittest.addModuleCleanup(CLUSTER.stop)
    CLUSTER.start()
    PG = CLUSTER.new_database()
    tmp = pathlib.Path(TMP.name)
    rs(PG, "study", "create", "--spec", BENCH / "branin.toml")
    rs(PG, "sample", "branin", "--olh", 20)
    rs(PG, "sample", "branin", "--olh", 8)
    rs(PG, "worker", "--study", "branin", "--jobs", 2, "--until-idle")
    rs(PG, "fit", "branin", "--surrogate", "kriging", "--response", "f", "--test-sample", 2)
    rs(PG, "fit", "branin", "--surrogate", "poly", "--response", "f")
    rs(PG, "study", "create", "--spec", BENCH / "branin_ego.toml")
    rs(PG, "ego", "run", "branin-ego", "--jobs", 2)
    rs(PG, "study", "create", "--spec", BENCH / "zdt1_ego.toml")
    rs(PG, "ego", "run", "zdt1-ego", "--jobs", 2)
    rs(PG, "pareto", "zdt1-ego")
    rs(PG, "pareto", "zdt1-ego", "--reference", "2,12")
    (tmp / "model.py").write_text(base.MODEL)
    (tmp / "cmd.toml").write_text(base.COMMAND_SPEC)
    rs(PG, "study", "create", "--spec", tmp / "cmd.toml")
    rs(PG, "enqueue", "detail.cmd-study", "--point", "0.25,0.5", "--point", "1.75,0",
       "--point", "0.5,0.5")
    rs(PG, "worker", "--study", "detail.cmd-study", "--until-idle")
    rs(PG, "enqueue", "detail.cmd-study", "--point", "-1,-1")
    rs(PG, "cancel", "detail.cmd-study")
    rs(PG, "enqueue", "detail.cmd-study", "--point", "-0.5,-0.5")
    # One controlled rotor evaluation (about 3 s at fidelity "fast"): the HHC updates.
    spec = (ROTOR / "baseline_dual_servo_hhc.toml").read_text()
    (tmp / "hhc.toml").write_text(spec.replace('fidelity = "standard"', 'fidelity = "fast"'))
    rs(PG, "study", "create", "--spec", tmp / "hhc.toml")
    rs(PG, "enqueue", "baseline-dual-servo-hhc", "--design", "baseline")
    rs(PG, "worker", "--study", "baseline-dual-servo-hhc", "--until-idle")
    COPY = tmp / "copy.db"
    rs(PG, "db", "copy", "--from", PG, "--to", COPY)


def frame_or_list(result):
    """(keys, dtypes or None) of a result of either mode."""
    if isinstance(result, list):
        return (list(result[0].keys()) if result else None), None
    return list(result.columns), {c: str(t) for c, t in result.dtypes.items()}


class SameOnBothStores:
    """Every reader method on PostgreSQL against the SQLite copy, in one mode."""

    pandas = False

    def setUp(self):
        if self.pandas and pd is None:
            self.fail("pandas is missing (scripts/bootstrap.sh installs python3-pandas)")
        self.pg = rotorstudy.open(PG, pandas=self.pandas)
        self.addCleanup(self.pg.close)
        self.lite = rotorstudy.open(COPY, pandas=self.pandas)
        self.addCleanup(self.lite.close)

    def check_same(self, method, *args, **kwargs):
        got = getattr(self.pg, method)(*args, **kwargs)
        want = getattr(self.lite, method)(*args, **kwargs)
        label = f"{method}{args}{kwargs}"
        self.assertEqual(type(got), type(want), label)
        if self.pandas:
            self.assertEqual(frame_or_list(got), frame_or_list(want), f"{label}: columns, dtypes")
        got_rows, want_rows = base.records(got), base.records(want)
        self.assertEqual(len(got_rows), len(want_rows), label)
        for i, (g, w) in enumerate(zip(got_rows, want_rows)):
            self.assertEqual(list(g.keys()), list(w.keys()), f"{label} row {i} keys")
            for k in w:
                self.assertTrue(base.same(g[k], w[k]),
                                f"{label} row {i} {k}: {g[k]!r} (PostgreSQL) != {w[k]!r}")
            if not self.pandas:  # the same Python types, value by value
                for k in w:
                    self.assertIs(type(g[k]), type(w[k]), f"{label} row {i} {k}")
        return got_rows

    def test_the_backend_is_postgresql(self):
        self.assertIsInstance(self.pg._backend, rotorstudy.PostgresBackend)
        self.assertEqual(self.pg.schema_version, rotorstudy.SCHEMA_VERSION)
        self.assertEqual(self.pg.uses_pandas, self.pandas)

    def test_studies(self):
        rows = self.check_same("studies")
        self.assertEqual([r["name"] for r in rows], STUDIES)
        cmd = rows[3]
        self.assertEqual((cmd["done"], cmd["failed"], cmd["cancelled"], cmd["queued"]),
                         (2, 1, 1, 1))

    def test_variables_and_outputs(self):
        for study in STUDIES:
            with self.subTest(study=study):
                self.assertTrue(self.check_same("variables", study))
                self.assertTrue(self.check_same("outputs", study))

    def test_evaluations(self):
        for study in STUDIES:
            with self.subTest(study=study):
                self.assertTrue(self.check_same("evaluations", study))
        rows = self.check_same("evaluations", "detail.cmd-study", detail=True)
        self.assertEqual(sorted(r["status"] for r in rows),
                         ["cancelled", "done", "done", "failed", "queued"])
        ok = next(r for r in rows if (r["x1"], r["x2"]) == (0.25, 0.5))
        self.assertEqual(ok["detail"]["nested"], {"n": 3})
        self.assertIs(ok["feasible"], False)
        rotor = self.check_same("evaluations", "baseline-dual-servo-hhc", detail="detail_json")
        self.assertIsInstance(rotor[0]["detail_json"], dict)

    def test_ego_progress(self):
        for study in ("branin-ego", "zdt1-ego", "branin"):
            with self.subTest(study=study):
                rows = self.check_same("ego_progress", study)
                self.assertEqual(bool(rows), study != "branin")

    def test_pareto(self):
        rows = self.check_same("pareto", "zdt1-ego")
        self.assertEqual(len({r["pareto_set_id"] for r in rows}), 2)
        latest = self.check_same("pareto", "zdt1-ego", latest=True)
        self.assertEqual(latest[0]["reference_point"], [2.0, 12.0])
        self.assertEqual(self.check_same("pareto", "branin"), [])

    def test_fits(self):
        rows = self.check_same("fits", "branin")
        self.assertEqual([r["surrogate"] for r in rows], ["kriging", "poly"])
        self.assertEqual(rows[0]["hyperparameters"]["type"], "kriging")

    def test_samples(self):
        for study in ("branin", "zdt1-ego", "detail.cmd-study"):
            with self.subTest(study=study):
                self.check_same("samples", study)
        self.assertEqual([s["size"] for s in base.records(self.pg.samples("branin"))], [20, 8])

    def test_hhc_updates(self):
        rows = self.check_same("hhc_updates", "baseline-dual-servo-hhc")
        self.assertGreaterEqual(len(rows), 3)
        self.assertEqual([r["update"] for r in rows], list(range(len(rows))))
        self.assertIsInstance(rows[1]["u_deg"], list)
        self.assertLess(rows[-1]["cost"], rows[0]["cost"])
        self.assertEqual(self.check_same("hhc_updates", "branin"), [])
        # And both against plain sqlite3 on the copy: the view's rows, the JSON lists parsed.
        with sqlite3.connect(f"file:{COPY}?mode=ro", uri=True) as c:
            cur = c.execute('SELECT * FROM v_hhc_updates WHERE study = ? '
                            'ORDER BY evaluation_id, "update"', ("baseline-dual-servo-hhc",))
            names = [d[0] for d in cur.description]
            raw = [dict(zip(names, r)) for r in cur.fetchall()]
        self.assertEqual(len(raw), len(rows))
        for r, g in zip(raw, rows):
            self.assertEqual(list(g.keys()), names)
            for k, v in r.items():
                expected = json.loads(v) if k in ("u_deg", "z", "z_predicted") and v else v
                if k == "accepted" and v is not None:
                    expected = bool(v)  # a flag the reader types as bool
                self.assertTrue(base.same(g[k], expected), f"{k}: {g[k]!r} != {expected!r}")

    def test_sql_with_placeholders(self):
        statement = ("SELECT name, '?%' AS literal, 100 AS \"a?b\" FROM study -- a '?' here\n"
                     "WHERE name = ? OR name LIKE ? /* and ? there */ ORDER BY name")
        got = base.records(self.pg.sql(statement, ("branin", "zdt1%")))
        self.assertEqual(got, [{"name": "branin", "literal": "?%", "a?b": 100},
                               {"name": "zdt1-ego", "literal": "?%", "a?b": 100}])
        self.assertEqual(got, base.records(self.lite.sql(statement, ("branin", "zdt1%"))))
        # PostgreSQL's sum() of integers is NUMERIC: read as a float, not a Decimal.
        total = base.records(self.pg.sql("SELECT sum(attempts) AS n FROM evaluation"))[0]["n"]
        self.assertIs(type(total), float)
        self.assertEqual(total, base.records(
            self.lite.sql("SELECT sum(attempts) AS n FROM evaluation"))[0]["n"])

    def test_an_unknown_study_names_the_close_ones(self):
        with self.assertRaises(rotorstudy.StudyNotFoundError) as ctx:
            self.pg.evaluations("branin-eg")
        self.assertIn("did you mean 'branin-ego'", str(ctx.exception))
        self.assertIn(PG, str(ctx.exception))


class SameOnBothStoresWithPandas(SameOnBothStores, unittest.TestCase):
    pandas = True


class SameOnBothStoresWithoutPandas(SameOnBothStores, unittest.TestCase):
    pandas = False


class PostgresConnection(unittest.TestCase):
    def setUp(self):
        self.db = rotorstudy.open(PG, pandas=False)
        self.addCleanup(self.db.close)

    def test_the_connection_cannot_write(self):
        import psycopg2  # noqa: PLC0415
        with self.assertRaises(psycopg2.errors.ReadOnlySqlTransaction):
            self.db.sql("DELETE FROM evaluation")
        # A session that turns the default off is still in a transaction begun READ ONLY.
        self.db.sql("SET default_transaction_read_only = off")
        with self.assertRaises(psycopg2.errors.ReadOnlySqlTransaction):
            self.db.sql("UPDATE study SET description = 'x'")
        for text in ("COMMIT; DELETE FROM evaluation", "SELECT 1; SELECT 2",
                     "SELECT 1 ; -- a comment\n DELETE FROM evaluation"):
            with self.subTest(text=text):
                with self.assertRaises(ValueError) as ctx:
                    self.db.sql(text)
                self.assertIn("one SQL statement at a time", str(ctx.exception))
        self.assertEqual(self.db.sql("SELECT 1 AS one; -- fine"), [{"one": 1}])
        total = self.db.sql("SELECT count(*) AS n FROM evaluation")[0]["n"]
        self.assertGreater(total, 50)

    def test_each_query_sees_the_newest_commits(self):
        # No snapshot is held between calls: rows a worker commits after the reader opened are
        # read by the same reader (each query is a transaction of its own). A database of its
        # own, so that the studies compared with their copy stay as they were.
        url = CLUSTER.new_database()
        rs(url, "study", "create", "--spec", BENCH / "branin.toml")
        rs(url, "sample", "branin", "--olh", 6)
        with rotorstudy.open(url, pandas=False) as db:
            self.assertEqual([r["status"] for r in db.evaluations("branin")], ["queued"] * 6)
            rs(url, "worker", "--study", "branin", "--until-idle")
            self.assertEqual([r["status"] for r in db.evaluations("branin")], ["done"] * 6)
            self.assertEqual(db.studies()[0]["done"], 6)


class PostgresRefusals(unittest.TestCase):
    def test_a_missing_database_is_refused_and_not_created(self):
        url = CLUSTER.uri("nosuchdb")
        with self.assertRaises(rotorstudy.DatabaseNotFoundError) as ctx:
            rotorstudy.open(url)
        self.assertIn('database "nosuchdb" does not exist', str(ctx.exception))
        with self.assertRaises(rotorstudy.DatabaseNotFoundError):
            rotorstudy.open(url)

    def test_an_empty_database_is_not_a_rotorstudy_store(self):
        url = CLUSTER.new_database()
        with self.assertRaises(rotorstudy.NotADatabaseError) as ctx:
            rotorstudy.open(url)
        self.assertIn("records no schema version", str(ctx.exception))

    def test_a_newer_schema_is_refused(self):
        url = CLUSTER.new_database()
        rs(url, "study", "create", "--spec", BENCH / "branin.toml")
        CLUSTER.admin("UPDATE main.rotorstudy_schema_version SET version = 99",
                      db=url.split("@/")[1].split("?")[0])
        with self.assertRaises(rotorstudy.SchemaVersionError) as ctx:
            rotorstudy.open(url)
        self.assertIn("schema version 99, newer", str(ctx.exception))

    def test_a_password_never_shows_in_a_message(self):
        url = f"postgresql://rotorstudy:hunter2@/nosuchdb?host={CLUSTER.socket_dir}"
        with self.assertRaises(rotorstudy.DatabaseNotFoundError) as ctx:
            rotorstudy.open(url)
        self.assertNotIn("hunter2", str(ctx.exception))
        self.assertIn("rotorstudy:***@", str(ctx.exception))

    def test_placeholders_outside_literals_identifiers_and_comments(self):
        from rotorstudy.backend import postgres_placeholders  # noqa: PLC0415
        self.assertEqual(postgres_placeholders("SELECT ? , '?''%' , \"?\" -- ?%\n, ?"),
                         "SELECT %s , '?''%%' , \"?\" -- ?%%\n, %s")
        self.assertEqual(postgres_placeholders("SELECT 1 /* ; */ ;  "), "SELECT 1 /* ; */ ;  ")
        for bad in ("SELECT ?1", "SELECT 1; SELECT 2", "SELECT 1; 'x'"):
            with self.subTest(sql=bad):
                with self.assertRaises(ValueError):
                    postgres_placeholders(bad)


if __name__ == "__main__":
    unittest.main()
