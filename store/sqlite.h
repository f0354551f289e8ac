// The SQLite backend of the store's connection interface (store/database.h): connections,
// prepared statements, BEGIN IMMEDIATE transactions, a jittered busy handler. Every failing
// sqlite3_* call throws StoreError carrying sqlite3_errmsg and the statement text.
#pragma once

#include <string>

#include "store/database.h"

struct sqlite3;
struct sqlite3_stmt;

namespace rotorstudy::store {

// The cause, in words, when an SQLite result code (extended codes) and the errno of the failing
// system call mean "the file system would not take the write": SQLITE_FULL (the unix VFS reports
// ENOSPC that way), or any SQLITE_IOERR_* with ENOSPC, EFBIG or EDQUOT (a WAL append, -shm growth
// or checkpoint past RLIMIT_FSIZE is SQLITE_IOERR_WRITE / _SHMSIZE / _TRUNCATE with EFBIG).
// Empty otherwise.
std::string StorageFullCause(int rc, int system_errno);

// The backend-neutral kind of an SQLite result code (primary or extended): BUSY and LOCKED are
// kBusy, CONSTRAINT kConstraint, CORRUPT and NOTADB kCorrupt, READONLY kReadOnly, FULL kFull,
// CANTOPEN kCantOpen, IOERR kIo, anything else kOther.
StoreErrorKind StoreErrorKindOf(int rc);

// Opens (and for read-write with options.create, creates) the database file, sets WAL,
// synchronous=NORMAL, foreign keys on, and the jittered busy handler.
Connection OpenSqlite(const std::string& path, const ConnectionOptions& options);

// The SQLite handle of an SQLite connection (for the backup API, the query authorizer and the
// limits), nullptr for another backend.
sqlite3* SqliteHandle(const Connection& connection);

// A statement prepared by the caller through the C API, finalized with the Statement.
Statement AdoptSqliteStatement(Connection& connection, sqlite3_stmt* stmt);

}  // namespace rotorstudy::store
