// The baselines' BVI noise at the seed's descent condition (issue 16 item 5), standard fidelity:
// - the loudest carpet point exceeds 110 dB (seed L10131–10138, Ch. X: "the highest noise levels
//   in the carpet plane corresponding to the baseline blade were greater than 110 dB", the reason
//   T_NL = 110 dB) for the Table 9.1 blade of Ch. X and the Table 8.1 blade;
// - it lies on the advancing side (y > 0), where the seed's Fig. 10.3 and the HART II baseline
//   (van der Wall et al., 2003) have their strongest BVI lobe;
// - the panel path (NACA 0012 surface, flat-plate chordwise loading) confirms the compact one used
//   at fast and standard: loudest level within 0.5 dB, J_N within 5 % (measured: 0.003 dB, 0.03 %).
//   This part is a consistency check of two representations through the same kernels (each
//   validated against exact fields in tests/engine/rotor_acoustics), not an outside reference.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/problem/evaluator_factory.h"
#include "engine/problem/spec/study_spec.h"

namespace rotorstudy::problem {
namespace {

constexpr double kSeedBoundDb = 110.0;
constexpr double kPanelLevelToleranceDb = 0.5;
constexpr double kPanelJnTolerance = 0.05;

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
  EXPECT_GT(compact.Output("bvispl_max_y"), 0.0);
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
