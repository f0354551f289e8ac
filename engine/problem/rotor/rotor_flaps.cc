// Trailing-edge flaps of a rotor study; see rotor_flaps.h.
#include "engine/problem/rotor/rotor_flaps.h"

#include <fmt/format.h>

#include <numbers>
#include <sstream>

#include "engine/control/flap_input.h"
#include "engine/core/design_space.h"
#include "engine/core/errors.h"

namespace rotorstudy::problem {

const std::vector<std::string>& FlapLayoutNames() {
  static const std::vector<std::string> kNames = {"dual-servo", "plain"};
  return kNames;
}

RotorFlapSpec FlapLayout(const std::string& layout) {
  RotorFlapSpec spec;
  spec.layout = layout;
  // m0 = 1 gives the mass fractions of the seed's layouts (trailing_edge_flap.h).
  std::vector<rotor::TrailingEdgeFlap> flaps;
  if (layout == "dual-servo") {
    flaps = rotor::DualServoFlaps(1.0);
  } else if (layout == "plain") {
    flaps = rotor::SinglePlainFlap(1.0);
  } else {
    throw InputError(fmt::format(
        "flap layout '{}' is not \"dual-servo\" (Ch. X: servo flaps 0.25 c_b, 0.06R at 0.72R "
        "and 0.92R) or \"plain\" (Ch. XI: plain flap 0.20 c_b, 0.12R at 0.75R)",
        layout));
  }
  for (const rotor::TrailingEdgeFlap& f : flaps) {
    spec.flaps.push_back({f.name, f.kind, f.chord_fraction, f.span, f.centre, f.mass_kg_m});
  }
  spec.input_deg = Eigen::VectorXd::Zero(control::kInputsPerFlap * spec.flaps.size());
  return spec;
}

void ApplyFlapInput(const std::string& text, RotorFlapSpec* spec) {
  if (!spec->present()) {
    throw InputError("a flap input needs flaps: add a [flaps] section to the spec");
  }
  const int n = static_cast<int>(spec->flaps.size());
  if (spec->input_deg.size() != control::kInputsPerFlap * n) {
    spec->input_deg = Eigen::VectorXd::Zero(control::kInputsPerFlap * n);
  }
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ';');) {
    const auto colon = part.find(':');
    int first = 0, last = n - 1;
    std::string values = part;
    if (colon != std::string::npos) {
      const std::string who = part.substr(0, colon);
      values = part.substr(colon + 1);
      int index = -1;
      for (int k = 0; k < n; ++k) {
        if (spec->flaps[k].name == who || std::to_string(k + 1) == who) index = k;
      }
      if (index < 0) {
        std::string names;
        for (const auto& f : spec->flaps) names += (names.empty() ? "" : ", ") + f.name;
        throw InputError(fmt::format("flap input '{}': no flap '{}' (flaps: {}; or 1..{})", part,
                                     who, names, n));
      }
      first = last = index;
    }
    const Eigen::VectorXd u = control::ParseFlapInput(values);
    for (int k = first; k <= last; ++k) {
      spec->input_deg.segment(k * control::kInputsPerFlap, control::kInputsPerFlap) = u;
    }
  }
}

std::vector<rotor::TrailingEdgeFlap> BladeFlaps(const RotorFlapSpec& spec, double m0) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::vector<rotor::TrailingEdgeFlap> out;
  for (std::size_t k = 0; k < spec.flaps.size(); ++k) {
    const RotorFlapSpec::Flap& f = spec.flaps[k];
    rotor::TrailingEdgeFlap b;
    b.name = f.name;
    b.kind = f.kind;
    b.chord_fraction = f.chord_fraction;
    b.span = f.span;
    b.centre = f.centre;
    b.mass_kg_m = f.mass_fraction * m0;
    for (int i = 0; i < control::kInputsPerFlap; ++i) {
      const Eigen::Index at = static_cast<Eigen::Index>(k) * control::kInputsPerFlap + i;
      b.input.amplitude_rad[i] = at < spec.input_deg.size() ? spec.input_deg[at] * kDeg : 0.0;
    }
    out.push_back(b);
  }
  return out;
}

std::string FlapIdentity(const RotorFlapSpec& spec) {
  if (!spec.present()) return {};
  std::string s = " flaps=" + spec.layout + "(";
  for (std::size_t k = 0; k < spec.flaps.size(); ++k) {
    const RotorFlapSpec::Flap& f = spec.flaps[k];
    s += fmt::format("{}{}:{}:{},{},{},{}:", k == 0 ? "" : ";", f.name, rotor::ToString(f.kind),
                     FormatExact(f.chord_fraction), FormatExact(f.span), FormatExact(f.centre),
                     FormatExact(f.mass_fraction));
    for (int i = 0; i < control::kInputsPerFlap; ++i) {
      const Eigen::Index at = static_cast<Eigen::Index>(k) * control::kInputsPerFlap + i;
      s += (i == 0 ? "" : ",") + FormatExact(at < spec.input_deg.size() ? spec.input_deg[at] : 0.0);
    }
  }
  return s + ")";
}

}  // namespace rotorstudy::problem
