// Analytic benchmarks: known optima at the published minimizers, independent reference values,
// no value below the optimum, Ishigami's analytic variance and Sobol indices against Monte Carlo,
// ZDT Pareto fronts, and the evaluator / registry contract.
#include "engine/problem/benchmarks/benchmarks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "engine/core/errors.h"
#include "engine/core/seed.h"
#include "engine/problem/benchmarks/functions.h"

namespace rotorstudy::problem {
namespace {

constexpr double kPi = std::numbers::pi;
// Published minimizers are rounded to about 6 digits, so the optimum value is matched to 1e-5
// relative there.
constexpr double kPublishedMinimizerRelTol = 1e-5;
// Reference values below were computed independently (Python, double precision) from the same
// published formulas; they agree to rounding.
constexpr double kReferenceRelTol = 1e-13;
// Exact minimizers (Branin's (+-pi, .), Goldstein-Price, Rosenbrock, Ishigami) match to rounding.
constexpr double kExactAbsTol = 1e-12;

double EvaluateF(Evaluator& e, const std::vector<double>& x, const char* output = "f") {
  const EvaluationResult r = e.Evaluate(e.Space().MakeVector(x), Condition{}, Fidelity{});
  EXPECT_TRUE(r.ok()) << r.reason;
  return r.Output(output);
}

TEST(Benchmarks, EveryFunctionEqualsItsOptimumAtEachKnownMinimizer) {
  for (const std::string& name : BenchmarkNames()) {
    const BenchmarkInfo& info = FindBenchmarkInfo(name);
    if (info.objectives != 1) continue;
    auto evaluator = MakeBenchmarkEvaluator(name);
    ASSERT_FALSE(info.optima.empty()) << name;
    for (const auto& x : info.optima) {
      const double f = EvaluateF(*evaluator, x);
      EXPECT_NEAR(f, info.optimum_value,
                  kPublishedMinimizerRelTol * std::max(1.0, std::abs(info.optimum_value)))
          << name;
    }
  }
}

TEST(Benchmarks, HartmannMinimaMatchThePublishedValues) {
  // Surjanovic & Bingham's library quotes f* = -3.86278214782076 at (0.114614, 0.555649,
  // 0.852547) for Hartmann3 and f* = -3.32236801141551 for Hartmann6. The recorded Hartmann3
  // minimum is the one the standard constants attain (6e-7 relative above the quoted one).
  constexpr double kQuotedHartmann3 = -3.86278214782076;
  const double quoted_point = Hartmann3(std::vector<double>{0.114614, 0.555649, 0.852547});
  EXPECT_NEAR(quoted_point, kQuotedHartmann3, kPublishedMinimizerRelTol * 3.9);
  EXPECT_NEAR(FindBenchmarkInfo("hartmann3").optimum_value, kQuotedHartmann3, 1e-6 * 3.9);
  // Attained: the recorded minimizer is at least as good as the published one, and no better
  // point lies nearby (a coarse local scan).
  const double recorded = Hartmann3(FindBenchmarkInfo("hartmann3").optima[0]);
  EXPECT_LE(recorded, quoted_point);
  constexpr double kStep = 1e-3;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int k = -2; k <= 2; ++k) {
        const std::vector<double> x = {0.114589 + i * kStep, 0.555649 + j * kStep,
                                       0.852547 + k * kStep};
        EXPECT_GE(Hartmann3(x), FindBenchmarkInfo("hartmann3").optimum_value - 1e-12);
      }
    }
  }
  EXPECT_NEAR(Hartmann6(FindBenchmarkInfo("hartmann6").optima[0]), -3.32236801141551, 1e-10);
}

