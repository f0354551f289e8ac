// Read-only user queries on PostgreSQL; see postgres_query.h.
#include "store/postgres_query.h"

#include <fmt/format.h>
#include <libpq-fe.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "store/postgres.h"
#include "store/schema.h"
#include "store/views.h"

namespace rotorstudy::store {
namespace {

// Prefixes of function names a query may not call, each a family: server files (pg_read_file,
// pg_read_binary_file, pg_ls_dir, pg_stat_file, pg_file_*), large objects (lo_import, lo_export,
// lo_get, …, which read and write server files or the database), time (pg_sleep*), other
// backends and the server (pg_terminate_backend, pg_cancel_backend, pg_reload_conf,
// pg_rotate_logfile, pg_promote, pg_switch_wal, pg_backup_*, pg_log_*), settings (set_config),
// locks and notifications (pg_advisory_*, pg_try_advisory_*, pg_notify), replication and
// logical decoding (pg_create_*, pg_drop_*, pg_replication_*, pg_logical_*), foreign servers
// (dblink*) and whole-database XML dumps (*_to_xml*, which run queries given as text).
constexpr const char* kDeniedPrefixes[] = {
    "pg_read_",        "pg_ls_",          "pg_stat_file", "pg_file_",   "lo_",
    "pg_sleep",        "pg_terminate_",   "pg_cancel_",   "pg_reload_", "pg_rotate_",
    "pg_promote",      "pg_switch_",      "pg_backup_",   "pg_log_",    "set_config",
    "pg_advisory",     "pg_try_advisory", "pg_notify",    "pg_create_", "pg_drop_",
    "pg_replication_", "pg_logical_",     "dblink",       "pg_import_", "pg_export_",
    "pg_start_backup", "pg_stop_backup",  "txid_current", "nextval",    "setval"};

bool Denied(const std::string& name) {
  for (const char* prefix : kDeniedPrefixes) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return name.find("_to_xml") != std::string::npos;
}

std::string FirstKeyword(const std::string& sql) {
  std::size_t i = 0;
  for (;;) {
    while (i < sql.size() && (std::isspace(static_cast<unsigned char>(sql[i])) || sql[i] == '(')) {
      ++i;
    }
    if (sql.compare(i, 2, "--") == 0) {
      i = sql.find('\n', i);
      if (i == std::string::npos) return "";
      continue;
    }
    if (sql.compare(i, 2, "/*") == 0) {
      i = sql.find("*/", i);
      if (i == std::string::npos) return "";
      i += 2;
      continue;
    }
    break;
  }
  std::string word;
  while (i < sql.size() && std::isalpha(static_cast<unsigned char>(sql[i]))) {
    word += static_cast<char>(std::toupper(static_cast<unsigned char>(sql[i++])));
  }
  return word;
}

// True when a `;` outside literals and comments is followed by more than blanks.
bool HasSecondStatement(const std::string& sql) {
  bool after_semicolon = false;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (c == '\'' || c == '"') {
      const std::size_t end = sql.find(c, i + 1);
      if (end == std::string::npos) return after_semicolon;
      if (after_semicolon) return true;
      i = end;
    } else if (c == '-' && i + 1 < sql.size() && sql[i + 1] == '-') {
      i = sql.find('\n', i);
      if (i == std::string::npos) return false;
    } else if (c == '/' && i + 1 < sql.size() && sql[i + 1] == '*') {
      i = sql.find("*/", i + 2);
      if (i == std::string::npos) return false;
      ++i;
    } else if (c == ';') {
      after_semicolon = true;
    } else if (after_semicolon && !std::isspace(static_cast<unsigned char>(c))) {
      return true;
    }
  }
  return false;
}

Cell CellOf(const PGresult* result, int row, int column) {
  Cell cell;
  if (PQgetisnull(result, row, column)) return cell;
  const char* v = PQgetvalue(result, row, column);
  switch (PQftype(result, column)) {
    case 16:  // bool
      cell.type = Cell::Type::kInteger;
      cell.integer = v[0] == 't' ? 1 : 0;
      return cell;
    case 20:  // int8
    case 21:  // int2
    case 23:  // int4
    case 26:  // oid
      cell.type = Cell::Type::kInteger;
      cell.integer = std::strtoll(v, nullptr, 10);
      return cell;
    case 1700:  // numeric: an integer when it has no fraction
      if (std::strpbrk(v, ".eEN") == nullptr) {
        cell.type = Cell::Type::kInteger;
        cell.integer = std::strtoll(v, nullptr, 10);
        return cell;
      }
      [[fallthrough]];
    case 700:  // float4
    case 701:  // float8
      cell.type = Cell::Type::kReal;
      cell.real = std::strtod(v, nullptr);
      return cell;
    default:
      cell.type = Cell::Type::kText;
      cell.text.assign(v, static_cast<std::size_t>(PQgetlength(result, row, column)));
      return cell;
  }
}

}  // namespace

