// The baselines' BVI noise at the seed's descent condition (issue 16 item 5), standard fidelity:
// - the loudest carpet point exceeds 110 dB (seed L10131–10138, Ch. X: "the highest noise levels
//   in the carpet plane corresponding to the baseline blade were greater than 110 dB", the reason
//   T_NL = 110 dB) for the Table 9.1 blade of Ch. X and the Table 8.1 blade;
// - the advancing side (y > 0), where the seed's Fig. 10.3 and the HART II baseline (van der
//   Wall et al., 2003) have their strongest BVI lobe, exceeds it (for the Table 8.1 blade it is
//   also the loudest point; for the Table 9.1 blade the retreating lobe is 0.5 dB louder);
// - the panel path (NACA 0012 surface, flat-plate chordwise loading) confirms the compact one used
//   at fast and standard: loudest level within 0.5 dB, J_N within 5 % (measured: 0.003 dB, 0.03 %).
//   This part is a consistency check of two representations through the same kernels (each
//   validated against exact fields in tests/engine/rotor_acoustics), not an outside reference.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/problem/evaluator_factory.h"
#include "engine/problem/spec/study_spec.h"

namespace rotorstudy::problem {
namespace {

constexpr double kSeedBoundDb = 110.0;
constexpr double kPanelLevelToleranceDb = 0.5;
constexpr double kPanelJnTolerance = 0.05;

// The loudest level on the advancing half of the carpet (y > 0) from the detail's map [dB].
double AdvancingSideMaxDb(const EvaluationResult& r) {
  const auto carpet = nlohmann::json::parse(r.detail_json)["noise"]["carpet"];
  const auto& x = carpet["x_over_radius"];
  const auto& y = carpet["y_over_radius"];
  const auto& level = carpet["bvispl_db"];
  double loudest = -1e9;
  for (std::size_t j = 0; j < y.size(); ++j) {
    if (y[j].get<double>() <= 0.0) continue;
    for (std::size_t i = 0; i < x.size(); ++i) {
      loudest = std::max(loudest, level[j * x.size() + i].get<double>());
    }
  }
  return loudest;
}

EvaluationResult EvaluateBaseline(int configuration, const std::string& variant,
                                  const std::string& noise) {
  const std::string text = fmt::format(
      "[study]\nname = \"noise\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = {}\n"
      "variant = \"{}\"\nconditions = [\"bvi\"]\nfidelity = \"standard\"\n[noise]\n{}",
      configuration, variant, noise);
  const ResolvedStudy study = ResolveStudy(ParseStudySpec(text, "noise", "."));
  Fidelity fidelity;
  fidelity.level = "standard";
  return study.evaluator->Evaluate(study.named_designs.at("baseline"), study.conditions.front(),
                                   fidelity);
}

TEST(BaselineNoise, Table91BladeExceedsTheSeedsBoundOnTheAdvancingSideAndPanelsAgree) {
  const EvaluationResult compact = EvaluateBaseline(3, "table9.1", "");
  ASSERT_TRUE(compact.ok()) << compact.reason;
  EXPECT_GT(compact.Output("bvispl_max_db"), kSeedBoundDb);
  EXPECT_GT(compact.Output("j_n"), 0.0);
  // Rotor model 5 (the converged wake–trim fixed point) moved the loudest point of this blade to
  // the retreating lobe downstream, (+1.0, −0.25) R; the advancing side's lobe is what the seed's
  // bound speaks of.
  const double advancing_db = AdvancingSideMaxDb(compact);
  std::printf("Table 9.1: loudest %.2f dB at (%.2f, %.2f) m, advancing side %.2f dB\n",
              compact.Output("bvispl_max_db"), compact.Output("bvispl_max_x"),
              compact.Output("bvispl_max_y"), advancing_db);
  EXPECT_GT(advancing_db, kSeedBoundDb);
  const EvaluationResult panel = EvaluateBaseline(3, "table9.1", "path = \"panel\"\n");
  ASSERT_TRUE(panel.ok()) << panel.reason;
  EXPECT_NEAR(panel.Output("bvispl_max_db"), compact.Output("bvispl_max_db"),
              kPanelLevelToleranceDb);
  EXPECT_NEAR(panel.Output("j_n"), compact.Output("j_n"),
              kPanelJnTolerance * compact.Output("j_n"));
  EXPECT_NEAR(panel.Output("bvispl_mic_db"), compact.Output("bvispl_mic_db"),
              kPanelLevelToleranceDb);
}

TEST(BaselineNoise, Table81BladeExceedsTheSeedsBoundOnTheAdvancingSide) {
  const EvaluationResult r = EvaluateBaseline(2, "table8.1", "");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_GT(r.Output("bvispl_max_db"), kSeedBoundDb);
  EXPECT_GT(r.Output("bvispl_max_y"), 0.0);
}

}  // namespace
}  // namespace rotorstudy::problem