TEST(Benchmarks, OptimaOfFunctionsWithExactMinimizersMatchToRounding) {
  EXPECT_NEAR(Branin(-kPi, 12.275), 5.0 / (4.0 * kPi), kExactAbsTol);
  EXPECT_NEAR(Branin(kPi, 2.275), 0.397887357729739, kExactAbsTol);
  EXPECT_NEAR(Branin(3.0 * kPi, 2.475), 0.397887357729739, kExactAbsTol);
  EXPECT_EQ(GoldsteinPrice(0.0, -1.0), 3.0);
  const std::vector<double> ones(7, 1.0);
  EXPECT_EQ(Rosenbrock(ones), 0.0);
  const std::vector<double> ishigami_min = {-kPi / 2.0, 0.0, kPi};
  EXPECT_NEAR(Ishigami(ishigami_min), -(1.0 + 0.1 * std::pow(kPi, 4)), kExactAbsTol);
  // Rosenbrock at any dimension: minimum 0 at ones.
  auto rosenbrock = MakeBenchmarkEvaluator("rosenbrock", 6);
  const auto minimizers = KnownMinimizers("rosenbrock", 6);
  ASSERT_EQ(minimizers.size(), 1u);
  EXPECT_EQ(EvaluateF(*rosenbrock, minimizers[0]), 0.0);
}

TEST(Benchmarks, MatchIndependentReferenceValues) {
  auto near = [](double value, double reference) {
    EXPECT_NEAR(value, reference, kReferenceRelTol * std::abs(reference));
  };
  // Branin(0, 0) = 36 + 10 (1 - 1 / (8 pi)) + 10 = 56 - 5 / (4 pi), by hand.
  near(Branin(0.0, 0.0), 56.0 - 5.0 / (4.0 * kPi));
  near(Branin(2.5, 7.5), 24.129964413622268);
  // Goldstein-Price by hand: (0, 0): (1 + 19) * 30 = 600; (1, 1): (1 + 9 * 3) * (30 + 1 * 67) =
  // 1876.
  near(GoldsteinPrice(0.0, 0.0), 600.0);
  near(GoldsteinPrice(1.0, 1.0), 1876.0);
  near(GoldsteinPrice(-1.0, 0.5), 10660.16015625);
  near(Hartmann3(std::vector<double>{0.5, 0.5, 0.5}), -0.6280220150705937);
  near(Hartmann3(std::vector<double>{0.1, 0.2, 0.3}), -0.7329114876560026);
  near(Hartmann6(std::vector<double>(6, 0.5)), -0.5053149917022333);
  near(Hartmann6(std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6}), -1.4069105761385297);
  // Ishigami by hand: sin(pi/2) + 7 sin^2(pi/2) + 0.1 * 1 * sin(pi/2) = 8.1.
  near(Ishigami(std::vector<double>{kPi / 2.0, kPi / 2.0, 1.0}), 8.1);
  // Rosenbrock by hand: (-1, 1): 0 + 4; zeros in d: d - 1.
  near(Rosenbrock(std::vector<double>{-1.0, 1.0}), 4.0);
  near(Rosenbrock(std::vector<double>(5, 0.0)), 4.0);
  // ZDT1 at (0.25, 1, 1): g = 10, f2 = 10 (1 - sqrt(0.025)); ZDT2: 10 (1 - 0.025^2).
  const auto z1 = Zdt1(std::vector<double>{0.25, 1.0, 1.0});
  near(z1[0], 0.25);
  near(z1[1], 10.0 * (1.0 - std::sqrt(0.025)));
  near(Zdt2(std::vector<double>{0.25, 1.0, 1.0})[1], 10.0 * (1.0 - 0.025 * 0.025));
}

TEST(Benchmarks, NoValueAtRandomPointsIsBelowTheOptimum) {
  Rng rng(DeriveSeed(7, "benchmark-random-points"));
  for (const std::string& name : BenchmarkNames()) {
    const BenchmarkInfo& info = FindBenchmarkInfo(name);
    auto evaluator = MakeBenchmarkEvaluator(name, info.objectives > 1 ? 6 : 0);
    const DesignSpace& space = evaluator->Space();
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<double> u(space.dimension());
      for (double& v : u) v = rng.Uniform01();
      const EvaluationResult r = evaluator->Evaluate(space.FromUnit(u), Condition{}, Fidelity{});
      ASSERT_TRUE(r.ok()) << name << ": " << r.reason;
      if (info.objectives == 1) {
        EXPECT_GE(r.Output("f"), info.optimum_value) << name;
      } else if (info.pareto_front == nullptr) {
        // DTLZ2: |f| = 1 + g >= 1, every point on or outside the unit sphere (the front).
        double norm2 = 0.0;
        for (int j = 1; j <= info.objectives; ++j)
          norm2 += std::pow(r.Output("f" + std::to_string(j)), 2);
        EXPECT_GE(norm2, 1.0 - kExactAbsTol) << name;
      } else {
        // g >= 1 and f2 increases with g, so every point is on or above the front.
        EXPECT_GE(r.Output("f2"), info.pareto_front(r.Output("f1")) - kExactAbsTol) << name;
      }
    }
  }
}

