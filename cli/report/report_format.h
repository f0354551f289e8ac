// Small text helpers of the HTML report: escaping, numbers, units, a sequential colour map.
#pragma once

#include <string>

namespace rotorstudy::cli {

// Escapes &, <, > and " for HTML text and attributes.
std::string Escape(const std::string& text);
// "name [units]" ("[-]" for nondimensional or unknown units).
std::string WithUnits(const std::string& name, const std::string& units);
// A compact number (4 significant digits; "–" for NaN).
std::string ShortNumber(double value);
// Viridis-like sequential colour for t in [0, 1] (dark blue → green → yellow), as #rrggbb.
std::string Viridis(double t);

}  // namespace rotorstudy::cli
