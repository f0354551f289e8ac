"""Errors of the rotorstudy reader: one small hierarchy, as in the C++ store (rotorstudy::Error).

Each message carries its context (the database path or URL, the study, the versions involved).
"""


class Error(Exception):
    """Base of every error the reader raises on purpose."""


class DatabaseNotFoundError(Error, FileNotFoundError):
    """The database file does not exist, or the PostgreSQL server has no database of that name
    (the reader never creates one)."""


class ConnectionFailedError(Error, ConnectionError):
    """The PostgreSQL server cannot be reached or refuses the connection (the message is
    libpq's, with the URL's password left out)."""


class NotADatabaseError(Error):
    """The file exists but is not a rotorstudy store (empty, a directory, not SQLite, or an SQLite
    file without a rotorstudy schema)."""


class SchemaVersionError(Error):
    """The database's schema version is one this reader does not read (newer, or older)."""


class StudyNotFoundError(Error, LookupError):
    """No study of that name in the database."""
