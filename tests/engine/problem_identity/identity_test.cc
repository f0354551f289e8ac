// Evaluator identities (issue 10, item 1): every study setting that changes what an evaluator
// returns for a design changes its identity, so the result cache never hands one problem's
// result to another; settings that change nothing the evaluator returns leave it alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "engine/core/errors.h"
#include "engine/problem/evaluator_factory.h"
#include "engine/problem/spec/study_spec.h"

namespace rotorstudy::problem {
namespace {

std::string IdentityOf(const std::string& toml) {
  const StudySpec spec = ParseStudySpec(toml, "identity_test", "/");
  return ResolveStudy(spec).evaluator->Identity();
}

const char* kRotorHead =
    "[study]\nname = \"r\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 2\n";

TEST(EvaluatorIdentity, EveryRotorSettingThatChangesAnOutputChangesTheIdentity) {
  const std::vector<std::string> variants = {
      "",
      "variant = \"table9.1\"\n",
      "[constraints]\nomega_l1 = [0.55, 0.80]\n",
      "[constraints]\nomega_l1 = [0.60, 0.85]\n",
      "[constraints]\nomega_f1 = [1.04, 1.20]\n",
      "[constraints]\nomega_f1 = [1.05, 1.25]\n",
      "[constraints]\nomega_t1 = [2.40, 6.50]\n",
      "[constraints]\nomega_t1 = [2.50, 6.00]\n",
      "[constraints]\nip_ratio_min = 0.85\n",
      "[constraints]\nresonance_clearance = 0.04\n",
      "[constraints]\npreset = \"chapter10\"\n",
      "[noise]\nenabled = false\n",
      "[noise]\nconditions = [\"bvi\", \"ds\"]\n",
      "[noise]\npath = \"panel\"\n",
      "[noise]\nthreshold_db = 105\n",
      "[noise]\nsmooth_width_db = 2\n",
      "[noise]\ncarpet_depth = 1.0\n",
      "[noise]\ncarpet_half_width = 1.5\n",
      "[noise]\ncarpet_points = 9\n",
      "[noise]\ncarpet_horizontal = false\n",
      "[noise]\nmicrophone = [0.3, -0.25, -0.55]\n",
      "[noise]\npanels_per_side = 8\n",
      "[noise]\nsamples_per_revolution = 2048\n",
      "[noise]\nthickness_ratio = 0.09\n",
      "[noise]\nj_n_limit = 50\n",
  };
  std::set<std::string> identities;
  for (const auto& v : variants) {
    const std::string identity = IdentityOf(kRotorHead + v);
    EXPECT_TRUE(identities.insert(identity).second) << "same identity for:\n" << v;
  }
  // A different configuration is a different design space, and a different identity.
  const std::string config1 =
      "[study]\nname = \"r\"\nseed = 1\n[problem]\nkind = \"rotor\"\nconfiguration = 1\n";
  EXPECT_TRUE(identities.insert(IdentityOf(config1)).second);
}

TEST(EvaluatorIdentity, NoiseSectionDefaultsAreTheDefaultIdentityAndBadKeysAreRefused) {
  const std::string base = IdentityOf(kRotorHead);
  EXPECT_EQ(IdentityOf(std::string(kRotorHead) +
                       "[noise]\nenabled = true\nconditions = [\"bvi\"]\nthreshold_db = 110\n"),
            base);
  EXPECT_THROW(IdentityOf(std::string(kRotorHead) + "[noise]\nthreshold = 100\n"), SpecError);
  EXPECT_THROW(IdentityOf(std::string(kRotorHead) + "[noise]\npath = \"rays\"\n"), SpecError);
  EXPECT_THROW(IdentityOf(std::string(kRotorHead) + "[noise]\nmicrophone = [0.3, 0.25]\n"),
               SpecError);
  EXPECT_THROW(IdentityOf("[study]\nname = \"b\"\nseed = 1\n[problem]\nkind = \"benchmark\"\n"
                          "function = \"branin\"\n[noise]\nenabled = true\n"),
               SpecError);
}

TEST(EvaluatorIdentity, TheNoiseMarginIsADefaultConstraintOnlyWithAJnLimit) {
  auto constraints = [](const std::string& toml) {
    return ResolveStudy(ParseStudySpec(toml, "identity_test", "/")).constraints;
  };
  auto has = [](const std::vector<std::string>& v) {
    return std::find(v.begin(), v.end(), "margin_noise") != v.end();
  };
  EXPECT_FALSE(has(constraints(kRotorHead)));
  EXPECT_TRUE(has(constraints(std::string(kRotorHead) + "[noise]\nj_n_limit = 50\n")));
  EXPECT_THROW(constraints(std::string(kRotorHead) + "[noise]\nj_n_limit = 0\n"), SpecError);
}

TEST(EvaluatorIdentity, StudyRolesAndTheSeedDoNotChangeTheRotorIdentity) {
  // Which outputs are objectives or constraints is the study's (feasibility is computed in its
  // views): the evaluator's results are the same, and may be shared.
  const std::string base = IdentityOf(kRotorHead);
  EXPECT_EQ(IdentityOf(std::string(kRotorHead) + "[constraints]\nstress = true\n"), base);
  std::string other_seed = kRotorHead;
  other_seed.replace(other_seed.find("seed = 1"), 8, "seed = 9");
  EXPECT_EQ(IdentityOf(other_seed), base);
}

TEST(EvaluatorIdentity, BenchmarkIdentityNamesTheFunctionAndItsDimension) {
  auto bench = [](const std::string& extra) {
    return IdentityOf("[study]\nname = \"b\"\nseed = 1\n[problem]\nkind = \"benchmark\"\n" + extra);
  };
  const std::set<std::string> identities = {
      bench("function = \"rosenbrock\"\ndimension = 2\n"),
      bench("function = \"rosenbrock\"\ndimension = 3\n"),
      bench("function = \"zdt1\"\ndimension = 3\n"),
      bench("function = \"zdt1\"\ndimension = 4\n"),
      bench("function = \"branin\"\n"),
  };
  EXPECT_EQ(identities.size(), 5u);
}

}  // namespace
}  // namespace rotorstudy::problem
