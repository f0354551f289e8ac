// Text helpers of the report; see report_format.h.
#include "cli/report/report_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rotorstudy::cli {

std::string WithUnits(const std::string& name, const std::string& units) {
  return fmt::format("{} [{}]", name, units.empty() ? "-" : units);
}

std::string ShortNumber(double value) {
  if (!std::isfinite(value)) return "–";
  return fmt::format("{:.4g}", value);
}

}  // namespace rotorstudy::cli
