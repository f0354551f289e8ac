// Printing fit results; see fit_output.h.
#include "cli/fit_output.h"

#include <fmt/format.h>

#include <cmath>

#include "cli/table_output.h"
#include "engine/core/design_space.h"

namespace rotorstudy::cli {
void WritePointsCsv(std::ostream& out, const app::PointsTable& table) {
  WriteCsvHeader(out, table.columns);
  for (const auto& row : table.rows) {
    std::vector<store::Cell> cells;
    for (double x : row) cells.push_back(RealCell(x));
    WriteCsvRow(out, cells);
  }
}

nlohmann::ordered_json ErrorsJson(const sbo::ErrorMeasures& e) {
  if (e.count == 0) return nullptr;
  const auto number = [](double x) { return JsonCell(RealCell(x)); };
  return {{"count", e.count},
          {"normalizer", number(e.normalizer)},
          {"mean_error", number(e.average)},
          {"max_error", number(e.maximum)},
          {"min_error", number(e.minimum)},
          {"rmse", number(e.rmse)},
          {"mae", number(e.mae)},
          {"max_abs", number(e.max_abs)},
          {"r2", number(e.r_squared)}};
}

}  // namespace rotorstudy::cli
