// `rotorstudy query` and `export` on PostgreSQL (store/query.h is the contract): a connection
// whose transactions are read-only, the study's TEMP views, a statement_timeout per query, one
// statement beginning with SELECT, WITH, VALUES, TABLE or EXPLAIN, and a deny-list of functions
// that read the server's files, sleep, signal backends, change settings or take locks
// (pg_read_file, pg_sleep, …; DeniedPostgresFunction). The fence that holds against anything the
// list misses is the role: run queries as a role without superuser rights and without the
// pg_read_server_files / pg_execute_server_program roles (README, "Running on a cluster").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "store/query.h"

namespace rotorstudy::store {

Connection OpenPostgresForQuery(const std::string& uri, const std::string& study_name);

std::vector<std::string> RunPostgresQuery(Connection& connection, const std::string& sql,
                                          const RowCallback& on_row, double timeout_s);

// The first function the SQL calls (an identifier followed by `(`, outside literals and comments,
// case folded) that is on the deny-list, or nothing.
std::optional<std::string> DeniedPostgresFunction(const std::string& sql);

}  // namespace rotorstudy::store
