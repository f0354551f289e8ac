// `rotorstudy blade modes`: rotating frequencies and mode types of a blade design (or of a user's
// blade property table), at the reference rotor speed or over a sweep, with a fan plot.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "cli/svg_plot.h"
#include "engine/rotor/rotor_parameters.h"

namespace rotorstudy::cli {

struct BladeModesArgs {
  std::string spec_path;  // study spec with [problem] kind = "rotor"; optional with a table
  std::string design = "baseline";  // "baseline" or x1,x2,… in the configuration's variables (SI)
  std::string rpm;                  // "" = the reference speed only; "start:stop:step" [rpm] sweep
  std::string plot_path;            // fan plot (SVG); implies a sweep 0:500:25 when `rpm` is empty
  bool json = false;                // one JSON object instead of tables
  std::string blade_table_path;     // CSV property table in place of the section model
};

// Runs the command and prints to `out`. Returns 0, or 1 when the blade cannot be analysed (the
// reason is printed). Throws UsageError for inconsistent arguments, SpecError / InputError for
// bad files or values.
int RunBladeModes(const BladeModesArgs& args, std::ostream& out);

// The part of a rotor study spec (read with the shared parser) this command uses: the
// configuration 1..4 and the variant "table8.1" | "table9.1".
struct BladeModesSpec {
  std::string source;
  int configuration = 1;
  rotor::BaselineVariant variant = rotor::BaselineVariant::kTable8_1;
};
BladeModesSpec ReadBladeModesSpec(const std::string& path);

// "start:stop:step" in rpm (start >= 0, stop >= start, step > 0); throws UsageError.
struct RpmRange {
  double start = 0.0, stop = 0.0, step = 0.0;
};
RpmRange ParseRpmRange(const std::string& text);

// The fan plot: frequencies hz[i][k] [Hz] of modes `names` at rotor speeds rpm[i] [rpm], the
// 1/rev … 6/rev lines and the nominal speed. The last mode (axial, ~19/rev) is left out and the
// plot says so.
LinePlot FanPlot(const std::vector<double>& rpm, const std::vector<std::vector<double>>& hz,
                 const std::vector<std::string>& names, double nominal_rpm,
                 const std::string& title);

}  // namespace rotorstudy::cli
