// Schema versioning: applies the embedded migrations, each in its own transaction recorded in
// PRAGMA user_version; refuses databases newer than the binary and asks for `db upgrade` on
// older ones.
#pragma once

#include <string>

#include "store/sqlite.h"

namespace rotorstudy::store {

// The schema version this binary writes (the highest embedded migration).
int LatestSchemaVersion();
// PRAGMA user_version of the open database (0 for a new, empty file).
int SchemaVersion(Connection& connection);

struct UpgradeSummary {
  int from_version = 0;
  int to_version = 0;
  int applied = 0;
};

// Applies every migration above the database's version. Safe against concurrent callers: each
// step re-reads the version inside its BEGIN IMMEDIATE transaction.
UpgradeSummary Upgrade(Connection& connection);

// For every command but `db upgrade`: a new empty file gets the whole schema (on a read-only
// connection it is refused with NotFoundError instead); the current version passes; a newer
// database or an older non-empty one throws SchemaVersionError with the fix.
void EnsureCurrentSchema(Connection& connection);

}  // namespace rotorstudy::store
