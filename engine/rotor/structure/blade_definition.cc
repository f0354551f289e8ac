// Piecewise-linear spanwise functions and the blade frame vectors; see blade_definition.h.
#include "engine/rotor/structure/blade_definition.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

double PiecewiseLinear::Value(double at) const {
  if (s.empty()) return 0.0;
  if (at <= s.front()) return y.front();
  if (at >= s.back()) return y.back();
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
  const double t = (at - s[i]) / (s[i + 1] - s[i]);
  return (1.0 - t) * y[i] + t * y[i + 1];
}

double PiecewiseLinear::Slope(double at) const {
  if (s.size() < 2 || at < s.front() || at >= s.back()) return 0.0;
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
  return (y[i + 1] - y[i]) / (s[i + 1] - s[i]);
}

Eigen::Vector3d BladeDefinition::ShaftAxisB() const {
  const double sb = std::sin(precone_rad), cb = std::cos(precone_rad);
  const double st = std::sin(pitch_rad), ct = std::cos(pitch_rad);
  return Eigen::Vector3d(sb, st * cb, ct * cb);
}

Eigen::Vector3d BladeDefinition::OmegaB() const { return rotor_speed_rad_s * ShaftAxisB(); }

Eigen::Vector3d BladeDefinition::RootPositionB() const {
  // First column of T_br = Rx(θp) Ry(βp) (seed Eq. 2.4): î_r = (cβ, −sθ sβ, −cθ sβ) in B.
  const double sb = std::sin(precone_rad), cb = std::cos(precone_rad);
  const double st = std::sin(pitch_rad), ct = std::cos(pitch_rad);
  return root_offset_m * Eigen::Vector3d(cb, -st * sb, -ct * sb);
}

bool BladeDefinition::IsValid(std::string* why) const {
  const OptionCheck check("BladeDefinition", why);
  if (!(length_m > 0.0)) return check.Fail("length_m", length_m, "must be > 0 m");
  if (!(root_offset_m >= 0.0)) return check.Fail("root_offset_m", root_offset_m, "must be >= 0 m");
  if (!(std::abs(precone_rad) < 0.5)) {
    return check.Fail("precone_rad", precone_rad, "must be in (-0.5, 0.5) rad");
  }
  if (!(rotor_speed_rad_s >= 0.0)) {
    return check.Fail("rotor_speed_rad_s", rotor_speed_rad_s, "must be >= 0 rad/s");
  }
  if (!section) return check.FailText("section", "empty", "needs a spanwise section function");
  if (twist.s.size() != twist.y.size()) {
    return check.FailText("twist",
                          fmt::format("{} stations, {} values", twist.s.size(), twist.y.size()),
                          "needs one value per station");
  }
  for (std::size_t i = 1; i < twist.s.size(); ++i) {
    if (!(twist.s[i] > twist.s[i - 1])) {
      return check.Fail(fmt::format("twist.s[{}]", i), twist.s[i], "stations must increase");
    }
  }
  for (std::size_t i = 0; i < breakpoints.size(); ++i) {
    if (!(breakpoints[i] > 0.0 && breakpoints[i] < 1.0)) {
      return check.Fail(fmt::format("breakpoints[{}]", i), breakpoints[i], "must be in (0, 1)");
    }
  }
  return true;
}

}  // namespace rotorstudy::rotor
