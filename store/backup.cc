// Online backup; see backup.h.
#include "store/backup.h"

#include <fmt/format.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <thread>

#include "engine/core/errors.h"
#include "store/database_files.h"

namespace rotorstudy::store {
namespace {

// The copy's own connection: rollback-journal mode (the default for a new file), so that when it
// closes, the copy is one self-contained file with nothing left in a -wal beside it.
class Destination {
 public:
  Destination(const std::string& path, const std::string& target) : target_(target) {
    const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr);
    if (rc != SQLITE_OK) Fail(rc, errno);
    sqlite3_extended_result_codes(db_, 1);
  }
  ~Destination() { Close(); }
  Destination(const Destination&) = delete;
  Destination& operator=(const Destination&) = delete;

  sqlite3* raw() const { return db_; }

  [[noreturn]] void Fail(int rc, int system_errno) const {
    const std::string cause = StorageFullCause(rc, system_errno);
    if (!cause.empty()) {
      throw StorageFullError(fmt::format("cannot write the backup '{}': {}", target_, cause),
                             StoreErrorKind::kFull, rc);
    }
    throw StoreError(fmt::format("backup to '{}' failed: {}", target_,
                                 db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc)),
                     StoreErrorKindOf(rc), rc);
  }

  std::int64_t Int(const char* sql) const {
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr);
    std::int64_t value = 0;
    if (rc == SQLITE_OK) {
      rc = sqlite3_step(stmt);
      if (rc == SQLITE_ROW) {
        value = sqlite3_column_int64(stmt, 0);
        rc = SQLITE_OK;
      }
    }
    const int system_errno = errno;
    sqlite3_finalize(stmt);
    if (rc != SQLITE_OK) Fail(rc, system_errno);
    return value;
  }

  void Close() {
    if (db_ == nullptr) return;
    const int rc = sqlite3_close(db_);
    if (rc != SQLITE_OK) {
      const int system_errno = errno;
      sqlite3_close_v2(db_);
      db_ = nullptr;
      Fail(rc, system_errno);
    }
    db_ = nullptr;
  }

 private:
  sqlite3* db_ = nullptr;
  std::string target_;
};

}  // namespace

BackupSummary BackupDatabase(Connection& source, const std::string& target,
                             const BackupOptions& options) {
  namespace fs = std::filesystem;
  if (source.backend() != Backend::kSqlite) {
    throw InputError(fmt::format(
        "db backup copies SQLite files; back up the PostgreSQL database '{}' with pg_dump",
        source.path()));
  }
  RefuseDatabaseFileTarget(source, target, "backup");
  std::error_code ec;
  const fs::file_status existing = fs::symlink_status(target, ec);
  if (fs::is_directory(fs::status(target, ec))) {
    throw InputError(fmt::format("cannot write the backup to '{}': it is a directory", target));
  }
  if (fs::exists(existing) && !options.force) {
    throw InputError(fmt::format("'{}' already exists (--force replaces it)", target));
  }

  BackupSummary summary;
  summary.source = DatabaseFiles(source).at(0);
  summary.target = target;
  PartialFile partial(target);
  Destination dest(partial.path(), target);

  // One read transaction for the whole copy: sqlite3_backup_step uses it rather than opening
  // (and closing) its own per step, so every page comes from the same snapshot and the copy never
  // restarts because a worker committed in between; in WAL mode a reader does not block writers.
  Transaction snapshot(source, TransactionMode::kDeferred);
  source.Prepare("SELECT count(*) FROM sqlite_schema").Run();

  sqlite3_backup* backup = sqlite3_backup_init(dest.raw(), "main", SqliteHandle(source), "main");
  if (backup == nullptr) dest.Fail(sqlite3_extended_errcode(dest.raw()), 0);
  const auto busy_since_reset = [] { return std::chrono::steady_clock::now(); };
  auto busy_since = busy_since_reset();
  bool busy = false;
  for (;;) {
    const int rc = sqlite3_backup_step(backup, options.pages_per_step);
    const int system_errno = errno;
    if (rc == SQLITE_DONE) break;
    if (rc == SQLITE_OK) {
      busy = false;
      if (options.on_progress) {
        const std::int64_t total = sqlite3_backup_pagecount(backup);
        options.on_progress(total - sqlite3_backup_remaining(backup), total);
      }
      continue;
    }
    if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED) {
      // Someone holds a lock the step needs (e.g. a checkpoint restarting the WAL): wait a little
      // and step again, up to the timeout.
      if (!busy) busy_since = busy_since_reset();
      busy = true;
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_since).count();
      if (waited > options.busy_timeout_s) {
        sqlite3_backup_finish(backup);
        throw StoreError(fmt::format("backup to '{}' gave up: the database stayed locked for {} s",
                                     target, options.busy_timeout_s));
      }
      ++summary.busy_waits;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    sqlite3_backup_finish(backup);
    dest.Fail(rc, system_errno);
  }
  summary.pages = sqlite3_backup_pagecount(backup);
  if (const int rc = sqlite3_backup_finish(backup); rc != SQLITE_OK) dest.Fail(rc, errno);
  snapshot.Commit();

  summary.page_size = dest.Int("PRAGMA page_size");
  summary.schema_version = static_cast<int>(dest.Int("PRAGMA user_version"));
  if (dest.Int("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name IN ('study', "
               "'evaluation', 'result')") == 3) {
    summary.studies = dest.Int("SELECT count(*) FROM study");
    summary.evaluations = dest.Int("SELECT count(*) FROM evaluation");
    summary.results = dest.Int("SELECT count(*) FROM result");
  }
  dest.Close();
  if (fs::exists(partial.path() + "-wal", ec)) {
    throw StoreError(fmt::format("backup to '{}' failed: the copy kept a write-ahead log", target));
  }
  if (options.force) {
    // Companions of a database the copy replaces would be applied to the copy: remove them.
    for (const char* suffix : {"-wal", "-shm", "-journal"}) fs::remove(target + suffix, ec);
  }
  partial.Commit();
  return summary;
}

}  // namespace rotorstudy::store
