// Opening the store for a use case; see open_store.h.
#include "app/open_store.h"

#include <fmt/format.h>

#include <filesystem>

#include "engine/core/errors.h"
#include "store/queue.h"
#include "store/schema.h"

namespace rotorstudy::app {
namespace {

// A missing file is refused before SQLite could create it (URIs are left to SQLite, which refuses
// them too without SQLITE_OPEN_CREATE).
// PostgreSQL URIs name a server, not a file: its database must exist, and the connection says so.
void RequireExistingFile(const std::string& path) {
  if (path.rfind("file:", 0) == 0) return;
  if (store::BackendOf(path) == store::Backend::kPostgres) return;
  std::error_code error;
  if (std::filesystem::exists(path, error)) return;
  throw NotFoundError(fmt::format(
      "no database at '{}'; `rotorstudy --db {} study create --spec FILE` makes one", path, path));
}

}  // namespace

store::Connection OpenStore(const std::string& db_path, StoreAccess access) {
  if (db_path.empty()) throw UsageError("the database path (--db or ROTORSTUDY_DB) is empty");
  if (access != StoreAccess::kCreate) RequireExistingFile(db_path);
  if (access == StoreAccess::kRead) {
    store::ConnectionOptions read_only;
    read_only.read_only = true;
    store::Connection reader = store::Connection::Open(db_path, read_only);
    store::EnsureCurrentSchema(reader);  // refuses an empty file on a read-only connection
    // "Every command that opens the store returns expired leases": on a second, writing
    // connection that cannot create the file, once the schema is known to be ours.
    store::ConnectionOptions existing;
    existing.create = false;
    store::Connection writer = store::Connection::Open(db_path, existing);
    try {
      if (writer.writable()) store::ExpireLeases(writer);
    } catch (const StoreError& e) {
      // A PostgreSQL role without write rights (a reader's, README) reads all the same.
      if (e.kind() != StoreErrorKind::kReadOnly) throw;
    }
    return reader;
  }
  store::ConnectionOptions connection_options;
  connection_options.create = access == StoreAccess::kCreate;
  store::Connection connection = store::Connection::Open(db_path, connection_options);
  store::EnsureCurrentSchema(connection);
  store::ExpireLeases(connection);
  return connection;
}

}  // namespace rotorstudy::app
