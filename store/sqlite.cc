// The SQLite backend; see sqlite.h.
#include "store/sqlite.h"

#include <fmt/format.h>
#include <sqlite3.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "engine/core/errors.h"
#include "engine/core/seed.h"
#include "store/fault_injection.h"

namespace rotorstudy::store {
namespace {

std::uint64_t ProcessSeed() {
  return Mix64(
      static_cast<std::uint64_t>(getpid()) ^
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
}

}  // namespace

StoreErrorKind StoreErrorKindOf(int rc) {
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StoreErrorKind::kBusy;
    case SQLITE_CONSTRAINT:
      return StoreErrorKind::kConstraint;
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return StoreErrorKind::kCorrupt;
    case SQLITE_READONLY:
      return StoreErrorKind::kReadOnly;
    case SQLITE_FULL:
      return StoreErrorKind::kFull;
    case SQLITE_CANTOPEN:
      return StoreErrorKind::kCantOpen;
    case SQLITE_IOERR:
      return StoreErrorKind::kIo;
    default:
      return StoreErrorKind::kOther;
  }
}

std::string StorageFullCause(int rc, int system_errno) {
  const int primary = rc & 0xff;
  // The unix VFS turns ENOSPC into SQLITE_FULL (and records no errno for it).
  if (primary == SQLITE_FULL) system_errno = ENOSPC;
  if (primary != SQLITE_FULL && primary != SQLITE_IOERR) return "";
  switch (system_errno) {
    case EFBIG:
      return fmt::format("the file size limit was reached ({})", std::strerror(EFBIG));
    case ENOSPC:
      return fmt::format("the file system is full ({})", std::strerror(ENOSPC));
    case EDQUOT:
      return fmt::format("the disk quota is exhausted ({})", std::strerror(EDQUOT));
    default:
      return "";
  }
}

// Busy handler: short, jittered, growing sleeps (50 µs … 20 ms) until the timeout, so that many
// workers contending for one file neither spin nor wait in SQLite's coarse default steps.
struct BusyState {
  int timeout_ms;
  Rng rng;
  double waited_ms = 0.0;
};

static int JitteredBusyHandler(void* arg, int count) {
  auto* state = static_cast<BusyState*>(arg);
  if (count == 0) state->waited_ms = 0.0;
  if (state->waited_ms >= state->timeout_ms) return 0;
  const double cap_ms = std::min(20.0, 0.05 * std::pow(1.6, std::min(count, 30)));
  const double sleep_ms = cap_ms * (0.5 + 0.5 * state->rng.Uniform01());
  struct timespec ts;
  ts.tv_sec = static_cast<time_t>(sleep_ms / 1000.0);
  ts.tv_nsec = static_cast<long>((sleep_ms - 1000.0 * static_cast<double>(ts.tv_sec)) * 1e6);
  nanosleep(&ts, nullptr);
  state->waited_ms += sleep_ms;
  return 1;
}

// ---------------------------------------------------------------------------------- Statement

class SqliteConnection;

class SqliteStatement final : public detail::StatementImpl {
 public:
  SqliteStatement(SqliteConnection& connection, sqlite3_stmt* stmt)
      : connection_(connection), stmt_(stmt) {}
  ~SqliteStatement() override { sqlite3_finalize(stmt_); }

