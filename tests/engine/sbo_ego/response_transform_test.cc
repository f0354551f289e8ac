// Response transformations (Jones, Schonlau & Welch 1998 §6): the maps, their inverses and
// Jacobians in closed form, and the cross-validated choice: on y = exp(g) with g smooth (so log y
// is the smooth function) the leave-one-out log density prefers log, on y = -exp(-g) it prefers
// -log(-y), and on a smooth y of both signs none is admissible but none itself; ProposeBatch
// records the choice with the models.
#include "engine/sbo/ego/response_transform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/sbo/ego/propose.h"
#include "engine/sbo/surrogates/surrogate.h"
#include "tests/engine/sbo_surrogates/test_data.h"

namespace rotorstudy::sbo {
namespace {

constexpr double kRoundoff = 1e-14;

double G(const Eigen::Ref<const Eigen::VectorXd>& x) {
  return 6.0 * (x[0] - 0.3) * (x[0] - 0.3) + 4.0 * (x[1] - 0.6) * (x[1] - 0.6);
}

TEST(ResponseTransform, MapsInversesAndJacobiansAreTheClosedForms) {
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kLog, std::exp(1.5)), 1.5, kRoundoff);
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kNegLogNeg, -std::exp(-0.7)), 0.7, kRoundoff);
  EXPECT_NEAR(InverseTransform(ResponseTransform::kLog, 0.2), std::exp(0.2), kRoundoff);
  EXPECT_NEAR(InverseTransform(ResponseTransform::kNegLogNeg, 0.2), -std::exp(-0.2), kRoundoff);
  EXPECT_NEAR(LogJacobian(ResponseTransform::kLog, 4.0), -std::log(4.0), kRoundoff);
  EXPECT_NEAR(LogJacobian(ResponseTransform::kNegLogNeg, -4.0), -std::log(4.0), kRoundoff);
  EXPECT_EQ(LogJacobian(ResponseTransform::kNone, -4.0), 0.0);
  EXPECT_FALSE(TransformAdmissible(ResponseTransform::kLog, Eigen::Vector2d(1.0, -1.0)));
  EXPECT_TRUE(TransformAdmissible(ResponseTransform::kNegLogNeg, Eigen::Vector2d(-1.0, -2.0)));
  TransformChoice c = TransformChoice::kNone;
  EXPECT_TRUE(ParseTransformChoice("neg-log-neg", &c));
  EXPECT_EQ(c, TransformChoice::kNegLogNeg);
  EXPECT_FALSE(ParseTransformChoice("sqrt", &c));
}

Proposal ProposeWith(double (*f)(const Eigen::Ref<const Eigen::VectorXd>&)) {
  const Eigen::MatrixXd X = testing::LatinHypercube(24, 2, 5);
  History h;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    h.Append(X.row(i).transpose(), Eigen::VectorXd::Constant(1, f(X.row(i).transpose())),
             Eigen::VectorXd(0), false);
  EgoSettings s;
  s.variant = InfillVariant::kEi;
  s.response_transform = TransformChoice::kAuto;
  return ProposeBatch(h, s, 77);
}

TEST(ResponseTransform, CrossValidationPicksTheTransformationThatMakesTheResponseSmooth) {
  // exp(8 G) spans three decades: its logarithm is the quadratic G.
  const Proposal log_case =
      ProposeWith([](const Eigen::Ref<const Eigen::VectorXd>& x) { return std::exp(8.0 * G(x)); });
  EXPECT_EQ(log_case.response_transform, ResponseTransform::kLog);
  EXPECT_EQ(log_case.objective_models[0]["response_transform"], "log");
  EXPECT_TRUE(log_case.objective_models[0]["response_transform_loo_log_density"].contains("none"));
  const Proposal neg_case = ProposeWith(
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return -std::exp(-8.0 * G(x)); });
  EXPECT_EQ(neg_case.response_transform, ResponseTransform::kNegLogNeg);
  const Proposal none_case =
      ProposeWith([](const Eigen::Ref<const Eigen::VectorXd>& x) { return G(x) - 1.0; });
  EXPECT_EQ(none_case.response_transform, ResponseTransform::kNone);
  EXPECT_EQ(none_case.objective_models[0]["response_transform"], "none");
}

}  // namespace
}  // namespace rotorstudy::sbo
