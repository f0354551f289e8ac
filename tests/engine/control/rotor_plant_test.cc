// The rotor as the HHC plant (issue 17, item 2, first part): vibration control of the Table 9.1
// baseline with the dual servo flaps (16 inputs) at the BVI condition, fast level (quasi-steady
// aerodynamics, Drees inflow), through RunHhc with T identified by finite differences at 0.5°,
// Broyden updates, α_r = 0.5 and c_wu tuned to the 4° limit. Issue 17 asks, at the standard
// level, for j_v down by at least 50 % (seed: −76.1 %, Tables 10.3–10.6) with the peak within
// 4° + 5 %, and for the predicted change of the controlled vector to match the re-solved one
// within 20 %; this test checks both at the fast level (the standard level is not run here).
#include "engine/control/rotor_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/problem/rotor/design_configurations.h"
#include "engine/problem/rotor/rotor_fidelity.h"

namespace rotorstudy::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kM0 = 5.57;

double Jv(const Eigen::VectorXd& z) {
  // Eq. 7.1 with K_S = K_M = 1 on the cos/sin components.
  double f = 0.0, m = 0.0;
  for (int i = 0; i < 6; ++i) f += z[i] * z[i];
  for (int i = 6; i < 12; ++i) m += z[i] * z[i];
  return std::sqrt(f) + std::sqrt(m);
}

TEST(RotorHhcPlant, VibrationControlOfTheDualServoFlapsHalvesJv) {
  constexpr double kReduction = 0.5;       // issue 17: at least 50 %
  constexpr double kPeakBand = 0.05;       // 4° + 5 %
  constexpr double kPredictionTol = 0.20;  // issue 17: predicted vs re-solved change
  const problem::DesignConfiguration config(1, rotor::BaselineVariant::kTable9_1);
  auto sections = std::make_shared<const rotor::BladeSectionModel>(config.rotor().section_layout);
  const rotor::BladeAnalysis blade = rotor::AnalyzeBlade(config.Blade(config.Baseline(), sections));
  const problem::RotorFidelity fid = problem::ResolveRotorFidelity(Fidelity{"fast", {}});
  rotor::AeroelasticOptions o = fid.model;
  o.flaps = rotor::DualServoFlaps(kM0);
  rotor::BladeAeroelasticModel model(blade, config.rotor().chord_m, o);
  RotorPlantSetup setup;
  setup.num_blades = config.rotor().num_blades;
  setup.reference_mass_kg_m = kM0;
  setup.flight = {0.15, 6.5 * kDeg};
  setup.options = fid.flight;
  RotorVibrationPlant plant(model, setup);
  HhcSettings settings;  // 8 updates, α_r = 0.5, 0.5° identification, 4° limit
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(16);
  const HhcResult r = RunHhc(plant.AsPlant(), u0, VibrationWeights(), settings);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.plant_calls, 1 + 16 + settings.updates);
  const HhcUpdate& first = r.history.front();
  const HhcUpdate& last = r.history.back();
  const double jv0 = Jv(first.z), jv = Jv(last.z);
  RecordProperty("jv0", std::to_string(jv0));
  RecordProperty("jv", std::to_string(jv));
  RecordProperty("peak_deg", std::to_string(last.peak_deg));
  EXPECT_LT(jv, (1.0 - kReduction) * jv0) << "j_v " << jv0 << " -> " << jv;
  EXPECT_LE(last.peak_deg, 4.0 * (1.0 + kPeakBand));
  // The first update's predicted change of z against the re-solved one.
  const HhcUpdate& one = r.history[1];
  const Eigen::VectorXd predicted = one.predicted - first.z, actual = one.z - first.z;
  RecordProperty("prediction_error", std::to_string((predicted - actual).norm() / actual.norm()));
  EXPECT_LT((predicted - actual).norm(), kPredictionTol * actual.norm());
}

}  // namespace
}  // namespace rotorstudy::control
