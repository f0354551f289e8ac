"""The reader's one connection abstraction: a read-only backend that runs SQL and reports the
schema version. SqliteBackend reads a store file, PostgresBackend a store in a PostgreSQL 15
database (README "Running on a cluster"); both have the same four methods and nothing else in the
reader knows which one it talks to.

SQL handed to a backend uses `?` placeholders and double-quoted identifiers; a backend with
another parameter style translates the placeholders itself.
"""

import math
import os
import pathlib
import re
import sqlite3

from .errors import ConnectionFailedError, DatabaseNotFoundError, NotADatabaseError


class Backend:
    """Contract of a read-only store connection.

    query(sql, params) -> (column names, list of row tuples), values as the driver returns them
        (int, float, str, bytes or None; a backend with native booleans or timestamps may return
        those, and the reader's converters accept them).
    schema_version() -> int: the version the store records (0: no rotorstudy schema).
    has_relation(name) -> bool: whether a table or view of that name exists (case-insensitive).
    close().
    """

    name = "abstract"
    location = ""

    def query(self, sql, params=()):
        raise NotImplementedError

    def schema_version(self):
        raise NotImplementedError

    def has_relation(self, name):
        raise NotImplementedError

    def close(self):
        raise NotImplementedError


class SqliteBackend(Backend):
    """A read-only connection to a rotorstudy SQLite file.

    Opened through a `file:…?mode=ro` URI, so SQLite never creates the file nor writes to it, with
    `PRAGMA query_only` on as well. Readers never block the workers in WAL mode; the busy timeout
    only covers a checkpoint or recovery in progress.
    """

    name = "sqlite"

    def __init__(self, path, timeout_s=30.0):
        self.location = str(path)
        p = pathlib.Path(path)
        if not p.exists():
            raise DatabaseNotFoundError(
                f"no database at '{path}'; `rotorstudy study create --db {path}` makes one")
        if p.is_dir():
            raise NotADatabaseError(f"'{path}' is a directory, not a rotorstudy database")
        if os.path.getsize(p) == 0:
            raise NotADatabaseError(
                f"'{path}' is empty, not a rotorstudy database; "
                "`rotorstudy study create` makes one")
        uri = p.resolve().as_uri() + "?mode=ro"
        try:
            self._connection = sqlite3.connect(uri, uri=True, timeout=timeout_s)
            self._connection.execute("PRAGMA query_only = 1")
            self._connection.execute("SELECT count(*) FROM sqlite_schema").fetchone()
        except sqlite3.DatabaseError as e:
            raise NotADatabaseError(f"cannot read '{path}' as an SQLite database: {e}") from e

    def query(self, sql, params=()):
        cursor = self._connection.execute(sql, tuple(params))
        columns = [d[0] for d in cursor.description] if cursor.description else []
        return columns, cursor.fetchall()

    def schema_version(self):
        return int(self._connection.execute("PRAGMA user_version").fetchone()[0])

    def has_relation(self, name):
        row = self._connection.execute(
            "SELECT count(*) FROM sqlite_schema WHERE type IN ('table', 'view') AND "
            "name = ? COLLATE NOCASE", (name,)).fetchone()
        return row[0] > 0

    def close(self):
        self._connection.close()


def redacted_url(url):
    """The URL without its password (postgresql://user:***@host/…), for messages; as the
    binary's RedactedUri (store/postgres.cc), and a `password=` query parameter too."""
    text = re.sub(r"^([a-z]+://[^:/@?]*):[^@/]*@", r"\1:***@", str(url))
    return re.sub(r"([?&]password=)[^&]*", r"\1***", text)


def postgres_placeholders(sql):
    """The reader's SQL in psycopg2's parameter style: each `?` outside string literals, quoted
    identifiers and comments becomes `%s`, and every `%` becomes `%%` (psycopg2 formats the whole
    text). A second statement after a `;` is refused with ValueError, as sqlite3 refuses it:
    one statement runs in one read-only transaction, and a `COMMIT;` inside the text must not end
    it. `?NNN` (numbered) placeholders are refused: the reader does not use them."""
    out = []
    i, n = 0, len(sql)
    ended = False  # a `;` was seen: only blanks and comments may follow
    while i < n:
        c = sql[i]
        if c in "'\"":  # a literal or a quoted identifier, the quote doubled inside
            j = i + 1
            while j < n:
                if sql[j] == c:
                    if j + 1 < n and sql[j + 1] == c:
                        j += 2
                        continue
                    break
                j += 1
            chunk, i = sql[i:j + 1], j + 1
        elif sql.startswith("--", i):
            j = sql.find("\n", i)
            j = n if j < 0 else j
            chunk, i = sql[i:j], j
        elif sql.startswith("/*", i):
            j = sql.find("*/", i + 2)
            j = n if j < 0 else j + 2
            chunk, i = sql[i:j], j
        else:
            i += 1
            if c.isspace():
                out.append(c)
                continue
            if ended:
                raise ValueError("one SQL statement at a time: the text goes on after a ';'")
            if c == ";":
                ended = True
                chunk = c
            elif c == "?":
                if i < n and sql[i].isdigit():
                    raise ValueError("numbered placeholders (?NNN) are not supported; use ?")
                out.append("%s")
                continue
            else:
                chunk = c
            out.append(chunk.replace("%", "%%"))
            continue
        if ended:
            if chunk.startswith(("--", "/*")):
                out.append(chunk.replace("%", "%%"))
                continue
            raise ValueError("one SQL statement at a time: the text goes on after a ';'")
        out.append(chunk.replace("%", "%%"))
    return "".join(out)


