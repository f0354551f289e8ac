// Printing what the fit service (app/fit_service.h) computes: predictions as CSV, error
// measures as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "app/fit_service.h"

namespace rotorstudy::cli {

// The inputs, then `<response>` and, where the model has a variance, `<response>_stderr`.
void WritePointsCsv(std::ostream& out, const app::PointsTable& table);

// Error measures as a JSON object (NaN as null).
nlohmann::ordered_json ErrorsJson(const sbo::ErrorMeasures& e);

}  // namespace rotorstudy::cli
