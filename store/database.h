// The store's one connection interface, over two backends: SQLite (the embedded default, a file
// path) and PostgreSQL 15 (a libpq URI, `postgresql://…` or `postgres://…`). Every repository in
// store/ runs its SQL through Connection, Statement and Transaction and never learns which
// backend it talks to, except through store/dialect.h, which holds every dialect difference.
//
// Promises, on both backends:
//  - Statements are written in the store's SQL (SQLite's spelling, `?` and `?NNN` placeholders;
//    store/dialect.h lists what is translated for PostgreSQL). Bind parameters are 1-based,
//    column indices 0-based. A bound integer is a 64-bit integer, a double an IEEE double (bit
//    for bit: PostgreSQL gets its shortest round-trip text), text is UTF-8.
//  - Atomicity: what runs between a Transaction's construction and Commit() is applied whole or
//    not at all; a Transaction that is destroyed without Commit() rolls back, also when an error
//    or a crash ends the process. A statement outside a Transaction is atomic by itself.
//  - Isolation: TransactionMode::kImmediate serializes writers: on SQLite by taking the write lock
//    at BEGIN IMMEDIATE, on PostgreSQL by one transaction-scoped advisory lock per database, so a
//    read-modify-write inside it sees every committed write and no concurrent one (exactly
//    SQLite's guarantee). kRowLocks is for the queue's claim and write-back: on PostgreSQL it
//    takes no global lock and relies on row locks (`FOR UPDATE SKIP LOCKED`, `FOR UPDATE`,
//    store/dialect.h), on SQLite it is kImmediate. kDeferred is a read snapshot.
//  - A finished evaluation (done, failed, cancelled) never becomes queued or running again, and
//    its result is written once: the queue (store/queue.h) checks the status inside the
//    transaction that writes, under the row's lock.
//  - Batches (store/queue.h ClaimBatch, WriteBackBatchAndClaim): a worker may claim k >= 1
//    evaluations in one transaction and write them back, with the next batch's claims, in one
//    transaction: one commit (one WAL flush on PostgreSQL with fsync and synchronous_commit on)
//    for k evaluations. Each claim of a batch keeps every promise of a single claim (its own
//    attempt, lease, expiry and write-back-once), the batch's leases are renewed together, and a
//    batch step is atomic like any Transaction: after a crash its claims are as the last commit
//    left them, and their leases expire as a dead worker's do. k is chosen by the worker from the
//    evaluation time (app/claim_batch_size.h).
//  - Errors: every failing backend call throws StoreError with the backend's message and the
//    statement, and a StoreErrorKind the caller may act on: kBusy (SQLite BUSY/LOCKED;
//    PostgreSQL serialization failure 40001, deadlock 40P01, lock not available 55P03) is worth
//    a retry (WithRetry); kConstraint (SQLite CONSTRAINT; PostgreSQL class 23); kReadOnly
//    (SQLite READONLY; PostgreSQL 25006 read-only transaction, 42501 insufficient privilege);
//    kFull (StorageFullError: SQLite FULL or I/O with ENOSPC/EFBIG/EDQUOT; PostgreSQL 53100);
//    kCantOpen (a file or server that cannot be opened; PostgreSQL class 08); kCorrupt (SQLite
//    CORRUPT/NOTADB; PostgreSQL XX001/XX002); kIo; kOther. A missing SQLite file opened without
//    creation throws NotFoundError; an empty path or URI InputError.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "engine/core/errors.h"

