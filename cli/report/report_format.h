// Small text helpers of the HTML report: numbers and units (escaping and the sequential colour
// map are svg_plot.h's).
#pragma once

#include <string>

#include "cli/svg_plot.h"  // Escape, Viridis

namespace rotorstudy::cli {

// "name [units]" ("[-]" for nondimensional or unknown units).
std::string WithUnits(const std::string& name, const std::string& units);
// A compact number (4 significant digits; "–" for NaN).
std::string ShortNumber(double value);

}  // namespace rotorstudy::cli