  void Bind(int index, double value) override {
    Check(sqlite3_bind_double(stmt_, index, value), "bind");
  }
  void Bind(int index, std::int64_t value) override {
    Check(sqlite3_bind_int64(stmt_, index, value), "bind");
  }
  void Bind(int index, std::string_view value) override {
    Check(sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                            SQLITE_TRANSIENT),
          "bind");
  }
  void BindNull(int index) override { Check(sqlite3_bind_null(stmt_, index), "bind"); }
  bool Step() override;
  void Reset() override {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  int ColumnCount() const override { return sqlite3_column_count(stmt_); }
  std::string ColumnName(int column) const override { return sqlite3_column_name(stmt_, column); }
  ColumnKind Kind(int column) const override {
    switch (sqlite3_column_type(stmt_, column)) {
      case SQLITE_INTEGER:
        return ColumnKind::kInteger;
      case SQLITE_FLOAT:
        return ColumnKind::kReal;
      case SQLITE_TEXT:
        return ColumnKind::kText;
      case SQLITE_BLOB:
        return ColumnKind::kBlob;
      default:
        return ColumnKind::kNull;
    }
  }
  std::int64_t Int(int column) const override { return sqlite3_column_int64(stmt_, column); }
  double Double(int column) const override { return sqlite3_column_double(stmt_, column); }
  std::string Text(int column) const override {
    const auto* text = sqlite3_column_text(stmt_, column);
    if (text == nullptr) return {};
    return std::string(reinterpret_cast<const char*>(text),
                       static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
  }
  std::string Sql() const override {
    const char* sql = sqlite3_sql(stmt_);
    return sql ? sql : "";
  }

 private:
  void Check(int rc, const char* what) const;
  SqliteConnection& connection_;
  sqlite3_stmt* stmt_;
};

// --------------------------------------------------------------------------------- Connection

class SqliteConnection final : public detail::ConnectionImpl {
 public:
  SqliteConnection(sqlite3* db, std::string path, int busy_timeout_ms)
      : db_(db), path_(std::move(path)), busy_{busy_timeout_ms, Rng(ProcessSeed())} {
    sqlite3_busy_handler(db_, JitteredBusyHandler, &busy_);
  }
  ~SqliteConnection() override { sqlite3_close_v2(db_); }

  Backend backend() const override { return Backend::kSqlite; }
  void Exec(std::string_view sql) override;
  std::unique_ptr<detail::StatementImpl> Prepare(std::string_view sql, bool persistent) override {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                      persistent ? SQLITE_PREPARE_PERSISTENT : 0, &stmt, nullptr);
    Check(rc, sql);
    if (stmt == nullptr) throw StoreError(fmt::format("empty statement [{}]", sql));
    return std::make_unique<SqliteStatement>(*this, stmt);
  }
  int Changes() const override { return sqlite3_changes(db_); }
  bool InTransaction() const override { return sqlite3_get_autocommit(db_) == 0; }
  bool writable() const override { return sqlite3_db_readonly(db_, "main") == 0; }
  void Begin(TransactionMode mode) override {
    Exec(mode == TransactionMode::kDeferred ? "BEGIN" : "BEGIN IMMEDIATE");
  }
  void Commit() override { Exec("COMMIT"); }
  void RollbackQuietly() noexcept override {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

  // Throws StoreError with sqlite3_errmsg and the statement text when rc is an error code
  // (StorageFullError, naming the file and the cause, when the disk or a size limit is full).
  void Check(int rc, std::string_view what) const;
  sqlite3* db() const { return db_; }
  BusyState* busy() { return &busy_; }

 private:
  void ThrowIfStorageFull(int rc, int call_errno) const;
  sqlite3* db_;
  std::string path_;
  BusyState busy_;
};

void SqliteStatement::Check(int rc, const char* what) const {
  if (rc != SQLITE_OK) connection_.Check(rc, fmt::format("{} in: {}", what, Sql()));
}

bool SqliteStatement::Step() {
  // A fault point per statement execution, not per row: only the first step of a run counts.
  if (sqlite3_stmt_busy(stmt_) == 0) MaybeInjectFault(Sql());
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const int step_errno = errno;  // the failing system call's, for Check (see ThrowIfStorageFull)
  const int reset_rc = sqlite3_reset(stmt_);
  const std::string sql = Sql();
  errno = step_errno;
  connection_.Check(reset_rc != SQLITE_OK ? reset_rc : rc, sql);
  return false;
}

void SqliteConnection::Check(int rc, std::string_view what) const {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) return;
  ThrowIfStorageFull(rc, errno);
  throw StoreError(fmt::format("sqlite error {} ({}): {} [{}]", rc, sqlite3_errstr(rc),
                               sqlite3_errmsg(db_), what),
                   StoreErrorKindOf(rc), rc);
}

// SQLite 3.40 does not record the errno of a failed WAL write (sqlite3_system_errno stays 0 after
// an SQLITE_IOERR_WRITE from EFBIG), so the callers pass errno as it was right after the failing
// sqlite3_* call; the unix VFS leaves it there.
void SqliteConnection::ThrowIfStorageFull(int rc, int call_errno) const {
  const int recorded = sqlite3_system_errno(db_);
  const std::string cause = StorageFullCause(rc, recorded != 0 ? recorded : call_errno);
  if (cause.empty()) return;
  const char* file = sqlite3_db_filename(db_, "main");
  throw StorageFullError(fmt::format("cannot write database '{}': {}",
                                     file != nullptr && *file != '\0' ? file : path_, cause),
                         StoreErrorKind::kFull, rc);
}

void SqliteConnection::Exec(std::string_view sql) {
  const std::string text(sql);
  MaybeInjectFault(text);
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    const int exec_errno = errno;
    std::string message = error ? error : sqlite3_errstr(rc);
    sqlite3_free(error);
    ThrowIfStorageFull(sqlite3_extended_errcode(db_), exec_errno);
    throw StoreError(fmt::format("sqlite error {} ({}): {} [{}]", rc, sqlite3_errstr(rc), message,
                                 text.substr(0, 200)),
                     StoreErrorKindOf(rc), rc);
  }
}

