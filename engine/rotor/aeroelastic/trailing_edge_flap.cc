// Trailing-edge flap layouts and their prescribed input; see trailing_edge_flap.h.
#include "engine/rotor/aeroelastic/trailing_edge_flap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

const char* ToString(FlapKind kind) { return kind == FlapKind::kServo ? "servo" : "plain"; }

double FlapHarmonics::Deflection(double psi) const {
  double d = 0.0;
  for (int n = kFirst; n <= kLast; ++n) {
    const int k = 2 * (n - kFirst);
    d += amplitude_rad[k] * std::cos(n * psi) + amplitude_rad[k + 1] * std::sin(n * psi);
  }
  return d;
}

double FlapHarmonics::Rate(double psi) const {
  double d = 0.0;
  for (int n = kFirst; n <= kLast; ++n) {
    const int k = 2 * (n - kFirst);
    d += n * (-amplitude_rad[k] * std::sin(n * psi) + amplitude_rad[k + 1] * std::cos(n * psi));
  }
  return d;
}

double FlapHarmonics::Accel(double psi) const {
  double d = 0.0;
  for (int n = kFirst; n <= kLast; ++n) {
    const int k = 2 * (n - kFirst);
    d -= n * n * (amplitude_rad[k] * std::cos(n * psi) + amplitude_rad[k + 1] * std::sin(n * psi));
  }
  return d;
}

bool FlapHarmonics::IsZero() const {
  return std::all_of(amplitude_rad.begin(), amplitude_rad.end(), [](double a) { return a == 0.0; });
}

bool TrailingEdgeFlap::IsValid(std::string* why) const {
  const OptionCheck check("TrailingEdgeFlap", why);
  const std::string who = fmt::format(" (flap '{}')", name);
  if (name.empty()) return check.Fail("name", name, "a flap needs a name");
  if (!(chord_fraction >= 0.0 && chord_fraction <= 0.5)) {
    return check.Fail("chord_fraction", chord_fraction, "must be in [0, 0.5]" + who);
  }
  if (!(span > 0.0 && span <= 1.0)) {
    return check.Fail("span", span, "must be in (0, 1] (fraction of R)" + who);
  }
  if (!(centre > 0.0 && centre < 1.0) || !std::isfinite(centre)) {
    return check.Fail("centre", centre, "must be in (0, 1) (r/R)" + who);
  }
  if (!(mass_kg_m >= 0.0) || !std::isfinite(mass_kg_m)) {
    return check.Fail("mass_kg_m", mass_kg_m, "must be finite and >= 0 kg/m" + who);
  }
  if (!(cg_fraction >= 0.0 && cg_fraction <= 1.0)) {
    return check.Fail("cg_fraction", cg_fraction, "must be in [0, 1]" + who);
  }
  for (std::size_t i = 0; i < input.amplitude_rad.size(); ++i) {
    const double a = input.amplitude_rad[i];
    if (!std::isfinite(a) || std::abs(a) > 0.5) {
      return check.Fail(fmt::format("input.amplitude_rad[{}]", i), a,
                        "must be finite and at most 0.5 rad in magnitude" + who);
    }
  }
  return true;
}

std::vector<TrailingEdgeFlap> DualServoFlaps(double m0) {
  TrailingEdgeFlap f;
  f.kind = FlapKind::kServo;
  f.chord_fraction = 0.25;
  f.span = 0.06;
  f.mass_kg_m = 0.0625 * m0;
  TrailingEdgeFlap inboard = f, outboard = f;
  inboard.name = "inboard";
  inboard.centre = 0.72;
  outboard.name = "outboard";
  outboard.centre = 0.92;
  return {inboard, outboard};
}

std::vector<TrailingEdgeFlap> SinglePlainFlap(double m0) {
  TrailingEdgeFlap f;
  f.name = "flap";
  f.kind = FlapKind::kPlain;
  f.chord_fraction = 0.20;
  f.span = 0.12;
  f.centre = 0.75;
  f.mass_kg_m = 0.0625 * m0;
  return {f};
}

std::string CheckFlapLayout(const std::vector<TrailingEdgeFlap>& flaps, double root_cutout) {
  std::string why;
  for (std::size_t i = 0; i < flaps.size(); ++i) {
    const TrailingEdgeFlap& f = flaps[i];
    if (!f.IsValid(&why)) return why;
    if (f.inner() < root_cutout - 1e-12 || f.outer() > 1.0 + 1e-12) {
      return OptionMessage("TrailingEdgeFlap.centre", OptionValue(f.centre),
                           fmt::format("flap '{}' spans r/R = [{}, {}], outside [{}, 1] (root "
                                       "cutout to tip)",
                                       f.name, f.inner(), f.outer(), root_cutout));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const TrailingEdgeFlap& g = flaps[j];
      if (g.name == f.name) {
        return OptionMessage("TrailingEdgeFlap.name", OptionValue(f.name),
                             "two flaps have this name");
      }
      if (f.inner() < g.outer() - 1e-12 && g.inner() < f.outer() - 1e-12) {
        return OptionMessage("TrailingEdgeFlap.centre", OptionValue(f.centre),
                             fmt::format("flaps '{}' and '{}' overlap", g.name, f.name));
      }
    }
  }
  return {};
}

}  // namespace rotorstudy::rotor