std::optional<std::string> DeniedPostgresFunction(const std::string& sql) {
  for (std::size_t i = 0; i < sql.size();) {
    const char c = sql[i];
    if (c == '\'') {
      const std::size_t end = sql.find('\'', i + 1);
      if (end == std::string::npos) break;
      i = end + 1;
      continue;
    }
    if (c == '-' && i + 1 < sql.size() && sql[i + 1] == '-') {
      const std::size_t end = sql.find('\n', i);
      if (end == std::string::npos) break;
      i = end;
      continue;
    }
    if (c == '/' && i + 1 < sql.size() && sql[i + 1] == '*') {
      const std::size_t end = sql.find("*/", i + 2);
      if (end == std::string::npos) break;
      i = end + 2;
      continue;
    }
    std::string name;
    std::size_t j = i;
    if (c == '"') {  // a quoted identifier names a function as well
      const std::size_t end = sql.find('"', i + 1);
      if (end == std::string::npos) break;
      name = sql.substr(i + 1, end - i - 1);
      j = end + 1;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (j < sql.size() &&
             (std::isalnum(static_cast<unsigned char>(sql[j])) || sql[j] == '_' || sql[j] == '$')) {
        ++j;
      }
      name = sql.substr(i, j - i);
    } else {
      ++i;
      continue;
    }
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    std::size_t k = j;
    while (k < sql.size() && std::isspace(static_cast<unsigned char>(sql[k]))) ++k;
    if (k < sql.size() && sql[k] == '(' && Denied(name)) return name;
    i = j;
  }
  return std::nullopt;
}

Connection OpenPostgresForQuery(const std::string& uri, const std::string& study_name) {
  ConnectionOptions options;
  options.read_only = true;
  Connection connection = Connection::Open(uri, options);
  EnsureCurrentSchema(connection);
  if (!study_name.empty()) {
    // TEMP views are the session's own; a read-only transaction may not create them, so they
    // are made in one writable transaction before the user's SQL runs.
    connection.Exec("BEGIN READ WRITE");
    try {
      CreateScopedTempViews(connection, study_name);
      connection.Exec("COMMIT");
    } catch (...) {
      connection.Exec("ROLLBACK");
      throw;
    }
  }
  return connection;
}