TEST(Ishigami, AnalyticMomentsMatchThePublishedIndices) {
  // Published values for a = 7, b = 0.1 (e.g. Saltelli et al. 2008, Marrel et al. 2009).
  constexpr double kPublishedAbsTol = 5e-5;  // four published digits
  const IshigamiMoments m = IshigamiAnalyticMoments();
  EXPECT_EQ(m.mean, 3.5);
  EXPECT_NEAR(m.variance, 13.8446, kPublishedAbsTol);
  EXPECT_NEAR(m.first_order[0], 0.3139, kPublishedAbsTol);
  EXPECT_NEAR(m.first_order[1], 0.4424, kPublishedAbsTol);
  EXPECT_EQ(m.first_order[2], 0.0);
  EXPECT_NEAR(m.total[0], 0.5576, kPublishedAbsTol);
  EXPECT_NEAR(m.total[1], 0.4424, kPublishedAbsTol);
  EXPECT_NEAR(m.total[2], 0.2437, kPublishedAbsTol);
  // Variance decomposition: V = V1 + V2 + V13, so S1 + S2 + S13 = 1 with S13 = ST3.
  EXPECT_NEAR(m.first_order[0] + m.first_order[1] + m.total[2], 1.0, 1e-15);
}

TEST(Ishigami, MonteCarloMeanVarianceAndSobolIndicesMatchTheClosedForms) {
  // Pick-freeze estimators with N base points (Saltelli et al. 2010, Table 2: Saltelli's S_i,
  // Jansen's ST_i). Standard errors at N = 100000 are ~0.5% of V and ~0.005 on the indices.
  constexpr int kN = 100000;
  constexpr double kVarianceRelTol = 0.03;
  constexpr double kMeanAbsTol = 0.05;
  constexpr double kIndexAbsTol = 0.02;
  Rng rng(DeriveSeed(11, "ishigami-mc"));
  std::vector<std::array<double, 3>> a(kN), b(kN);
  std::vector<double> fa(kN), fb(kN);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < 3; ++k) {
      a[i][k] = rng.Uniform(-kPi, kPi);
      b[i][k] = rng.Uniform(-kPi, kPi);
    }
    fa[i] = Ishigami(a[i]);
    fb[i] = Ishigami(b[i]);
    sum += fa[i] + fb[i];
    sum2 += fa[i] * fa[i] + fb[i] * fb[i];
  }
  const double mean = sum / (2.0 * kN);
  const double variance = sum2 / (2.0 * kN) - mean * mean;
  const IshigamiMoments m = IshigamiAnalyticMoments();
  EXPECT_NEAR(mean, m.mean, kMeanAbsTol);
  EXPECT_NEAR(variance, m.variance, kVarianceRelTol * m.variance);
  for (int k = 0; k < 3; ++k) {
    double first = 0.0, total = 0.0;
    for (int i = 0; i < kN; ++i) {
      std::array<double, 3> ab = a[i];
      ab[k] = b[i][k];
      const double fab = Ishigami(ab);
      first += fb[i] * (fab - fa[i]);
      total += 0.5 * (fa[i] - fab) * (fa[i] - fab);
    }
    EXPECT_NEAR(first / kN / variance, m.first_order[k], kIndexAbsTol) << "S" << k + 1;
    EXPECT_NEAR(total / kN / variance, m.total[k], kIndexAbsTol) << "ST" << k + 1;
  }
}

