// The rotor evaluator (problem.kind = "rotor"): the baseline at the BVI condition, fast fidelity,
// gives every declared output in order with the trim at C_W; a design violating a cheap
// constraint is recorded without a forward-flight simulation; an unconverged trim and a
// cancellation are failed outcomes with their reasons; the identity names the settings.
#include "engine/problem/rotor/rotor_evaluator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "engine/core/errors.h"
#include "tests/engine/rotor_evaluator/rotor_test_conditions.h"

namespace rotorstudy::problem {
namespace {

TEST(RotorEvaluator, BaselineAtBviGivesEveryOutputInDeclaredOrder) {
  RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  const EvaluationResult r = e.Evaluate(e.problem().configuration().Baseline(), Bvi(), Fast());
  ASSERT_TRUE(r.ok()) << r.reason;
  const std::vector<OutputSpec> specs = e.Outputs();
  ASSERT_EQ(r.outputs.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(r.outputs[i].first, specs[i].name);
    EXPECT_TRUE(std::isfinite(r.outputs[i].second)) << specs[i].name;
  }
  EXPECT_EQ(r.Output("forward_flight_evaluated"), 1.0);
  EXPECT_GT(r.Output("j_v"), 0.0);
  EXPECT_NEAR(r.Output("j_v"),
              std::hypot(r.Output("f4x"), r.Output("f4y"), r.Output("f4z")) +
                  std::hypot(r.Output("m4x"), r.Output("m4y"), r.Output("m4z")),
              1e-12);
  EXPECT_NEAR(r.Output("f4z"), std::hypot(r.Output("f4z_cos"), r.Output("f4z_sin")), 1e-12);
  EXPECT_GT(r.Output("j_p"), 0.0);
  EXPECT_LT(r.Output("stability_margin"), 0.0);
  EXPECT_LT(r.Output("trim_residual"), 1e-4);
  EXPECT_LT(r.Output("periodicity_residual"), 1e-5);
  // µ = 0.15 at C_T/σ = 0.07: the blade angles stay far below αcr, nothing stalls.
  EXPECT_EQ(r.Output("stall_fraction"), 0.0);
  // Vertical trim: C_T = C_W cos αR cos φR + ½µ²Cdf sin(αR − θFP) (Eq. 6.38d).
  const double a = r.Output("trim_alpha_deg") * std::numbers::pi / 180.0;
  const double phi = r.Output("trim_roll_deg") * std::numbers::pi / 180.0;
  const double ct = 0.005 * std::cos(a) * std::cos(phi) +
                    0.5 * 0.15 * 0.15 * 0.01 * std::sin(a - 6.5 * std::numbers::pi / 180.0);
  EXPECT_NEAR(r.Output("ct"), ct, 1e-4 * 0.005);
  // The detail JSON holds the histories the plots need.
  const nlohmann::json j = nlohmann::json::parse(r.detail_json);
  EXPECT_EQ(j["forward_flight"]["status"], "converged");
  EXPECT_EQ(j["histories"]["psi_deg"].size(), 144u);  // fast: 2.5° steps
  EXPECT_EQ(j["histories"]["hub_fz_n"].size(), 144u);
  EXPECT_EQ(j["disk"]["psi_deg"].size(), 72u);  // every 5°
  EXPECT_EQ(j["disk"]["alpha_deg"][0].size(), j["disk"]["r_over_radius"].size());
  EXPECT_EQ(j["disk"]["separated"].size(), 72u);
  EXPECT_EQ(j["disk"]["separated"][0].size(), j["disk"]["r_over_radius"].size());
  EXPECT_EQ(j["stress"]["node_s"].size(), 7u);
}

TEST(RotorEvaluator, CheapConstraintViolationSkipsTheForwardFlight) {
  RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  // Thickest walls: the lag frequency leaves its band (ωL1 > 0.80/rev).
  std::vector<double> v = e.problem().configuration().Baseline().values();
  for (int i = 0; i < 5; ++i) v[i] = 8e-3;
  for (int i = 5; i < 15; ++i) v[i] = 12e-3;
  const DesignVector x = e.Space().MakeVector(v);
  const EvaluationResult r = e.Evaluate(x, Bvi(), Fast());
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_GT(r.Output("margin_structural"), 0.0) << "the test design must be infeasible";
  EXPECT_EQ(r.Output("forward_flight_evaluated"), 0.0);
  EXPECT_TRUE(std::isnan(r.Output("j_v")));
  EXPECT_TRUE(std::isfinite(r.Output("stability_margin")));
  const nlohmann::json j = nlohmann::json::parse(r.detail_json);
  EXPECT_EQ(j["forward_flight"]["status"], "skipped");
  EXPECT_NE(j["forward_flight"]["reason"].get<std::string>().find("margin_"), std::string::npos);
}

TEST(RotorEvaluator, UnconvergedTrimIsAFailureWithItsResiduals) {
  RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  Fidelity f = Fast();
  f.settings["max_iterations"] = 1;
  const EvaluationResult r = e.Evaluate(e.problem().configuration().Baseline(), Bvi(), f);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("trim not converged"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("vertical"), std::string::npos) << r.reason;
  const nlohmann::json j = nlohmann::json::parse(r.detail_json);
  EXPECT_EQ(j["forward_flight"]["status"], "max_iterations");
  EXPECT_TRUE(j["forward_flight"]["trim_residuals"].contains("pitch"));
}

TEST(RotorEvaluator, CancelFlagStopsTheEvaluation) {
  RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  std::atomic<bool> cancel{true};
  e.SetCancelFlag(&cancel);
  const EvaluationResult r = e.Evaluate(e.problem().configuration().Baseline(), Bvi(), Fast());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reason, "cancelled");
}

// The cheap constraints EGO screens with are exactly the stored outputs, at every fidelity.
TEST(RotorEvaluator, CheapConstraintValuesEqualTheEvaluatedOutputs) {
  RotorEvaluator e(1, rotor::BaselineVariant::kTable9_1);
  const DesignVector x = e.problem().configuration().Baseline();
  const std::vector<std::string> names = e.CheapConstraintNames();
  ASSERT_EQ(names.back(), "stability_margin");
  const std::vector<double> values = e.CheapConstraintValues(x);
  const EvaluationResult r = e.Evaluate(x, Bvi(), Fast());
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(values.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(values[i], r.Output(names[i])) << names[i];
  }
  EXPECT_EQ(e.DesignTolerances().size(), e.Space().dimension());
}

// A subset of the cheap constraints, in the order asked, equals the full computation; without
// stability_margin the (slow) stability analysis is not needed.
TEST(RotorEvaluator, CheapConstraintSubsetsMatchTheFullSet) {
  RotorEvaluator e(2, rotor::BaselineVariant::kTable8_1);
  const DesignVector x = e.problem().configuration().Baseline();
  const std::vector<std::string> names = e.CheapConstraintNames();
  const std::vector<double> all = e.CheapConstraintValues(x);
  ASSERT_EQ(e.SlowCheapConstraintNames(), std::vector<std::string>{"stability_margin"});
  const std::vector<std::string> some = {"stability_margin", names.front(), names[1]};
  const std::vector<double> values = e.CheapConstraintValuesOf(x, some);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0], all.back());
  EXPECT_EQ(values[1], all[0]);
  EXPECT_EQ(values[2], all[1]);
  const std::vector<std::string> quick(names.begin(), names.end() - 1);
  const std::vector<double> quick_values = e.CheapConstraintValuesOf(x, quick);
  EXPECT_EQ(quick_values, std::vector<double>(all.begin(), all.end() - 1));
  EXPECT_TRUE(e.CheapConstraintValuesOf(x, {}).empty());
  EXPECT_THROW(e.CheapConstraintValuesOf(x, {"j_v"}), InputError);
}

