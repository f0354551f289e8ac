"""rotorstudy: read a rotorstudy store (SQLite or PostgreSQL) from Python, with pandas or without.

    import rotorstudy
    with rotorstudy.open("rotorstudy.db") as db:   # or "postgresql://user@host/db"
        df = db.evaluations("branin")

See docs/python.md for the API, the types and the no-pandas mode.
"""

from .backend import Backend, PostgresBackend, SqliteBackend
from .errors import (ConnectionFailedError, DatabaseNotFoundError, Error, NotADatabaseError,
                     SchemaVersionError, StudyNotFoundError)
from .reader import (KNOWN_SCHEMA_VERSIONS, NO_PANDAS_ENV, SCHEMA_VERSION, Reader,
                     evaluations_view, open, view_slug)

__all__ = [
    "open", "Reader", "Backend", "SqliteBackend", "PostgresBackend", "Error",
    "DatabaseNotFoundError", "ConnectionFailedError", "NotADatabaseError", "SchemaVersionError",
    "StudyNotFoundError", "SCHEMA_VERSION", "KNOWN_SCHEMA_VERSIONS", "NO_PANDAS_ENV",
    "evaluations_view", "view_slug",
]
