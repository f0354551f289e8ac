// Migration runner; see schema.h.
#include "store/schema.h"

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "store/dialect.h"
#include "store/fault_injection.h"
#include "store/migration_code.h"
#include "store/migrations.h"
#include "store/optimization_store.h"
#include "store/views.h"

namespace rotorstudy::store {

int LatestSchemaVersion() {
  const auto& migrations = EmbeddedMigrations();
  return migrations.empty() ? 0 : migrations.back().version;
}

int SchemaVersion(Connection& connection) { return ReadSchemaVersion(connection); }

static const char* DatabaseKindWords(const Connection& connection) {
  return connection.backend() == Backend::kSqlite ? "an SQLite database" : "a PostgreSQL database";
}
static const char* VersionWords(const Connection& connection) {
  return connection.backend() == Backend::kSqlite ? "user_version" : "schema version";
}

// Applies one migration's SQL and the code that goes with it, inside the caller's transaction.
static void ApplyMigration(Connection& connection, const Migration& migration) {
  try {
    const std::string prelude = CompatibilityPrelude(connection.backend());
    if (!prelude.empty()) connection.Exec(prelude);
    connection.Exec(MigrationSql(connection.backend(), migration.sql));
    RunMigrationCode(connection, migration.version);
  } catch (const StoreError& e) {
    throw StoreError(fmt::format("migration {} failed: {}", migration.name, e.what()), e.kind(),
                     e.backend_code());
  }
  WriteSchemaVersion(connection, migration.version);
}

// A new, empty file gets the whole schema in one transaction under the write lock, so that a
// process starting at the same moment sees either no schema (and waits for the lock) or all of
// it, never an intermediate version. Returns false when another process had created it first.
static bool CreateSchema(Connection& connection) {
  FaultScope scope("migrate");
  Transaction tx(connection);
  if (SchemaVersion(connection) != 0 || HasForeignTables(connection)) return false;
  for (const Migration& migration : EmbeddedMigrations()) ApplyMigration(connection, migration);
  RebuildAllViews(connection);
  tx.Commit();
  return true;
}

UpgradeSummary Upgrade(Connection& connection) {
  if (connection.read_only()) throw StoreError("cannot upgrade a database opened read-only");
  UpgradeSummary summary;
  summary.from_version = SchemaVersion(connection);
  const int latest = LatestSchemaVersion();
  if (summary.from_version > latest) {
    throw SchemaVersionError(fmt::format(
        "database '{}' has schema version {}, newer than this rotorstudy (schema {}); use a newer "
        "rotorstudy binary",
        connection.path(), summary.from_version, latest));
  }
  if (summary.from_version == 0 && HasForeignTables(connection)) {
    throw SchemaVersionError(fmt::format("'{}' is {} but not a rotorstudy store ({} 0 with tables)",
                                         connection.path(), DatabaseKindWords(connection),
                                         VersionWords(connection)));
  }
  if (summary.from_version == 0 && CreateSchema(connection)) {
    summary.applied = static_cast<int>(EmbeddedMigrations().size());
    summary.to_version = SchemaVersion(connection);
    return summary;
  }
  {
    FaultScope scope("migrate");
    for (const Migration& migration : EmbeddedMigrations()) {
      Transaction tx(connection);
      const int current = SchemaVersion(connection);
      if (migration.version <= current) continue;  // applied, perhaps by a concurrent process
      if (migration.version != current + 1) {
        throw SchemaVersionError(
            fmt::format("migration {} cannot follow schema version {}", migration.name, current));
      }
      ApplyMigration(connection, migration);
      RebuildAllViews(connection);
      tx.Commit();
      ++summary.applied;
    }
  }
  summary.to_version = SchemaVersion(connection);
  return summary;
}

void EnsureCurrentSchema(Connection& connection) {
  const int version = SchemaVersion(connection);
  const int latest = LatestSchemaVersion();
  if (version == latest) return;
  if (version > latest) {
    throw SchemaVersionError(fmt::format(
        "database '{}' has schema version {}, newer than this rotorstudy (schema {}); use a newer "
        "rotorstudy binary",
        connection.path(), version, latest));
  }
  if (version == 0 && !HasForeignTables(connection)) {
    if (connection.read_only()) {
      throw NotFoundError(fmt::format(
          "'{}' is empty, not a rotorstudy database; `rotorstudy study create` makes one",
          connection.path()));
    }
    // Created here, or by a concurrent process while this one waited for the lock: either way
    // the file now holds a complete schema of some version, checked as any other.
    CreateSchema(connection);
    EnsureCurrentSchema(connection);
    return;
  }
  if (version == 0) {
    throw SchemaVersionError(fmt::format("'{}' is {} but not a rotorstudy store ({} 0 with tables)",
                                         connection.path(), DatabaseKindWords(connection),
                                         VersionWords(connection)));
  }
  throw SchemaVersionError(fmt::format(
      "database '{}' has schema version {}, older than this rotorstudy (schema {}); run "
      "`rotorstudy db upgrade --db {}` first",
      connection.path(), version, latest, connection.path()));
}

}  // namespace rotorstudy::store