TEST(RotorEvaluator, IdentityNamesTheModelAndItsSettings) {
  const RotorEvaluator a(2, rotor::BaselineVariant::kTable8_1);
  RotorEvaluatorOptions o;
  o.aircraft.weight_coefficient = 0.006;
  const RotorEvaluator b(2, rotor::BaselineVariant::kTable8_1, o);
  EXPECT_NE(a.Identity(), b.Identity());
  for (const char* part : {"rotor/5", "rotor-structure/", "configuration=2", "fast(", "standard(",
                           "dual=0.1/0.5", "high(", "cw=0.005"}) {
    EXPECT_NE(a.Identity().find(part), std::string::npos) << part << "\n" << a.Identity();
  }
  EXPECT_THROW(ResolveRotorFidelity(Fidelity{"medium", {}}), InputError);
  EXPECT_THROW(ResolveRotorFidelity(Fidelity{"fast", {{"bogus", 1.0}}}), InputError);
  EXPECT_EQ(ResolveRotorFidelity(Fidelity{"default", {}}).level, "standard");
}

// The trim solver (issue 12) is a setting of the fidelity: the KINSOL path resolves to another
// canonical fidelity, and the default (Broyden) leaves the canonical text — and so the identity of
// every existing spec — as it was.
TEST(RotorEvaluator, TrimSolverIsPartOfTheFidelityOnlyAwayFromItsDefault) {
  const std::string plain = ResolveRotorFidelity(Fidelity{"standard", {}}).Canonical();
  EXPECT_EQ(ResolveRotorFidelity(Fidelity{"standard", {{"trim_solver", 0.0}}}).Canonical(), plain);
  EXPECT_EQ(plain.find("trim="), std::string::npos) << plain;
  const RotorFidelity kinsol = ResolveRotorFidelity(Fidelity{"standard", {{"trim_solver", 1.0}}});
  EXPECT_EQ(kinsol.flight.trim_solver, rotor::TrimSolverMethod::kKinsolNewton);
  EXPECT_NE(kinsol.Canonical().find(",trim=kinsol_newton"), std::string::npos)
      << kinsol.Canonical();
}

