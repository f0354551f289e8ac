// The [noise] section of a rotor study (issue 16): whether and where the acoustics run, and with
// which carpet, microphone, threshold and source path. Part of the evaluator identity.
#pragma once

#include <string>
#include <vector>

#include "engine/rotor/acoustics/rotor_noise.h"

namespace rotorstudy::problem {

struct RotorNoiseSettings {
  bool enabled = true;
  // Conditions whose evaluations compute noise (the seed's noise studies are at the BVI descent).
  std::vector<std::string> conditions = {"bvi"};
  // "auto": panels at fidelity high, compact sources below it; or "compact" / "panel" everywhere.
  std::string path = "auto";
  // Carpet plane horizontal in the air (tilted by minus the trimmed shaft angle in the hub frame)
  // rather than normal to the shaft.
  bool carpet_horizontal = true;
  double thickness_ratio = 0.12;  // t/c of the NACA 00xx section (PHYSICS.md §3 row 6)
  // > 0: the output margin_noise = j_n / j_n_limit_pa − 1, a constraint (≤ 0 feasible) [Pa].
  double j_n_limit_pa = 0.0;
  // Threshold, smooth width, carpet grid, microphone, panels per side, observer samples.
  rotor::acoustics::RotorNoiseOptions options;

  bool AppliesTo(const std::string& condition) const;
  rotor::acoustics::AcousticPath PathAt(const std::string& fidelity_level) const;
  bool IsValid(std::string* why) const;
  std::string Canonical() const;  // every setting, for the evaluator identity
};

}  // namespace rotorstudy::problem
