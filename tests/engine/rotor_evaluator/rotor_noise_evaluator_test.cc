// The acoustics inside the rotor evaluator (issue 16 item 3): where the [noise] settings apply
// the result carries j_n, j_n_smooth, the loudest carpet point, the microphone's BVI level and
// NH06–NH17, and the detail the carpet map and the microphone record; where they do not, no noise
// outputs exist. Recording the acoustic sources must not perturb the solution, J_N must follow
// Eq. 7.2 over the stored carpet map (a consistency check of output and detail, not a
// validation: tests/validation/response/baseline_noise_test.cc and tests/engine/rotor_acoustics
// hold those), and every setting is part of the identity.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/core/errors.h"
#include "engine/problem/rotor/rotor_evaluator.h"
#include "engine/rotor/acoustics/bpf_harmonics.h"

namespace rotorstudy::problem {
namespace {

Condition Named(const char* name, double mu, double gamma_deg) {
  Condition c;
  c.name = name;
  c.parameters = {{"advance_ratio", mu}, {"flight_path_angle_deg", gamma_deg}};
  return c;
}
Condition Bvi() { return Named("bvi", 0.15, 6.5); }
Condition Ds() { return Named("ds", 0.35, 0.0); }

Fidelity Fast() {
  Fidelity f;
  f.level = "fast";
  return f;
}

const std::set<std::string>& NoiseNames() {
  static const std::set<std::string> names = {
      "j_n",  "j_n_smooth", "bvispl_max_db", "bvispl_max_x", "bvispl_max_y", "bvispl_mic_db",
      "nh06", "nh07",       "nh08",          "nh09",         "nh10",         "nh11",
      "nh12", "nh13",       "nh14",          "nh15",         "nh16",         "nh17"};
  return names;
}

int CountNoiseOutputs(const EvaluationResult& r) {
  int n = 0;
  for (const auto& [name, value] : r.outputs) n += NoiseNames().count(name) ? 1 : 0;
  return n;
}

double PressureFromThreshold(const RotorEvaluatorOptions& o) {
  return rotor::acoustics::PressureFromLevelDb(o.noise.options.threshold_db + 0.001);
}

EvaluationResult EvaluateBaseline(const RotorEvaluatorOptions& options, const Condition& c) {
  RotorEvaluator e(2, rotor::BaselineVariant::kTable8_1, options);
  return e.Evaluate(e.problem().configuration().Baseline(), c, Fast());
}

TEST(RotorNoiseEvaluator, BviResultCarriesNoiseAndRecordingDoesNotPerturbTheSolution) {
  const EvaluationResult with = EvaluateBaseline({}, Bvi());
  ASSERT_TRUE(with.ok()) << with.reason;
  EXPECT_EQ(CountNoiseOutputs(with), 18);
  RotorEvaluatorOptions off;
  off.noise.enabled = false;
  const EvaluationResult without = EvaluateBaseline(off, Bvi());
  ASSERT_TRUE(without.ok()) << without.reason;
  EXPECT_EQ(CountNoiseOutputs(without), 0);
  ASSERT_EQ(with.outputs.size(), without.outputs.size() + 18);
  for (std::size_t i = 0; i < without.outputs.size(); ++i) {
    EXPECT_EQ(with.outputs[i].first, without.outputs[i].first);
    EXPECT_EQ(with.outputs[i].second, without.outputs[i].second) << without.outputs[i].first;
  }
  const nlohmann::json detail = nlohmann::json::parse(with.detail_json);
  ASSERT_TRUE(detail.contains("noise"));
  EXPECT_FALSE(nlohmann::json::parse(without.detail_json).contains("noise"));
  EXPECT_EQ(detail["noise"]["path"], "compact");
  EXPECT_EQ(detail["noise"]["carpet"]["bvispl_db"].size(), 17u * 17u);
  EXPECT_EQ(detail["noise"]["microphone"]["loading_pa"].size(), 1024u);
  // The horizontal carpet is tilted by minus the trimmed shaft angle.
  EXPECT_NEAR(detail["noise"]["carpet"]["tilt_about_y_deg"].get<double>(),
              -with.Output("trim_alpha_deg"), 1e-9);
}

TEST(RotorNoiseEvaluator, JnFollowsEquation72OverTheStoredCarpetMap) {
  // fast has no wake, so its BVI band stays below 110 dB: put the threshold at the median level.
  const EvaluationResult first = EvaluateBaseline({}, Bvi());
  ASSERT_TRUE(first.ok()) << first.reason;
  std::vector<double> levels =
      nlohmann::json::parse(first.detail_json)["noise"]["carpet"]["bvispl_db"];
  std::nth_element(levels.begin(), levels.begin() + levels.size() / 2, levels.end());
  RotorEvaluatorOptions options;
  options.noise.options.threshold_db = levels[levels.size() / 2];
  const EvaluationResult r = EvaluateBaseline(options, Bvi());
  ASSERT_TRUE(r.ok()) << r.reason;
  levels = nlohmann::json::parse(r.detail_json)["noise"]["carpet"]["bvispl_db"]
               .get<std::vector<double>>();
  double j_n = 0.0, loudest = -1e9;
  int above = 0;
  for (double l : levels) {
    loudest = std::max(loudest, l);
    if (l >= options.noise.options.threshold_db) {
      j_n += rotor::acoustics::PressureFromLevelDb(l);
      ++above;
    }
  }
  EXPECT_GE(above, 144);
  EXPECT_LT(above, 160);
  // The stored map is rounded to 1 mdB (1.2e-4 relative in pressure); a point within that of
  // the threshold could fall on either side.
  EXPECT_NEAR(r.Output("j_n"), j_n, 2e-4 * j_n + PressureFromThreshold(options));
  EXPECT_NEAR(r.Output("bvispl_max_db"), loudest, 1e-3);
  EXPECT_GT(r.Output("j_n_smooth"), 0.0);
  for (int h = 6; h <= 17; ++h) {
    const double nh = r.Output(fmt::format("nh{:02d}", h));
    EXPECT_TRUE(std::isfinite(nh) && nh >= 0.0) << h;
  }
  // Above the loudest point nothing counts.
  options.noise.options.threshold_db = loudest + 1.0;
  EXPECT_EQ(EvaluateBaseline(options, Bvi()).Output("j_n"), 0.0);
}

TEST(RotorNoiseEvaluator, JnLimitAddsTheNoiseMargin) {
  const EvaluationResult plain = EvaluateBaseline({}, Bvi());
  ASSERT_TRUE(plain.ok()) << plain.reason;
  for (const auto& [name, value] : plain.outputs) EXPECT_NE(name, "margin_noise");
  RotorEvaluatorOptions limited;
  // The fast level's J_N is 0 at 110 dB; at its loudest level minus 6 dB it is positive.
  limited.noise.options.threshold_db = plain.Output("bvispl_max_db") - 6.0;
  limited.noise.j_n_limit_pa = 1e-3;
  const EvaluationResult r = EvaluateBaseline(limited, Bvi());
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_GT(r.Output("j_n"), 0.0);
  EXPECT_DOUBLE_EQ(r.Output("margin_noise"), r.Output("j_n") / 1e-3 - 1.0);
}

TEST(RotorNoiseEvaluator, OtherConditionsOnlyWhenAsked) {
  EXPECT_EQ(CountNoiseOutputs(EvaluateBaseline({}, Ds())), 0);
  RotorEvaluatorOptions both;
  both.noise.conditions = {"bvi", "ds"};
  EXPECT_EQ(CountNoiseOutputs(EvaluateBaseline(both, Ds())), 18);
}

TEST(RotorNoiseEvaluator, EverySettingIsInTheIdentity) {
  const std::string base = RotorEvaluator(2, rotor::BaselineVariant::kTable8_1).Identity();
  std::vector<RotorEvaluatorOptions> changed(6);
  changed[0].noise.enabled = false;
  changed[1].noise.options.threshold_db = 105.0;
  changed[2].noise.options.carpet.points_per_side = 9;
  changed[3].noise.options.microphone_radii.z() = -0.6;
  changed[4].noise.path = "panel";
  changed[5].noise.conditions = {"bvi", "ds"};
  std::set<std::string> identities = {base};
  for (const auto& o : changed) {
    identities.insert(RotorEvaluator(2, rotor::BaselineVariant::kTable8_1, o).Identity());
  }
  EXPECT_EQ(identities.size(), 7u);
}

TEST(RotorNoiseEvaluator, InvalidSettingsAreRefused) {
  RotorEvaluatorOptions o;
  o.noise.path = "ray-tracing";
  EXPECT_THROW(RotorEvaluator e(2, rotor::BaselineVariant::kTable8_1, o), InputError);
  o = {};
  o.noise.options.carpet.points_per_side = 1;
  EXPECT_THROW(RotorEvaluator e(2, rotor::BaselineVariant::kTable8_1, o), InputError);
}

}  // namespace
}  // namespace rotorstudy::problem