// The near wake's step count (an experiment of docs/physics.md §4.4) names itself only away from
// the levels' 4, and a count longer than the wake is an input error; the free near-wake tip
// names itself only when on.
TEST(RotorEvaluator, NearWakeStepsArePartOfTheFidelityOnlyAwayFromTheLevels) {
  const std::string plain = ResolveRotorFidelity(Fidelity{"standard", {}}).Canonical();
  EXPECT_EQ(ResolveRotorFidelity(Fidelity{"standard", {{"wake_near_steps", 4.0}}}).Canonical(),
            plain);
  EXPECT_EQ(plain.find(",nw="), std::string::npos) << plain;
  const RotorFidelity two = ResolveRotorFidelity(Fidelity{"standard", {{"wake_near_steps", 2.0}}});
  EXPECT_EQ(two.flight.wake.near_wake_steps, 2);
  EXPECT_NE(two.Canonical().find(",nw=2"), std::string::npos) << two.Canonical();
  EXPECT_THROW(ResolveRotorFidelity(Fidelity{"standard", {{"wake_near_steps", 500.0}}}),
               InputError);
  // The free near-wake tip (docs/physics.md §2.9) likewise.
  EXPECT_EQ(ResolveRotorFidelity(Fidelity{"standard", {{"wake_free_near_tip", 0.0}}}).Canonical(),
            plain);
  const RotorFidelity tip =
      ResolveRotorFidelity(Fidelity{"standard", {{"wake_free_near_tip", 1.0}}});
  EXPECT_TRUE(tip.flight.wake.free_near_wake_tip);
  EXPECT_NE(tip.Canonical().find(",nwtip=1"), std::string::npos) << tip.Canonical();
}

// The time integrator (issue 12) likewise: CVODE and its tolerances name themselves, RK4 (the
// default) leaves the canonical text as it was whatever the CVODE tolerances say, and an unknown
// method is an input error.
TEST(RotorEvaluator, TimeIntegratorIsPartOfTheFidelityOnlyAwayFromItsDefault) {
  const std::string plain = ResolveRotorFidelity(Fidelity{"high", {}}).Canonical();
  EXPECT_EQ(ResolveRotorFidelity(Fidelity{"high", {{"integrator", 0.0}, {"integrator_rtol", 1e-3}}})
                .Canonical(),
            plain);
  EXPECT_EQ(plain.find("integrator="), std::string::npos) << plain;
  const RotorFidelity cvode = ResolveRotorFidelity(Fidelity{
      "high", {{"integrator", 1.0}, {"integrator_rtol", 1e-7}, {"integrator_atol", 1e-9}}});
  EXPECT_EQ(cvode.flight.integration.method, rotor::TimeIntegratorMethod::kCvodeAdams);
  EXPECT_NE(cvode.Canonical().find(",integrator=cvode_adams/"), std::string::npos)
      << cvode.Canonical();
  const RotorFidelity bdf = ResolveRotorFidelity(Fidelity{"high", {{"integrator", 2.0}}});
  EXPECT_NE(bdf.Canonical(), cvode.Canonical());
  EXPECT_THROW(ResolveRotorFidelity(Fidelity{"high", {{"integrator", 3.0}}}), InputError);
  EXPECT_THROW(
      ResolveRotorFidelity(Fidelity{"high", {{"integrator", 1.0}, {"integrator_rtol", 0.0}}}),
      InputError);
}

}  // namespace
}  // namespace rotorstudy::problem
