// The typed rows of a result; see result_records.h.
#include "store/result_records.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "engine/core/errors.h"
#include "store/sql_util.h"

namespace rotorstudy::store {

namespace {

// The tables a result may write, and their columns (a row's names map to these; "update" is
// stored as update_index, a keyword otherwise).
const std::map<std::string, std::set<std::string>>& KnownTables() {
  static const std::map<std::string, std::set<std::string>> tables = {
      {"hhc_update",
       {"update_index", "cost", "c_wu", "peak_deg", "j_v", "j_p", "wake_updates", "wake_residual",
        "trim_residual", "periodicity_residual", "revolutions", "u_deg", "z", "z_predicted",
        "accepted", "step_factor"}},
      {"hhc_transfer", {"kind", "n_rows", "n_cols", "matrix"}},
  };
  return tables;
}

std::string ColumnOf(const std::string& name) {
  if (name == "update") return "update_index";
  if (name == "rows") return "n_rows";
  if (name == "cols") return "n_cols";
  return name;
}

}  // namespace

void InsertResultRows(Connection& connection, std::int64_t result_id,
                      const std::vector<ResultRow>& rows) {
  for (const ResultRow& row : rows) {
    const auto table = KnownTables().find(row.table);
    if (table == KnownTables().end()) {
      throw StoreError(fmt::format("a result row names the unknown table '{}'", row.table));
    }
    std::string names = "result_id", markers = "?";
    auto add = [&](const std::string& name) {
      const std::string column = ColumnOf(name);
      if (!table->second.count(column)) {
        throw StoreError(
            fmt::format("a result row names the unknown column {}.{}", row.table, column));
      }
      names += ", " + QuoteIdentifier(column);
      markers += ", ?";
    };
    for (const auto& [name, value] : row.numbers) add(name);
    for (const auto& [name, value] : row.texts) add(name);
    Statement insert = connection.Cached(
        fmt::format("INSERT INTO {} ({}) VALUES ({})", row.table, names, markers));
    int index = 1;
    insert.Bind(index++, result_id);
    for (const auto& [name, value] : row.numbers) insert.Bind(index++, value);
    for (const auto& [name, value] : row.texts) insert.Bind(index++, value);
    insert.Run();
  }
}

}  // namespace rotorstudy::store