std::vector<std::string> RunPostgresQuery(Connection& connection, const std::string& sql,
                                          const RowCallback& on_row, double timeout_s) {
  const std::string keyword = FirstKeyword(sql);
  if (keyword.empty()) throw InputError("query is empty");
  if (HasSecondStatement(sql)) throw InputError("query must be a single SQL statement");
  if (keyword != "SELECT" && keyword != "WITH" && keyword != "VALUES" && keyword != "TABLE" &&
      keyword != "EXPLAIN") {
    throw InputError(fmt::format(
        "query is read-only: this statement would change the database and is refused ({})",
        keyword));
  }
  if (const auto denied = DeniedPostgresFunction(sql)) {
    throw InputError(fmt::format(
        "function {}() is not allowed in a query: it reaches the server's files, processes, "
        "settings or locks",
        *denied));
  }
  pg_conn* conn = PostgresHandle(connection);
  connection.Exec("BEGIN READ ONLY");
  struct Rollback {
    Connection& c;
    ~Rollback() {
      try {
        c.Exec("ROLLBACK");
      } catch (...) {
      }
    }
  } rollback{connection};
  // A role with superuser rights or file access (pg_read_server_files, pg_write_server_files,
  // pg_execute_server_program) runs the query as pg_read_all_data instead: every table and view
  // readable, nothing else. A role without them runs as itself (README, "Running on a cluster").
  {
    Statement powerful = connection.Prepare(
        "SELECT r.rolsuper OR pg_has_role(current_user, 'pg_read_server_files', 'USAGE') OR "
        "pg_has_role(current_user, 'pg_write_server_files', 'USAGE') OR "
        "pg_has_role(current_user, 'pg_execute_server_program', 'USAGE') FROM pg_roles r WHERE "
        "r.rolname = current_user");
    if (powerful.Step() && powerful.Int(0) != 0) {
      powerful.Reset();
      try {
        connection.Exec("SET LOCAL ROLE pg_read_all_data");
      } catch (const StoreError& e) {
        throw InputError(fmt::format(
            "query refused: the database role has superuser rights or file access and cannot "
            "take the role pg_read_all_data ({}); query with a role of its own (README, "
            "\"Running on a cluster\")",
            e.what()));
      }
    }
  }
  // SET LOCAL: the limit ends with the transaction.
  connection.Exec(fmt::format("SET LOCAL statement_timeout = {}",
                              timeout_s > 0 ? std::max(1LL, std::llround(timeout_s * 1000.0)) : 0));
  if (PQsendQueryParams(conn, sql.c_str(), 0, nullptr, nullptr, nullptr, nullptr, 0) == 0) {
    throw InputError(fmt::format("query failed: {}", PQerrorMessage(conn)));
  }
  PQsetSingleRowMode(conn);  // rows arrive one at a time: memory stays bounded
  std::vector<std::string> columns;
  std::vector<Cell> row;
  std::string error, sqlstate;
  while (PGresult* result = PQgetResult(conn)) {
    const ExecStatusType status = PQresultStatus(result);
    if (status == PGRES_SINGLE_TUPLE || status == PGRES_TUPLES_OK) {
      if (columns.empty()) {
        for (int i = 0; i < PQnfields(result); ++i) columns.push_back(PQfname(result, i));
        row.resize(columns.size());
      }
      for (int r = 0; r < PQntuples(result) && error.empty(); ++r) {
        for (int i = 0; i < static_cast<int>(columns.size()); ++i) {
          row[static_cast<std::size_t>(i)] = CellOf(result, r, i);
        }
        try {
          on_row(columns, row);
        } catch (...) {
          PQclear(result);
          while (PGresult* rest = PQgetResult(conn)) PQclear(rest);
          throw;
        }
      }
    } else if (status != PGRES_COMMAND_OK && error.empty()) {
      const char* state = PQresultErrorField(result, PG_DIAG_SQLSTATE);
      sqlstate = state != nullptr ? state : "";
      error = PQresultErrorMessage(result);
      while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    }
    PQclear(result);
  }
  if (!error.empty()) {
    if (sqlstate == "57014") {
      throw QueryTimeoutError(
          fmt::format("query ran longer than {} s and was interrupted", timeout_s));
    }
    if (sqlstate == "25006") {
      throw InputError(fmt::format(
          "query is read-only: this statement would change the database and is refused ({})",
          error));
    }
    throw InputError(fmt::format("query failed: {}", error));
  }
  return columns;
}

}  // namespace rotorstudy::store
