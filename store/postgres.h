// The PostgreSQL 15 backend of the store's connection interface (store/database.h), over libpq.
// `location` is any libpq connection URI (`postgresql://user@host:port/db?…`, including a Unix
// socket as `postgresql://user@/db?host=/path/to/socket-dir`). The store lives in the schema
// `main` of that database, first on the connection's search_path.
#pragma once

#include <string>
#include <string_view>

#include "store/database.h"

struct pg_conn;  // libpq's PGconn

namespace rotorstudy::store {

// Connects; read_only sets default_transaction_read_only. Throws StoreError kCantOpen with
// libpq's message when the server cannot be reached or refuses the login.
Connection OpenPostgres(const std::string& uri, const ConnectionOptions& options);

// The store's SQL with its `?` / `?NNN` placeholders as PostgreSQL's `$n` (a bare `?` is one more
// than the largest number so far, as in SQLite); string literals, quoted identifiers and comments
// are left alone. `parameters` receives the largest number.
std::string PostgresPlaceholders(std::string_view sql, int* parameters);

// The backend-neutral kind of a PostgreSQL SQLSTATE (database.h lists the mapping).
StoreErrorKind StoreErrorKindOfSqlState(const std::string& sqlstate);

// The URI without its password, for messages.
std::string RedactedUri(const std::string& uri);

// The libpq handle of a PostgreSQL connection, nullptr for another backend.
pg_conn* PostgresHandle(const Connection& connection);

// Sets or clears a per-statement time limit (statement_timeout) on a PostgreSQL connection.
void SetStatementTimeout(Connection& connection, double seconds);

}  // namespace rotorstudy::store
