// The [noise] settings; see rotor_noise_settings.h.
#include "engine/problem/rotor/rotor_noise_settings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/design_space.h"
#include "engine/core/option_check.h"

namespace rotorstudy::problem {

bool RotorNoiseSettings::AppliesTo(const std::string& condition) const {
  return enabled && std::find(conditions.begin(), conditions.end(), condition) != conditions.end();
}

rotor::acoustics::AcousticPath RotorNoiseSettings::PathAt(const std::string& level) const {
  using rotor::acoustics::AcousticPath;
  if (path == "panel" || (path == "auto" && level == "high")) return AcousticPath::kPanel;
  return AcousticPath::kCompact;
}

bool RotorNoiseSettings::IsValid(std::string* why) const {
  const OptionCheck check("RotorNoiseSettings", why);
  if (path != "auto" && path != "compact" && path != "panel") {
    return check.Fail("path", path, "must be \"auto\", \"compact\" or \"panel\"");
  }
  if (!(thickness_ratio > 0.0 && thickness_ratio <= 0.3)) {
    return check.Fail("thickness_ratio", thickness_ratio, "must be in (0, 0.3]");
  }
  if (!(j_n_limit_pa >= 0.0) || !std::isfinite(j_n_limit_pa)) {
    return check.Fail("j_n_limit_pa", j_n_limit_pa, "must be finite and >= 0 Pa (0: no limit)");
  }
  return options.IsValid(why);
}

std::string RotorNoiseSettings::Canonical() const {
  if (!enabled) return "noise=off";
  std::string conds;
  for (const std::string& c : conditions) conds += c + ";";
  const rotor::acoustics::RotorNoiseOptions& o = options;
  return fmt::format(
      "noise=(conditions={} path={} horizontal={} tc={} threshold={} width={} depth={} half={} "
      "points={} mic={},{},{} panels={} samples={} limit={})",
      conds, path, carpet_horizontal ? 1 : 0, FormatExact(thickness_ratio),
      FormatExact(o.threshold_db), FormatExact(o.smooth_width_db),
      FormatExact(o.carpet.depth_radii), FormatExact(o.carpet.half_width_radii),
      o.carpet.points_per_side, FormatExact(o.microphone_radii.x()),
      FormatExact(o.microphone_radii.y()), FormatExact(o.microphone_radii.z()), o.chordwise_panels,
      o.samples_per_revolution, FormatExact(j_n_limit_pa));
}

}  // namespace rotorstudy::problem
