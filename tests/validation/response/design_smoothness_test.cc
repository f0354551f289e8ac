// The standard-fidelity objective is a continuous function of the design: along a sweep of
// the non-structural mass at 68 % (configuration 2, Table 8.1 baseline thicknesses) J_V and the
// power stay within a few per cent of each other. Before the circulation was under-relaxed
// between wake updates (ForwardFlightOptions::wake_circulation_relaxation) the wake-trim outer
// iteration landed on different states for neighbouring designs: J_V jumped from 0.0085 to
// 0.0121 between mns_068 = 0.28 and 0.30 kg/m, and power from 156 to 132 kW.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "engine/problem/rotor/rotor_evaluator.h"

namespace rotorstudy::problem {
namespace {

// Largest relative spread (max − min) / min along the sweep.
constexpr double kJvSpread = 0.05;
constexpr double kPowerSpread = 0.03;

struct SweepPoint {
  double mns = 0.0;  // mns_068 [kg/m]
  EvaluationResult result;
};

// Configuration 2 (Table 8.1 thicknesses) at standard fidelity for each mns_068 [kg/m], at a
// condition of advance ratio mu and flight-path angle [deg] (> 0 descent).
std::vector<SweepPoint> SweepNonStructuralMass(const std::string& name, double mu,
                                               double descent_deg,
                                               const std::vector<double>& masses) {
  RotorEvaluator e(2, rotor::BaselineVariant::kTable8_1);
  Condition c;
  c.name = name;
  c.parameters = {{"advance_ratio", mu}, {"flight_path_angle_deg", descent_deg}};
  Fidelity standard;
  standard.level = "standard";
  std::vector<SweepPoint> out;
  for (double mns : masses) {
    std::vector<double> values = e.problem().configuration().Baseline().values();
    values[6] = mns;
    out.push_back({mns, e.Evaluate(DesignVector(values), c, standard)});
  }
  return out;
}

TEST(DesignSmoothness, JvAndPowerAreContinuousAlongADesignSweep) {
  std::vector<double> jv, power;
  for (const SweepPoint& p : SweepNonStructuralMass("bvi", 0.15, 6.5, {0.2, 0.28, 0.3, 0.4})) {
    ASSERT_TRUE(p.result.ok()) << p.mns << ": " << p.result.reason;
    jv.push_back(p.result.Output("j_v"));
    power.push_back(p.result.Output("j_p"));
    RecordProperty("j_v_at_" + std::to_string(p.mns), std::to_string(jv.back()));
  }
  const auto [jv_min, jv_max] = std::minmax_element(jv.begin(), jv.end());
  const auto [p_min, p_max] = std::minmax_element(power.begin(), power.end());
  EXPECT_LT((*jv_max - *jv_min) / *jv_min, kJvSpread);
  EXPECT_LT((*p_max - *p_min) / *p_min, kPowerSpread);
}

// At the dynamic-stall condition (µ = 0.35) the ONERA switches make the trim residual
// non-smooth; with 3 Jacobians per solve mns_068 = 0.1 kg/m failed to trim between two designs
// that trim. Now every design of the sweep trims and J_V moves by a few per cent.
TEST(DesignSmoothness, DynamicStallDesignsTrimAlongASweep) {
  std::vector<double> jv;
  for (const SweepPoint& p : SweepNonStructuralMass("ds", 0.35, 0.0, {0.0, 0.1, 0.2})) {
    ASSERT_TRUE(p.result.ok()) << p.mns << ": " << p.result.reason;
    jv.push_back(p.result.Output("j_v"));
  }
  EXPECT_GT(jv[1], jv[0]);  // J_V rises with the mass along this sweep
  EXPECT_LT(jv[1], jv[2]);
  EXPECT_LT((jv[2] - jv[0]) / jv[0], 2.0 * kJvSpread);
}

}  // namespace
}  // namespace rotorstudy::problem