class PostgresBackend(Backend):
    """A read-only connection to a rotorstudy store in a PostgreSQL 15 database (schema `main`),
    through psycopg2 (Debian python3-psycopg2).

    `url` is any libpq URI the binary's `--db` takes (postgresql://user@host/db, or a Unix socket
    as postgresql://user@/db?host=/path). Every query runs in a transaction of its own begun READ
    ONLY (and the session's default_transaction_read_only is on), ended as soon as its rows are
    read, so a reader holds no snapshot between calls and sees the workers' newest commits, as a
    reader of an SQLite file does. NUMERIC values (PostgreSQL's sum() of integers) are read as
    floats, as SQLite has none; the rest is psycopg2's (int, float, str, bool, datetime).
    timeout_s bounds the connection's set-up and each wait for a lock (lock_timeout), as the
    SQLite backend's busy timeout does.
    """

    name = "postgresql"

    def __init__(self, url, timeout_s=30.0):
        self.location = redacted_url(url)
        try:
            import psycopg2  # noqa: PLC0415 (needed only for this backend)
            import psycopg2.extensions  # noqa: PLC0415
        except ImportError as e:
            raise ImportError(
                "reading a PostgreSQL store needs psycopg2 (Debian: python3-psycopg2, installed "
                "by scripts/bootstrap.sh)") from e
        self._psycopg2 = psycopg2
        try:
            self._connection = psycopg2.connect(
                str(url), connect_timeout=max(1, math.ceil(timeout_s)),
                application_name="rotorstudy-python-reader")
        except psycopg2.OperationalError as e:
            message = str(e).strip()
            if re.search(r'database "[^"]*" does not exist', message):
                raise DatabaseNotFoundError(
                    f"no database at '{self.location}' ({message}); create it "
                    "(README, Running on a cluster), then `rotorstudy study create --db URL` "
                    "installs the store") from e
            raise ConnectionFailedError(
                f"cannot connect to '{self.location}': {message}") from e
        numeric_as_float = psycopg2.extensions.new_type(
            psycopg2.extensions.DECIMAL.values, "ROTORSTUDY_NUMERIC",
            lambda value, cursor: None if value is None else float(value))
        psycopg2.extensions.register_type(numeric_as_float, self._connection)
        try:
            self._connection.autocommit = True
            with self._connection.cursor() as cursor:
                cursor.execute("SET search_path = main, public")
                cursor.execute("SET default_transaction_read_only = on")
                cursor.execute("SET lock_timeout = %s", (f"{int(timeout_s * 1000)}ms",))
            self._connection.autocommit = False
            self._connection.set_session(readonly=True)  # BEGIN … READ ONLY before each query
        except psycopg2.Error as e:
            self._connection.close()
            raise ConnectionFailedError(f"cannot set up '{self.location}': {e}") from e

    def query(self, sql, params=()):
        statement = postgres_placeholders(sql)
        try:
            with self._connection.cursor() as cursor:
                cursor.execute(statement, tuple(params))
                columns = [d[0] for d in cursor.description] if cursor.description else []
                rows = cursor.fetchall() if cursor.description else []
        finally:
            self._connection.rollback()  # ends the read-only transaction (nothing to commit)
        return columns, rows

    def schema_version(self):
        _, rows = self.query("SELECT to_regclass('main.rotorstudy_schema_version') IS NOT NULL")
        if not rows[0][0]:
            return 0
        _, rows = self.query(
            "SELECT coalesce(max(version), 0) FROM main.rotorstudy_schema_version")
        return int(rows[0][0])

    def has_relation(self, name):
        _, rows = self.query(
            "SELECT count(*) FROM pg_catalog.pg_class c JOIN pg_catalog.pg_namespace n "
            "ON n.oid = c.relnamespace WHERE n.nspname = 'main' "
            "AND c.relkind IN ('r', 'v', 'm', 'p') AND lower(c.relname) = lower(?)", (name,))
        return rows[0][0] > 0

    def close(self):
        self._connection.close()


def is_postgres_url(location):
    return str(location).startswith(("postgresql://", "postgres://"))


def open_backend(location, timeout_s=30.0):
    """The backend for a location: a postgresql:// (or postgres://) URL reads a PostgreSQL
    store, anything else is an SQLite file's path."""
    if is_postgres_url(location):
        return PostgresBackend(str(location), timeout_s=timeout_s)
    return SqliteBackend(location, timeout_s=timeout_s)