Connection OpenSqlite(const std::string& path, const ConnectionOptions& options) {
  if (path.empty()) throw InputError("the database path is empty");
  sqlite3* db = nullptr;
  int flags = SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI;
  if (options.read_only) {
    flags |= SQLITE_OPEN_READONLY;
  } else {
    flags |= SQLITE_OPEN_READWRITE | (options.create ? SQLITE_OPEN_CREATE : 0);
  }
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close_v2(db);
    const bool may_create = options.create && !options.read_only;
    if ((rc & 0xff) == SQLITE_CANTOPEN && !may_create && access(path.c_str(), F_OK) != 0) {
      throw NotFoundError(fmt::format("no database at '{}'", path));
    }
    throw StoreError(fmt::format("cannot open database '{}': {}", path, message),
                     StoreErrorKindOf(rc), rc);
  }
  sqlite3_extended_result_codes(db, 1);
  auto impl = std::make_unique<SqliteConnection>(db, path, options.busy_timeout_ms);
  SqliteConnection& sqlite = *impl;
  Connection connection(std::move(impl), path, options.read_only);
  connection.Exec("PRAGMA foreign_keys = ON");
  if (!options.read_only) {
    // Switching a new file to WAL needs the exclusive lock; while another connection holds a
    // reserved lock (creating the schema) SQLite answers BUSY at once, without the busy handler
    // (deadlock avoidance), so the switch is retried here with the same jittered wait.
    for (int attempt = 0;; ++attempt) {
      try {
        Statement wal = connection.Prepare("PRAGMA journal_mode = WAL");
        wal.Run();
        break;
      } catch (const StoreError& e) {
        if (e.kind() != StoreErrorKind::kBusy || JitteredBusyHandler(sqlite.busy(), attempt) == 0) {
          throw;
        }
      }
    }
    connection.Exec("PRAGMA synchronous = NORMAL");
  }
  return connection;
}

sqlite3* SqliteHandle(const Connection& connection) {
  if (connection.backend() != Backend::kSqlite) return nullptr;
  return static_cast<SqliteConnection&>(connection.impl()).db();
}

Statement AdoptSqliteStatement(Connection& connection, sqlite3_stmt* stmt) {
  return Statement(
      std::make_unique<SqliteStatement>(static_cast<SqliteConnection&>(connection.impl()), stmt));
}

}  // namespace rotorstudy::store