namespace rotorstudy::store {

enum class Backend { kSqlite, kPostgres };
const char* ToString(Backend backend);

// kPostgres for a libpq URI (`postgresql://` or `postgres://`), kSqlite for anything else.
Backend BackendOf(const std::string& location);

// A write failed because the storage would not take it: the file system is full, the file size
// limit (RLIMIT_FSIZE; SIGXFSZ is ignored so the write fails with EFBIG) was reached, a disk quota
// ran out, or the PostgreSQL server reported disk_full. The message names the database and the
// cause on one line; the transaction that hit it was rolled back.
class StorageFullError : public StoreError {
 public:
  using StoreError::StoreError;
};

// The type of one column value of the current row.
enum class ColumnKind { kNull, kInteger, kReal, kText, kBlob };

enum class TransactionMode { kDeferred, kImmediate, kRowLocks };

namespace detail {

// What a backend implements (store/sqlite.cc, store/postgres.cc).
class StatementImpl {
 public:
  virtual ~StatementImpl() = default;
  virtual void Bind(int index, double value) = 0;
  virtual void Bind(int index, std::int64_t value) = 0;
  virtual void Bind(int index, std::string_view value) = 0;
  virtual void BindNull(int index) = 0;
  virtual bool Step() = 0;
  // Back to before the first Step, bindings cleared.
  virtual void Reset() = 0;
  virtual int ColumnCount() const = 0;
  virtual std::string ColumnName(int column) const = 0;
  virtual ColumnKind Kind(int column) const = 0;
  virtual std::int64_t Int(int column) const = 0;
  virtual double Double(int column) const = 0;
  virtual std::string Text(int column) const = 0;
  virtual std::string Sql() const = 0;
};

class ConnectionImpl {
 public:
  virtual ~ConnectionImpl() = default;
  virtual Backend backend() const = 0;
  virtual void Exec(std::string_view sql) = 0;
  // persistent: the statement is kept in the connection's cache.
  virtual std::unique_ptr<StatementImpl> Prepare(std::string_view sql, bool persistent) = 0;
  virtual int Changes() const = 0;
  virtual bool InTransaction() const = 0;
  virtual bool writable() const = 0;
  virtual void Begin(TransactionMode mode) = 0;
  virtual void Commit() = 0;
  virtual void RollbackQuietly() noexcept = 0;
};

}  // namespace detail

// A prepared statement: owned (finalized when it goes out of scope) or borrowed from the
// connection's cache (reset and its bindings cleared when it goes out of scope).
class Statement {
 public:
  explicit Statement(std::unique_ptr<detail::StatementImpl> owned);
  explicit Statement(detail::StatementImpl* borrowed);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<std::int64_t>(value)); }
  Statement& Bind(int index, std::string_view value);
  Statement& Bind(int index, const char* value) { return Bind(index, std::string_view(value)); }
  Statement& Bind(int index, const std::string& value) {
    return Bind(index, std::string_view(value));
  }
  Statement& BindNull(int index);
  template <typename T>
  Statement& Bind(int index, const std::optional<T>& value) {
    return value ? Bind(index, *value) : BindNull(index);
  }

  // Advances; true while a row is available. Throws StoreError on failure.
  bool Step();
  // Runs to completion (for statements without rows or whose rows are ignored).
  void Run();
  void Reset();

  int ColumnCount() const;
  std::string ColumnName(int column) const;
  bool IsNull(int column) const;
  ColumnKind Kind(int column) const;
  // Integers; a boolean is 1 or 0.
  std::int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;
  std::optional<std::int64_t> OptionalInt(int column) const;
  std::optional<double> OptionalDouble(int column) const;
  std::optional<std::string> OptionalText(int column) const;
  std::string Sql() const;

  detail::StatementImpl& impl() { return *impl_; }

 private:
  std::unique_ptr<detail::StatementImpl> owned_;
  detail::StatementImpl* impl_;
};

struct ConnectionOptions {
  bool read_only = false;
  // Read-write only: create the SQLite file (or, on PostgreSQL, the store's schema `main` in
  // the database) when it does not exist. A read-only open never creates anything. Without
  // creation a missing SQLite file is refused with NotFoundError ("no database at 'PATH'").
  bool create = true;
  // How long one statement may wait for a lock before a kBusy error surfaces.
  int busy_timeout_ms = 60000;
};

class Connection {
 public:
  // Opens `location`: a libpq URI opens PostgreSQL (store/postgres.h), anything else an SQLite
  // file (store/sqlite.h). An empty location is refused with InputError.
  static Connection Open(const std::string& location, const ConnectionOptions& options = {});
  Connection(std::unique_ptr<detail::ConnectionImpl> impl, std::string path, bool read_only);
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&&) = delete;
  Connection(const Connection&) = delete;
  ~Connection();

  // Runs one or more statements without results or parameters.
  void Exec(std::string_view sql);
  // A fresh statement, finalized when it goes out of scope.
  Statement Prepare(std::string_view sql);
  // A statement from the per-connection cache (prepared once, reset when it goes out of scope).
  Statement Cached(const std::string& sql);

  // Rows changed by the last INSERT, UPDATE or DELETE.
  int Changes() const;
  bool InTransaction() const;
  bool read_only() const { return read_only_; }
  // False when the database cannot be written (opened read-only, or write-protected).
  bool writable() const;
  // The file path or the URI (without its password) as given.
  const std::string& path() const { return path_; }
  Backend backend() const;
  detail::ConnectionImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<detail::ConnectionImpl> impl_;
  std::string path_;
  bool read_only_;
  std::unordered_map<std::string, std::unique_ptr<detail::StatementImpl>> cache_;
};

// BEGIN on construction; ROLLBACK in the destructor unless Commit() was called.
class Transaction {
 public:
  explicit Transaction(Connection& connection, TransactionMode mode = TransactionMode::kImmediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void Commit();

 private:
  Connection& connection_;
  bool done_ = false;
};

// True when a StoreError is kBusy (retryable).
bool IsBusyError(const std::exception& e);

// Runs `body` (which opens its own Transaction) and retries it a bounded number of times with
// jittered exponential backoff when it fails with a kBusy error.
void WithRetry(const std::function<void()>& body, int max_attempts = 8);

// Current time in unix seconds from the database's clock, so every process agrees on lease
// expiry (SQLite: the host's clock; PostgreSQL: the server's).
double DatabaseNow(Connection& connection);

}  // namespace rotorstudy::store
