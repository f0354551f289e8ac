// The estimated nugget (KrigingOptions::estimate_nugget, issue 19 item 4): the gradient of the
// likelihood in log10 tau against finite differences; on a smooth function the fit stays
// interpolating; on the same function with 0.1 % deterministic pseudo-noise (a seeded generator)
// and designs clustered as EGO clusters them, the interpolating fit is ill-conditioned (the
// condition-number rule has to add its nugget) while the nugget fit is well conditioned,
// estimates the noise standard deviation within a factor of 2 of the known one (uniform noise of
// half-width a has sd a / sqrt(3)), and follows the noise-free function between the data to
// better than the noise.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/seed.h"
#include "engine/sbo/surrogates/kriging.h"
#include "tests/engine/sbo_surrogates/test_data.h"

namespace rotorstudy::sbo {
namespace {

using testing::Evaluate;
using testing::LatinHypercube;
using testing::RandomPoints;
using testing::Smooth3;

constexpr double kNoiseHalfWidth = 1e-3;  // 0.1 % of the response range (about 1.9)
// The estimated noise sd may differ from the true one by the sampling error of ~60 residuals
// and the smoothing bias: a factor of 2 either way.
constexpr double kNoiseSdFactor = 2.0;
constexpr double kGradientRelTol = 1e-5;

double SmoothRange() { return 1.9; }

// 30 points of a Latin hypercube plus 30 within 0.03 of one point (EGO's refinement), in 3-D;
// responses Smooth3 + uniform noise of half-width kNoiseHalfWidth * range from a seeded Rng.
struct NoisyData {
  Eigen::MatrixXd X;
  Eigen::VectorXd y, smooth;
};
NoisyData MakeNoisyData(bool noisy) {
  NoisyData d;
  const Eigen::MatrixXd spread = LatinHypercube(30, 3, 11);
  const Eigen::MatrixXd local = RandomPoints(30, 3, 12);
  d.X.resize(60, 3);
  d.X.topRows(30) = spread;
  for (int i = 0; i < 30; ++i)
    d.X.row(30 + i) =
        Eigen::RowVector3d(0.4, 0.6, 0.5) + 0.06 * (local.row(i).array() - 0.5).matrix();
  d.smooth = Evaluate(d.X, Smooth3);
  d.y = d.smooth;
  Rng rng(DeriveSeed(20261219, "nugget-test-noise"));
  if (noisy)
    for (Eigen::Index i = 0; i < d.y.size(); ++i)
      d.y[i] += kNoiseHalfWidth * SmoothRange() * rng.Uniform(-1.0, 1.0);
  return d;
}

FitOptions WithNugget() {
  FitOptions o;
  o.kriging.estimate_nugget = true;
  return o;
}

TEST(KrigingNugget, GradientInLog10NuggetMatchesFiniteDifferences) {
  const NoisyData d = MakeNoisyData(true);
  KrigingLikelihood lik(d.X, d.y, KrigingTrend::kConstant, false, 1e12, true);
  ASSERT_EQ(lik.NumParameters(), 4);
  const std::vector<double> phi = {0.3, 0.1, 0.2, -4.0};
  std::vector<double> g(phi.size());
  lik.NegativeLogLikelihood(phi.data(), g.data());
  ASSERT_EQ(lik.LastFactor().nugget, 0.0);
  for (std::size_t k = 0; k < phi.size(); ++k) {
    constexpr double h = 1e-6;
    auto p = phi;
    p[k] += h;
    const double fp = lik.NegativeLogLikelihood(p.data(), nullptr);
    p[k] -= 2 * h;
    const double fm = lik.NegativeLogLikelihood(p.data(), nullptr);
    const double fd = (fp - fm) / (2 * h);
    EXPECT_NEAR(g[k], fd, kGradientRelTol * std::max(1.0, std::abs(fd))) << "parameter " << k;
  }
}

TEST(KrigingNugget, SmoothDataStayInterpolating) {
  const NoisyData d = MakeNoisyData(false);
  auto s = FitSurrogate("kriging", d.X, d.y, WithNugget(), 5);
  const auto& k = dynamic_cast<const KrigingSurrogate&>(*s);
  EXPECT_FALSE(s->Summary().details.at("nugget_stage").at("kept").get<bool>())
      << s->Summary().details.dump();
  EXPECT_EQ(s->Summary().nugget_reason.find("maximum likelihood"), std::string::npos);
  EXPECT_LT(k.Nugget(), 1e-9);
}

TEST(KrigingNugget, NoisyDataGetTheNoiseVarianceAndAWellConditionedFit) {
  const NoisyData d = MakeNoisyData(true);
  auto plain = FitSurrogate("kriging", d.X, d.y, FitOptions(), 5);
  auto noisy = FitSurrogate("kriging", d.X, d.y, WithNugget(), 5);
  const auto& k = dynamic_cast<const KrigingSurrogate&>(*noisy);
  // The interpolating fit chases the noise: the condition-number rule had to step in.
  EXPECT_TRUE(plain->Summary().nugget_added) << plain->Summary().rcond;
  ASSERT_TRUE(noisy->Summary().details.at("nugget_stage").at("kept").get<bool>())
      << noisy->Summary().details.dump();
  EXPECT_NE(noisy->Summary().nugget_reason.find("maximum likelihood"), std::string::npos);
  EXPECT_GT(noisy->Summary().rcond, 1e-10);
  const double true_sd = kNoiseHalfWidth * SmoothRange() / std::sqrt(3.0);
  const double fitted_sd = std::sqrt(k.Nugget() * k.ProcessVariance());
  EXPECT_GT(fitted_sd, true_sd / kNoiseSdFactor) << fitted_sd << " vs " << true_sd;
  EXPECT_LT(fitted_sd, true_sd * kNoiseSdFactor) << fitted_sd << " vs " << true_sd;
  // Between the clustered data the smoothing fit follows the noise-free function to better than
  // the noise: its RMS deviation is below the noise sd.
  const Eigen::MatrixXd local = RandomPoints(200, 3, 13);
  double sum = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d x =
        Eigen::Vector3d(0.4, 0.6, 0.5) + 0.06 * (local.row(i).transpose().array() - 0.5).matrix();
    sum += std::pow(noisy->Predict(x) - Smooth3(x), 2);
  }
  EXPECT_LT(std::sqrt(sum / 200.0), true_sd);
}

TEST(KrigingNugget, RebuildFromDescriptionReproducesTheNuggetFit) {
  // Regression guard: the stored description rebuilds the same model (the EGO believer and the
  // store rely on it).
  const NoisyData d = MakeNoisyData(true);
  auto s = FitSurrogate("kriging", d.X, d.y, WithNugget(), 5);
  auto r = RebuildSurrogate(s->Describe(), d.X, d.y);
  const Eigen::Vector3d x(0.41, 0.59, 0.52);
  EXPECT_EQ(s->Predict(x), r->Predict(x));
  EXPECT_EQ(s->PredictVariance(x), r->PredictVariance(x));
}

}  // namespace
}  // namespace rotorstudy::sbo
