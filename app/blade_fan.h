// The rotating natural frequencies of a rotor study's blade design over rotor speed (seed §6.5),
// for the fan plot of `report`.
#pragma once

#include <string>
#include <vector>

#include "engine/core/design_space.h"

namespace rotorstudy::app {

struct FanData {
  double nominal_rpm = 0.0;
  std::vector<double> rpm;              // 0 to 1.25 × nominal
  std::vector<std::string> modes;       // f1 f2 f3 l1 l2 t1 t2 a1
  std::vector<std::vector<double>> hz;  // [rpm index][mode]; NaN where not identified
  std::string message;                  // why there is none (empty when there is)
};

// The fan data of design x of the rotor study whose spec is `spec_text` (parsed as `name` in
// `spec_dir`). A design that cannot be analysed gives no rpm rows and the reason in `message`.
FanData ComputeFanData(const std::string& spec_text, const std::string& name,
                       const std::string& spec_dir, const DesignVector& x);

}  // namespace rotorstudy::app
