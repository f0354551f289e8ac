// One message form for every invalid option, whatever checks it: "Struct.field = value: rule"
// (e.g. "WorkerOptions.lease_s = 1e+11: not in [1, 86400] seconds"), and one way to write an
// interval, shared with the command line's range checks (cli/option_range.h).
//
// An options struct's IsValid(std::string* why) names its own struct and member, also when it is
// checked as part of a larger one (the innermost struct names the field); a spec key the user
// wrote is named by the spec reader around it (docs/spec.md, "Error messages").
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <type_traits>

namespace rotorstudy {

// "[lo, hi]", "(lo, hi]", "[lo, hi)" or "(lo, hi)", then " unit" when unit is not empty.
std::string IntervalText(const std::string& lo, const std::string& hi, bool open_lower,
                         bool open_upper, const std::string& unit = "");

// "field = value: rule"; field names the struct and the member ("WorkerOptions.jobs").
std::string OptionMessage(const std::string& field, const std::string& value,
                          const std::string& rule);

// A flag's value a command refuses after parsing, worded as CLI11 words the range checks of
// cli/option_range.h: "--fix-at: 'middle' is not optimum or center".
std::string FlagMessage(const std::string& flag, const std::string& value,
                        const std::string& problem);

// An option's value as OptionMessage shows it: text in single quotes, numbers as fmt's shortest
// round trip ("0.1", "1e+300"), booleans as true/false.
template <typename T>
std::string OptionValue(const T& value) {
  if constexpr (std::is_convertible_v<const T&, std::string_view>) {
    return fmt::format("'{}'", std::string_view(value));
  } else {
    return fmt::format("{}", value);
  }
}

// The checks of one options struct inside its IsValid(std::string* why):
//   const OptionCheck check("FixedPointOptions", why);
//   if (max_iterations < 1) return check.Fail("max_iterations", max_iterations, "must be >= 1");
// Fail sets *why (when why is not null) to "FixedPointOptions.max_iterations = 0: must be >= 1"
// and returns false.
class OptionCheck {
 public:
  OptionCheck(std::string struct_name, std::string* why)
      : struct_name_(std::move(struct_name)), why_(why) {}

  template <typename T>
  bool Fail(const std::string& field, const T& value, const std::string& rule) const {
    return FailText(field, OptionValue(value), rule);
  }
  // For a value already written as text (several fields at once, "3/2/2/1").
  bool FailText(const std::string& field, const std::string& value, const std::string& rule) const {
    if (why_ != nullptr) *why_ = OptionMessage(struct_name_ + "." + field, value, rule);
    return false;
  }

 private:
  std::string struct_name_;
  std::string* why_;
};

}  // namespace rotorstudy
