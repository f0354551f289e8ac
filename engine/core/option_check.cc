// The one form of option messages; see option_check.h.
#include "engine/core/option_check.h"

#include <fmt/format.h>

namespace rotorstudy {

std::string IntervalText(const std::string& lo, const std::string& hi, bool open_lower,
                         bool open_upper, const std::string& unit) {
  return fmt::format("{}{}, {}{}{}", open_lower ? "(" : "[", lo, hi, open_upper ? ")" : "]",
                     unit.empty() ? "" : " " + unit);
}

std::string OptionMessage(const std::string& field, const std::string& value,
                          const std::string& rule) {
  return fmt::format("{} = {}: {}", field, value, rule);
}

std::string FlagMessage(const std::string& flag, const std::string& value,
                        const std::string& problem) {
  return fmt::format("{}: {} {}", flag, value, problem);
}

}  // namespace rotorstudy