TEST(Zdt, PointsWithZeroTailLieOnTheAnalyticParetoFronts) {
  for (int d : {2, 6, 30}) {
    for (double f1 : {0.0, 0.01, 0.25, 0.5, 0.81, 1.0}) {
      std::vector<double> x(static_cast<std::size_t>(d), 0.0);
      x[0] = f1;
      const auto z1 = Zdt1(x);
      const auto z2 = Zdt2(x);
      EXPECT_EQ(z1[0], f1);
      EXPECT_NEAR(z1[1], Zdt1ParetoFront(f1), kExactAbsTol) << d << " " << f1;
      EXPECT_NEAR(z2[1], Zdt2ParetoFront(f1), kExactAbsTol) << d << " " << f1;
    }
  }
  EXPECT_NEAR(Zdt1ParetoFront(0.25), 0.5, kExactAbsTol);
  EXPECT_NEAR(Zdt2ParetoFront(0.5), 0.75, kExactAbsTol);
  EXPECT_EQ(FindBenchmarkInfo("zdt1").pareto_front, &Zdt1ParetoFront);
  EXPECT_EQ(FindBenchmarkInfo("zdt2").pareto_front, &Zdt2ParetoFront);
  // Through the evaluator, at d = 6.
  auto zdt2 = MakeBenchmarkEvaluator("zdt2", 6);
  EXPECT_NEAR(EvaluateF(*zdt2, {0.3, 0, 0, 0, 0, 0}, "f2"), 1.0 - 0.09, kExactAbsTol);
}

TEST(BenchmarkEvaluator, ReportsIdentitySpaceAndOutputs) {
  auto branin = MakeBenchmarkEvaluator("branin");
  EXPECT_EQ(branin->Identity(), "benchmark:branin:v1");
  ASSERT_EQ(branin->Space().dimension(), 2u);
  EXPECT_EQ(branin->Space().variables()[0].name, "x1");
  EXPECT_EQ(branin->Space().variables()[0].lower, -5.0);
  EXPECT_EQ(branin->Space().variables()[1].upper, 15.0);
  EXPECT_EQ(branin->Space().variables()[1].units, "-");
  ASSERT_EQ(branin->Outputs().size(), 1u);
  EXPECT_EQ(branin->Outputs()[0].name, "f");
  EXPECT_FALSE(branin->Outputs()[0].description.empty());

  auto rosenbrock = MakeBenchmarkEvaluator("rosenbrock", 5);
  EXPECT_EQ(rosenbrock->Identity(), "benchmark:rosenbrock:d=5:v1");
  EXPECT_EQ(rosenbrock->Space().variables()[4].name, "x5");
  EXPECT_EQ(rosenbrock->Space().variables()[4].lower, -2.048);
  EXPECT_EQ(MakeBenchmarkEvaluator("rosenbrock")->Space().dimension(), 2u);

  auto zdt1 = MakeBenchmarkEvaluator("zdt1");
  EXPECT_EQ(zdt1->Identity(), "benchmark:zdt1:d=30:v1");
  ASSERT_EQ(zdt1->Outputs().size(), 2u);
  EXPECT_EQ(zdt1->Outputs()[0].name, "f1");
  EXPECT_EQ(zdt1->Outputs()[1].name, "f2");
  const EvaluationResult r = zdt1->Evaluate(zdt1->Space().MakeVector(std::vector<double>(30, 0.5)),
                                            Condition{}, Fidelity{});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.outputs.size(), 2u);
  EXPECT_EQ(r.outputs[0].first, "f1");
  EXPECT_EQ(r.outputs[1].first, "f2");

  std::set<std::string> identities;
  for (const std::string& name : BenchmarkNames()) {
    identities.insert(MakeBenchmarkEvaluator(name)->Identity());
  }
  EXPECT_EQ(identities.size(), BenchmarkNames().size());
}

TEST(BenchmarkEvaluator, FailsWithAReasonForOtherConditionsFidelitiesAndOutOfBoundsValues) {
  auto branin = MakeBenchmarkEvaluator("branin");
  const DesignVector x = branin->Space().MakeVector({1.0, 2.0});
  Condition bvi;
  bvi.name = "bvi";
  EvaluationResult r = branin->Evaluate(x, bvi, Fidelity{});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("condition"), std::string::npos) << r.reason;
  Condition with_parameter;
  with_parameter.parameters["advance_ratio"] = 0.15;
  EXPECT_FALSE(branin->Evaluate(x, with_parameter, Fidelity{}).ok());
  Fidelity high;
  high.level = "high";
  r = branin->Evaluate(x, Condition{}, high);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("fidelity"), std::string::npos) << r.reason;
  r = branin->Evaluate(DesignVector({11.0, 2.0}), Condition{}, Fidelity{});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("x1 = 11"), std::string::npos) << r.reason;
  EXPECT_FALSE(branin->Evaluate(DesignVector({NAN, 2.0}), Condition{}, Fidelity{}).ok());
  EXPECT_THROW(branin->Evaluate(DesignVector({1.0}), Condition{}, Fidelity{}), InputError);
  // A bound hit through 10-digit quantization (pi -> 3.141592654 > pi) is accepted.
  auto ishigami = MakeBenchmarkEvaluator("ishigami");
  EXPECT_TRUE(ishigami->Evaluate(DesignVector({kPi, -kPi, kPi}), Condition{}, Fidelity{}).ok());
}

