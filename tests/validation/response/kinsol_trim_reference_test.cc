// KINSOL as the reference solver of the trim (issue "SUNDIALS does real work", items 1 and 3):
// the production trim (our Broyden iteration at the default tolerances, periodicity 1e-5 and trim
// 1e-4 of W and W·R) is checked against KINSOL's Newton iteration with line search
// (KIN_LINESEARCH, dense, Jacobian of revolutions at the production step) at tolerances 1000×
// tighter. The reference is an independent solve of the same equations (seed Eqs. 6.37–6.50 with
// periodicity, another algorithm and another linear solver) converged far below the production
// tolerance; the trim controls and the six 4/rev hub loads must agree within tolerances that a
// trim 30× looser than production (the loose trims of the wake updates) already breaks, which
// the test checks too, so that it can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "engine/problem/rotor/rotor_evaluator.h"

namespace rotorstudy::problem {
namespace {

// Agreement of production and reference: trim angles [deg] and the 4/rev loads relative to the
// largest of the six. Measured (fast level): production within 1.5–4.8e-4 deg and 0.4–2.0e-3 of
// the reference; the 30× looser trim off by 0.97e-3–2.7e-2 deg and 4.3–9.3e-3.
constexpr double kControlToleranceDeg = 0.002;
constexpr double kLoadTolerance = 0.004;

const char* const kControls[] = {"trim_alpha_deg", "trim_collective_deg", "trim_cyclic_cos_deg",
                                 "trim_cyclic_sin_deg", "trim_roll_deg"};
const char* const kLoads[] = {"f4x", "f4y", "f4z", "m4x", "m4y", "m4z"};

struct Case {
  std::string name;
  int configuration;
  rotor::BaselineVariant variant;
  double advance_ratio;
  double descent_deg;
};

EvaluationResult Evaluate(const Case& c, const std::map<std::string, double>& settings) {
  RotorEvaluator e(c.configuration, c.variant);
  Condition condition;
  condition.name = c.name;
  condition.parameters = {{"advance_ratio", c.advance_ratio},
                          {"flight_path_angle_deg", c.descent_deg}};
  Fidelity f;
  f.level = "fast";
  f.settings = settings;
  return e.Evaluate(e.problem().configuration().Baseline(), condition, f);
}

// Largest control difference [deg] and largest load difference (relative to the largest load).
std::pair<double, double> Difference(const EvaluationResult& a, const EvaluationResult& ref) {
  double controls = 0.0, loads = 0.0, largest = 0.0;
  for (const char* n : kControls)
    controls = std::max(controls, std::abs(a.Output(n) - ref.Output(n)));
  for (const char* n : kLoads) largest = std::max(largest, std::abs(ref.Output(n)));
  for (const char* n : kLoads) loads = std::max(loads, std::abs(a.Output(n) - ref.Output(n)));
  return {controls, loads / largest};
}

// Both baselines at the BVI (µ = 0.15, 6.5° descent) and dynamic-stall (µ = 0.35) conditions,
// at the fast level (Drees inflow: the trim alone, without the wake fixed point around it).
TEST(KinsolTrimReference, ProductionTrimAgreesWithATightKinsolTrim) {
  const std::vector<Case> cases = {
      {"bvi", 1, rotor::BaselineVariant::kTable9_1, 0.15, 6.5},
      {"ds", 1, rotor::BaselineVariant::kTable9_1, 0.35, 0.0},
      {"bvi", 2, rotor::BaselineVariant::kTable8_1, 0.15, 6.5},
      {"ds", 2, rotor::BaselineVariant::kTable8_1, 0.35, 0.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name + " configuration " + std::to_string(c.configuration));
    const EvaluationResult production = Evaluate(c, {});
    const EvaluationResult reference = Evaluate(
        c, {{"trim_solver", 1.0}, {"trim_tolerance", 1e-7}, {"periodicity_tolerance", 1e-8}});
    const EvaluationResult loose =
        Evaluate(c, {{"trim_tolerance", 3e-3}, {"periodicity_tolerance", 3e-4}});
    ASSERT_TRUE(production.ok()) << production.reason;
    ASSERT_TRUE(reference.ok()) << reference.reason;
    ASSERT_TRUE(loose.ok()) << loose.reason;
    EXPECT_LE(reference.Output("trim_residual"), 1e-7);
    EXPECT_LE(reference.Output("periodicity_residual"), 1e-8);
    const auto [dc, dl] = Difference(production, reference);
    const auto [lc, ll] = Difference(loose, reference);
    std::printf(
        "%s config %d: production - reference: controls %.2e deg, loads %.2e; loose trim: "
        "controls %.2e deg, loads %.2e (iterations %.0f / %.0f / %.0f)\n",
        c.name.c_str(), c.configuration, dc, dl, lc, ll, production.Output("trim_iterations"),
        reference.Output("trim_iterations"), loose.Output("trim_iterations"));
    EXPECT_LE(dc, kControlToleranceDeg);
    EXPECT_LE(dl, kLoadTolerance);
    // The tolerances are tight enough that a trim 30× looser breaks at least one of them.
    EXPECT_TRUE(lc > kControlToleranceDeg || ll > kLoadTolerance) << lc << " deg, " << ll;
  }
}

}  // namespace
}  // namespace rotorstudy::problem
