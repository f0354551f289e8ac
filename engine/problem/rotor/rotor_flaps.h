// The trailing-edge flaps of a rotor study (the spec's [flaps] section, docs/spec.md): a layout
// of the seed (Ch. X dual servo flaps, Ch. XI plain flap) with optional overrides, and the
// prescribed higher-harmonic input of each flap (seed Eq. 7.64) in degrees, as `eval --flap`
// and the spec's `input` give it. Turned into the blade model's flaps with the rotor's m0.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/rotor/aeroelastic/trailing_edge_flap.h"

namespace rotorstudy::problem {

struct RotorFlapSpec {
  struct Flap {
    std::string name;
    rotor::FlapKind kind = rotor::FlapKind::kPlain;
    double chord_fraction = 0.0;  // flap chord / blade chord
    double span = 0.0;            // / R
    double centre = 0.0;          // r/R
    double mass_fraction = 0.0;   // flap mass per span / m0
  };
  std::string layout;       // "dual-servo" | "plain"; empty: no flaps
  std::vector<Flap> flaps;  // in layout order
  // The control vector of engine/control (flap_input.h): 8 amplitudes [deg] per flap, stacked.
  Eigen::VectorXd input_deg;

  bool present() const { return !flaps.empty(); }
};

// Layout names and their seed values. Throws InputError for an unknown name.
const std::vector<std::string>& FlapLayoutNames();
RotorFlapSpec FlapLayout(const std::string& layout);

// Sets flap inputs from text in the form of `eval --flap`: "2c=1.5,3s=-0.5" sets every flap's
// input (harmonics not named are 0); "outboard:4c=1" sets one flap's, by name or 1-based index
// ("2:4c=1"); several parts separated by ';' apply in order. Throws InputError naming the bad
// part.
void ApplyFlapInput(const std::string& text, RotorFlapSpec* spec);

// The blade model's flaps (mass = mass_fraction · m0, input in radians).
std::vector<rotor::TrailingEdgeFlap> BladeFlaps(const RotorFlapSpec& spec,
                                                double reference_mass_kg_m);

// Exact text of layout and input for the evaluator identity ("" without flaps).
std::string FlapIdentity(const RotorFlapSpec& spec);

}  // namespace rotorstudy::problem