TEST(BenchmarkRegistry, ListsNamesAndRejectsUnknownNamesAndDimensions) {
  const std::vector<std::string> expected = {
      "branin",   "goldstein-price", "hartmann3", "hartmann6",
      "ishigami", "rosenbrock",      "zdt1",      "zdt2",
      "dtlz2"};
  EXPECT_EQ(BenchmarkNames(), expected);
  try {
    MakeBenchmarkEvaluator("brannin");
    FAIL() << "expected SpecError";
  } catch (const SpecError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'brannin'"), std::string::npos) << message;
    for (const auto& name : expected) EXPECT_NE(message.find(name), std::string::npos) << message;
  }
  EXPECT_THROW(FindBenchmarkInfo("nope"), SpecError);
  try {
    MakeBenchmarkEvaluator("branin", 3);
    FAIL() << "expected SpecError";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("dimension 2 only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeBenchmarkEvaluator("rosenbrock", 1), SpecError);
  EXPECT_THROW(MakeBenchmarkEvaluator("zdt1", 1001), SpecError);
  EXPECT_THROW(MakeBenchmarkEvaluator("zdt1", -1), SpecError);
  EXPECT_NO_THROW(MakeBenchmarkEvaluator("hartmann6", 6));

  const BenchmarkInfo& hartmann6 = FindBenchmarkInfo("hartmann6");
  EXPECT_EQ(hartmann6.default_dimension, 6);
  EXPECT_EQ(hartmann6.min_dimension, 6);
  EXPECT_EQ(hartmann6.max_dimension, 6);
  EXPECT_EQ(hartmann6.optimum_value, -3.32236801141551);
  EXPECT_EQ(FindBenchmarkInfo("branin").optima.size(), 3u);
  EXPECT_TRUE(std::isnan(FindBenchmarkInfo("zdt1").optimum_value));
  EXPECT_EQ(FindBenchmarkInfo("zdt1").default_dimension, 30);
  EXPECT_EQ(FindBenchmarkInfo("branin").pareto_front, nullptr);
}

TEST(Dtlz2, PointsWithCentredTailLieOnTheUnitSphereWithTheClosedFormObjectives) {
  // Deb, Thiele, Laumanns & Zitzler (2002): with x_i = 0.5 for i >= m, g = 0 and f is the point
  // (cos a cos b, cos a sin b, sin a) of the unit sphere, a = x1 pi/2, b = x2 pi/2 (m = 3).
  auto e = MakeBenchmarkEvaluator("dtlz2", 6, 3);
  EXPECT_EQ(e->Identity(), "benchmark:dtlz2:d=6:m=3:v1");
  ASSERT_EQ(e->Outputs().size(), 3u);
  const std::vector<double> x = {0.3, 0.8, 0.5, 0.5, 0.5, 0.5};
  const EvaluationResult r = e->Evaluate(e->Space().MakeVector(x), Condition{}, Fidelity{});
  ASSERT_TRUE(r.ok()) << r.reason;
  const double a = 0.3 * kPi / 2, b = 0.8 * kPi / 2;
  EXPECT_NEAR(r.Output("f1"), std::cos(a) * std::cos(b), kExactAbsTol);
  EXPECT_NEAR(r.Output("f2"), std::cos(a) * std::sin(b), kExactAbsTol);
  EXPECT_NEAR(r.Output("f3"), std::sin(a), kExactAbsTol);
  auto two = MakeBenchmarkEvaluator("dtlz2", 4, 2);
  EXPECT_EQ(two->Outputs().size(), 2u);
  EXPECT_THROW(MakeBenchmarkEvaluator("dtlz2", 2, 3), SpecError);
  EXPECT_THROW(MakeBenchmarkEvaluator("branin", 0, 3), SpecError);
}

}  // namespace
}  // namespace rotorstudy::problem
