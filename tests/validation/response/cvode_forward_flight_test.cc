// CVODE as the reference integrator of the trimmed forward flight (issue "SUNDIALS does real
// work", items 2–3): the production fixed-step RK4 (integrator = 0, the default, at the fast
// level's 2.5° step) against CVODE Adams at rtol 1e-10 (integrator = 1, output at the same 2.5°
// grid), both through the whole evaluation — shooting, propulsive trim, hub loads — of both
// baselines at the BVI condition. The trims are 10⁴× tighter than production in both so that the
// difference is the integrator's. The reference is an independent, error-controlled integration
// of the same equations (seed Eqs. 6.21–6.50); the 4/rev hub loads and J_V must agree within
// tolerances that RK4 at twice the step (a wrong step, 16× the error of fourth order) breaks, which
// the test checks too, so that it can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "engine/problem/rotor/rotor_evaluator.h"

namespace rotorstudy::problem {
namespace {

// Of the largest of the six 4/rev loads, and of J_V. Measured (configurations 1 / 2): RK4 at
// 2.5° within 7.3e-5 / 1.0e-4 (loads) and 5.0e-5 / 7.8e-5 (J_V) of the reference; RK4 at 5° off by
// 1.05e-3 / 1.29e-3 and 7.0e-4 / 9.8e-4 (14× and 13×: fourth order).
constexpr double kLoadTolerance = 3e-4;
constexpr double kJvTolerance = 3e-4;

const char* const kLoads[] = {"f4x", "f4y", "f4z", "m4x", "m4y", "m4z"};

EvaluationResult Evaluate(int configuration, rotor::BaselineVariant variant,
                          std::map<std::string, double> settings) {
  RotorEvaluator e(configuration, variant);
  Condition condition;
  condition.name = "bvi";
  condition.parameters = {{"advance_ratio", 0.15}, {"flight_path_angle_deg", 6.5}};
  settings["trim_tolerance"] = 1e-8;
  settings["periodicity_tolerance"] = 1e-9;
  Fidelity f;
  f.level = "fast";
  f.settings = settings;
  return e.Evaluate(e.problem().configuration().Baseline(), condition, f);
}

// Largest load difference relative to the largest load, and the J_V difference relative to J_V.
std::pair<double, double> Difference(const EvaluationResult& a, const EvaluationResult& ref) {
  double largest = 0.0, loads = 0.0;
  for (const char* n : kLoads) largest = std::max(largest, std::abs(ref.Output(n)));
  for (const char* n : kLoads) loads = std::max(loads, std::abs(a.Output(n) - ref.Output(n)));
  return {loads / largest, std::abs(a.Output("j_v") - ref.Output("j_v")) / ref.Output("j_v")};
}

TEST(CvodeForwardFlight, Rk4AgreesWithATightCvodeOnTheHubLoadsAndTwiceItsStepDoesNot) {
  const std::pair<int, rotor::BaselineVariant> cases[] = {{1, rotor::BaselineVariant::kTable9_1},
                                                          {2, rotor::BaselineVariant::kTable8_1}};
  for (const auto& [configuration, variant] : cases) {
    SCOPED_TRACE("configuration " + std::to_string(configuration));
    const EvaluationResult production = Evaluate(configuration, variant, {});
    const EvaluationResult reference =
        Evaluate(configuration, variant,
                 {{"integrator", 1.0}, {"integrator_rtol", 1e-10}, {"integrator_atol", 1e-12}});
    const EvaluationResult coarse = Evaluate(configuration, variant, {{"azimuth_step_deg", 5.0}});
    ASSERT_TRUE(production.ok()) << production.reason;
    ASSERT_TRUE(reference.ok()) << reference.reason;
    ASSERT_TRUE(coarse.ok()) << coarse.reason;
    const auto [dl, dj] = Difference(production, reference);
    const auto [cl, cj] = Difference(coarse, reference);
    std::printf(
        "configuration %d: RK4 2.5 deg - CVODE: loads %.2e, J_V %.2e; RK4 5 deg: loads %.2e, J_V "
        "%.2e\n",
        configuration, dl, dj, cl, cj);
    EXPECT_LE(dl, kLoadTolerance);
    EXPECT_LE(dj, kJvTolerance);
    EXPECT_TRUE(cl > kLoadTolerance || cj > kJvTolerance) << cl << ", " << cj;
  }
}

}  // namespace
}  // namespace rotorstudy::problem
