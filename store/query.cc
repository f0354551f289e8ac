// Read-only user queries; see query.h.
#include "store/query.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cctype>
#include <chrono>
#include <set>
#include <string>

#include "engine/core/errors.h"
#include "store/postgres_query.h"
#include "store/schema.h"
#include "store/sqlite.h"
#include "store/views.h"

namespace rotorstudy::store {
namespace {

// Functions a query may not call: those that hand out or take raw pointers, or run foreign code.
// Checked against every built-in function of this SQLite 3.40 build (PRAGMA function_list, which
// has FTS3/4/5, R*Tree, JSON and math; its compile options include ENABLE_FTS3_TOKENIZER and
// ENABLE_LOAD_EXTENSION):
//  - fts3_tokenizer(name) returns the address of a tokenizer module as a blob (an address leak);
//    fts3_tokenizer(name, blob) installs a module from an address, i.e. runs code at an address
//    the caller chose. SQLITE_DBCONFIG_ENABLE_FTS3_TOKENIZER off stops only the second form.
//  - fts5(?1) takes an fts5_api pointer; its only use is from C through sqlite3_bind_pointer.
//  - load_extension(path[, entry]) loads and runs a shared library (also switched off below).
// Not denied: the FTS auxiliary functions (matchinfo, offsets, snippet, highlight, bm25, match,
// optimize) receive their cursor through sqlite3_result_pointer/sqlite3_value_pointer, which SQL
// text cannot forge (the hidden column reads as NULL); rtreenode/rtreedepth/rtreecheck parse
// blobs but take no pointers; everything else takes and returns plain values.
const std::set<std::string>& DeniedFunctions() {
  static const std::set<std::string> kDenied = {"fts3_tokenizer", "fts5", "load_extension"};
  return kDenied;
}

std::string Lower(const char* text) {
  std::string out = text != nullptr ? text : "";
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

struct AuthorizerState {
  bool allow_temp_views = false;  // while we create the study's TEMP views
  std::string denied_function;    // the last function refused, for the error message
};

// Allows reads everywhere, TEMP view creation (ours, before the user's SQL runs), functions not on
// the deny-list, and nothing else.
int ReadOnlyAuthorizer(void* user_data, int action, const char* arg1, const char* arg2,
                       const char* database, const char*) {
  auto* state = static_cast<AuthorizerState*>(user_data);
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_FUNCTION:
      // arg2 is the function's name, as spelled in the SQL.
      if (DeniedFunctions().count(Lower(arg2))) {
        state->denied_function = Lower(arg2);
        return SQLITE_DENY;
      }
      return SQLITE_OK;
    case SQLITE_CREATE_TEMP_VIEW:
      return state->allow_temp_views ? SQLITE_OK : SQLITE_DENY;
    case SQLITE_UPDATE:
      // SQLite itself asks for this while it loads the schema for an eponymous virtual table
      // (pragma_table_info); the file is opened read-only, so no write can follow.
      if (arg1 != nullptr && std::string(arg1) == "sqlite_master") return SQLITE_OK;
      [[fallthrough]];
    case SQLITE_INSERT:
    case SQLITE_DELETE:
      // Creating a TEMP view writes temp.sqlite_temp_schema; allowed only while we set up.
      if (state->allow_temp_views && database != nullptr && std::string(database) == "temp") {
        return SQLITE_OK;
      }
      return SQLITE_DENY;
    case SQLITE_PRAGMA: {
      // Introspection pragmas take an argument but never write; any other pragma only reads.
      static const std::set<std::string> kIntrospection = {
          "table_info",  "table_xinfo",      "index_list", "index_info",
          "index_xinfo", "foreign_key_list", "table_list"};
      if (arg2 == nullptr) return SQLITE_OK;
      return arg1 != nullptr && kIntrospection.count(arg1) ? SQLITE_OK : SQLITE_DENY;
    }
    default:
      return SQLITE_DENY;
  }
}

// One query connection per process; the authorizer's state lives as long as the program.
AuthorizerState authorizer_state;

// Interrupts the statement once the time spent inside sqlite3_step exceeds the limit.
struct StepClock {
  double limit_s = 0.0;
  double used_s = 0.0;  // in earlier steps
  std::chrono::steady_clock::time_point step_started;
  bool expired = false;
};

int OnProgress(void* user_data) {
  auto* clock = static_cast<StepClock*>(user_data);
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock->step_started).count();
  if (clock->used_s + now_s <= clock->limit_s) return 0;
  clock->expired = true;
  return 1;  // SQLITE_INTERRUPT
}

// Removes the progress handler when the query ends, however it ends.
class ProgressHandlerScope {
 public:
  ProgressHandlerScope(Connection& connection, StepClock* clock) : connection_(connection) {
    // Every 1000 virtual machine instructions: microseconds apart, and a clock read is ~20 ns.
    if (clock != nullptr)
      sqlite3_progress_handler(SqliteHandle(connection_), 1000, OnProgress, clock);
  }
  ~ProgressHandlerScope() {
    sqlite3_progress_handler(SqliteHandle(connection_), 0, nullptr, nullptr);
  }
  ProgressHandlerScope(const ProgressHandlerScope&) = delete;
  ProgressHandlerScope& operator=(const ProgressHandlerScope&) = delete;

