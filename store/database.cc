// The backend-neutral connection interface; see database.h.
#include "store/database.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "engine/core/seed.h"
#include "store/postgres.h"
#include "store/sql_util.h"
#include "store/sqlite.h"

namespace rotorstudy::store {

const char* ToString(Backend backend) {
  return backend == Backend::kPostgres ? "postgresql" : "sqlite";
}

Backend BackendOf(const std::string& location) {
  if (location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0) {
    return Backend::kPostgres;
  }
  return Backend::kSqlite;
}

// ---------------------------------------------------------------------------------- Statement

Statement::Statement(std::unique_ptr<detail::StatementImpl> owned)
    : owned_(std::move(owned)), impl_(owned_.get()) {}
Statement::Statement(detail::StatementImpl* borrowed) : impl_(borrowed) {}
Statement::Statement(Statement&& other) noexcept
    : owned_(std::move(other.owned_)), impl_(other.impl_) {
  other.impl_ = nullptr;
}
Statement::~Statement() {
  if (impl_ != nullptr && owned_ == nullptr) impl_->Reset();
}

Statement& Statement::Bind(int index, double value) {
  impl_->Bind(index, value);
  return *this;
}
Statement& Statement::Bind(int index, std::int64_t value) {
  impl_->Bind(index, value);
  return *this;
}
Statement& Statement::Bind(int index, std::string_view value) {
  impl_->Bind(index, value);
  return *this;
}
Statement& Statement::BindNull(int index) {
  impl_->BindNull(index);
  return *this;
}
bool Statement::Step() { return impl_->Step(); }
void Statement::Run() {
  while (Step()) {
  }
}
void Statement::Reset() { impl_->Reset(); }
int Statement::ColumnCount() const { return impl_->ColumnCount(); }
std::string Statement::ColumnName(int column) const { return impl_->ColumnName(column); }
bool Statement::IsNull(int column) const { return impl_->Kind(column) == ColumnKind::kNull; }
ColumnKind Statement::Kind(int column) const { return impl_->Kind(column); }
std::int64_t Statement::Int(int column) const { return impl_->Int(column); }
double Statement::Double(int column) const { return impl_->Double(column); }
std::string Statement::Text(int column) const { return impl_->Text(column); }
std::optional<std::int64_t> Statement::OptionalInt(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Int(column);
}
std::optional<double> Statement::OptionalDouble(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Double(column);
}
std::optional<std::string> Statement::OptionalText(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Text(column);
}
std::string Statement::Sql() const { return impl_->Sql(); }

// --------------------------------------------------------------------------------- Connection

Connection Connection::Open(const std::string& location, const ConnectionOptions& options) {
  if (location.empty()) throw InputError("the database path is empty");
  if (BackendOf(location) == Backend::kPostgres) return OpenPostgres(location, options);
  return OpenSqlite(location, options);
}

Connection::Connection(std::unique_ptr<detail::ConnectionImpl> impl, std::string path,
                       bool read_only)
    : impl_(std::move(impl)), path_(std::move(path)), read_only_(read_only) {}

Connection::Connection(Connection&& other) noexcept
    : impl_(std::move(other.impl_)),
      path_(std::move(other.path_)),
      read_only_(other.read_only_),
      cache_(std::move(other.cache_)) {
  other.cache_.clear();
}

Connection::~Connection() {
  cache_.clear();  // statements before their connection
  impl_.reset();
}

void Connection::Exec(std::string_view sql) { impl_->Exec(sql); }
Statement Connection::Prepare(std::string_view sql) {
  return Statement(impl_->Prepare(sql, false));
}
Statement Connection::Cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) it = cache_.emplace(sql, impl_->Prepare(sql, true)).first;
  return Statement(it->second.get());
}
int Connection::Changes() const { return impl_->Changes(); }
bool Connection::InTransaction() const { return impl_->InTransaction(); }
bool Connection::writable() const { return impl_->writable(); }
Backend Connection::backend() const { return impl_->backend(); }

// -------------------------------------------------------------------------------- Transaction

Transaction::Transaction(Connection& connection, TransactionMode mode) : connection_(connection) {
  connection_.impl().Begin(mode);
}

Transaction::~Transaction() {
  if (!done_ && connection_.InTransaction()) connection_.impl().RollbackQuietly();
}

void Transaction::Commit() {
  connection_.impl().Commit();
  done_ = true;
}

// ------------------------------------------------------------------------------------- Retry

bool IsBusyError(const std::exception& e) {
  const auto* store_error = dynamic_cast<const StoreError*>(&e);
  return store_error != nullptr && store_error->kind() == StoreErrorKind::kBusy;
}

void WithRetry(const std::function<void()>& body, int max_attempts) {
  Rng rng(Mix64(
      static_cast<std::uint64_t>(getpid()) ^
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count())));
  double backoff_ms = 5.0;
  for (int attempt = 1;; ++attempt) {
    try {
      body();
      return;
    } catch (const StoreError& e) {
      if (!IsBusyError(e) || attempt >= max_attempts) throw;
      std::this_thread::sleep_for(std::chrono::microseconds(
          static_cast<long>(1000.0 * backoff_ms * (0.5 + rng.Uniform01()))));
      backoff_ms = std::min(backoff_ms * 2.0, 1000.0);
    }
  }
}

double DatabaseNow(Connection& connection) {
  Statement now = connection.Cached(std::string("SELECT ") + kNowSql);
  now.Step();
  return now.Double(0);
}

}  // namespace rotorstudy::store
