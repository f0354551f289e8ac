// Frequency, resonance, autorotation and side-constraint margins; see structural_constraints.h.
#include "engine/problem/rotor/structural_constraints.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/core/option_check.h"

namespace rotorstudy::problem {

StructuralConstraintOptions StructuralConstraintOptions::Chapter8() { return {}; }

StructuralConstraintOptions StructuralConstraintOptions::Chapter10() {
  StructuralConstraintOptions o;
  o.bounds.lag_lower = 0.50;
  o.autorotation_fraction = 0.8;
  return o;
}

bool StructuralConstraintOptions::IsValid(std::string* why) const {
  const OptionCheck check("StructuralConstraintOptions", why);
  const FrequencyBounds& b = bounds;
  for (auto [name, lo, hi] :
       {std::tuple{"lag", b.lag_lower, b.lag_upper}, std::tuple{"flap", b.flap_lower, b.flap_upper},
        std::tuple{"torsion", b.torsion_lower, b.torsion_upper}}) {
    if (!(lo > 0.0 && hi > lo)) {
      return check.FailText(fmt::format("bounds.{}_lower/{}_upper", name, name),
                            fmt::format("[{}, {}]", lo, hi),
                            "must satisfy 0 < lower < upper (/rev)");
    }
  }
  if (!(resonance_clearance_per_rev > 0.0 && resonance_clearance_per_rev < 0.5)) {
    return check.Fail("resonance_clearance_per_rev", resonance_clearance_per_rev,
                      "must be in (0, 0.5) /rev");
  }
  if (!(autorotation_fraction > 0.0 && autorotation_fraction <= 1.0)) {
    return check.Fail("autorotation_fraction", autorotation_fraction, "must be in (0, 1]");
  }
  return true;
}

double StructuralMargins::Max() const {
  return std::max(
      {l1_lower, l1_upper, f1_lower, f1_upper, t1_lower, t1_upper, resonance, autorotation, side});
}

StructuralMargins ComputeStructuralMargins(const RetainedFrequencies& w, double ip, double ip0,
                                           double side_margin,
                                           const StructuralConstraintOptions& o) {
  StructuralMargins m;
  const double f1 = w[0], l1 = w[3], t1 = w[5];
  m.l1_lower = 1.0 - l1 / o.bounds.lag_lower;
  m.l1_upper = l1 / o.bounds.lag_upper - 1.0;
  m.f1_lower = 1.0 - f1 / o.bounds.flap_lower;
  m.f1_upper = f1 / o.bounds.flap_upper - 1.0;
  m.t1_lower = 1.0 - t1 / o.bounds.torsion_lower;
  m.t1_upper = t1 / o.bounds.torsion_upper - 1.0;
  m.resonance = -INFINITY;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double nearest = std::max(1.0, std::round(w[k]));
    const double g = 1.0 - std::abs(w[k] - nearest) / o.resonance_clearance_per_rev;
    if (g > m.resonance) {
      m.resonance = g;
      m.resonance_mode = static_cast<int>(k);
    }
  }
  m.autorotation = 1.0 - ip / (o.autorotation_fraction * ip0);
  m.side = side_margin;
  return m;
}

}  // namespace rotorstudy::problem