 private:
  Connection& connection_;
};

}  // namespace

Connection OpenReadOnlyForQuery(const std::string& path, const std::string& study_name) {
  if (BackendOf(path) == Backend::kPostgres) return OpenPostgresForQuery(path, study_name);
  ConnectionOptions options;
  options.read_only = true;
  Connection connection = Connection::Open(path, options);
  EnsureCurrentSchema(connection);
  sqlite3* db = SqliteHandle(connection);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_FTS3_TOKENIZER, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  authorizer_state = AuthorizerState{};
  authorizer_state.allow_temp_views = true;
  sqlite3_set_authorizer(db, ReadOnlyAuthorizer, &authorizer_state);
  try {
    if (!study_name.empty()) CreateScopedTempViews(connection, study_name);
  } catch (...) {
    authorizer_state.allow_temp_views = false;
    throw;
  }
  authorizer_state.allow_temp_views = false;
  return connection;
}

std::vector<std::string> RunQuery(Connection& connection, const std::string& sql,
                                  const RowCallback& on_row, const QueryOptions& options) {
  if (connection.backend() == Backend::kPostgres) {
    return RunPostgresQuery(connection, sql, on_row, options.timeout_s);
  }
  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  authorizer_state.denied_function.clear();
  const int rc = sqlite3_prepare_v2(SqliteHandle(connection), sql.c_str(),
                                    static_cast<int>(sql.size()), &raw, &tail);
  // (SQLite reports a denied function as SQLITE_ERROR "not authorized to use function".)
  if (rc != SQLITE_OK && !authorizer_state.denied_function.empty()) {
    throw InputError(fmt::format(
        "function {}() is not allowed in a query: it exposes, takes or loads code pointers",
        authorizer_state.denied_function));
  }
  if (rc == SQLITE_AUTH) {
    throw InputError(
        fmt::format("query is read-only: this statement would change the database "
                    "and is refused ({})",
                    sqlite3_errmsg(SqliteHandle(connection))));
  }
  if (rc != SQLITE_OK) {
    throw InputError(fmt::format("query failed: {}", sqlite3_errmsg(SqliteHandle(connection))));
  }
  if (raw == nullptr) throw InputError("query is empty");
  Statement statement = AdoptSqliteStatement(connection, raw);
  if (tail != nullptr) {
    std::string rest(tail);
    if (rest.find_first_not_of(" \t\r\n;") != std::string::npos) {
      throw InputError("query must be a single SQL statement");
    }
  }
  if (!sqlite3_stmt_readonly(raw)) {
    throw InputError("query is read-only: this statement would change the database and is refused");
  }
  std::vector<std::string> columns;
  for (int i = 0; i < statement.ColumnCount(); ++i) columns.push_back(statement.ColumnName(i));
  std::vector<Cell> row(columns.size());
  StepClock clock;
  clock.limit_s = options.timeout_s;
  ProgressHandlerScope progress(connection, options.timeout_s > 0 ? &clock : nullptr);
  const auto step = [&] {
    clock.step_started = std::chrono::steady_clock::now();
    bool has_row = false;
    try {
      has_row = statement.Step();
    } catch (const StoreError&) {
      if (clock.expired) {
        throw QueryTimeoutError(
            fmt::format("query ran longer than {} s and was interrupted", options.timeout_s));
      }
      throw;
    }
    clock.used_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock.step_started)
            .count();
    return has_row;
  };
  while (step()) {
    for (int i = 0; i < static_cast<int>(columns.size()); ++i) {
      Cell& cell = row[static_cast<std::size_t>(i)];
      switch (statement.Kind(i)) {
        case ColumnKind::kInteger:
          cell.type = Cell::Type::kInteger;
          cell.integer = statement.Int(i);
          break;
        case ColumnKind::kReal:
          cell.type = Cell::Type::kReal;
          cell.real = statement.Double(i);
          break;
        case ColumnKind::kNull:
          cell.type = Cell::Type::kNull;
          break;
        default:
          cell.type = Cell::Type::kText;
          cell.text = statement.Text(i);
          break;
      }
    }
    on_row(columns, row);
  }
  return columns;
}

std::vector<std::string> ForEachEvaluationRow(Connection& connection, const RowCallback& on_row) {
  return RunQuery(connection, "SELECT * FROM v_evaluations ORDER BY evaluation_id", on_row);
}

}  // namespace rotorstudy::store
