// ProposeBatch: batch distinctness (radius, failed designs, user predicate), cheap-constraint
// screening, determinism (same bits, also after a text round trip as the store does; another
// seed gives another batch), failed and non-finite rows excluded from the fits but avoided, a
// proposal always returned, the variants, constraints through their surrogates, and the
// recorded models rebuilding bit for bit.
#include "engine/sbo/ego/propose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "engine/core/errors.h"
#include "engine/sbo/doe/olh.h"
#include "engine/sbo/ego/weif.h"

namespace rotorstudy::sbo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A smooth 2-D test function on the unit square with its minimum -0.1 near (0.3, 0.7) and a
// secondary basin near (0.8, 0.2).
double TestFunction(const Eigen::VectorXd& x) {
  const double a = (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
  const double b = (x[0] - 0.8) * (x[0] - 0.8) + (x[1] - 0.2) * (x[1] - 0.2);
  return a - 0.1 * std::exp(-a / 0.02) - 0.06 * std::exp(-b / 0.02);
}

History MakeHistory(int n, std::uint64_t seed = 7) {
  History h;
  const Eigen::MatrixXd X = OptimalLatinHypercube(n, 2, seed).points;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::VectorXd x = X.row(i).transpose();
    h.Append(x, Eigen::VectorXd::Constant(1, TestFunction(x)), Eigen::VectorXd(0), false);
  }
  return h;
}

EgoSettings Settings(int np, double radius = 0.02) {
  EgoSettings s;
  s.batch_size = np;
  s.w = 0.5;
  s.distinctness.min_distance = radius;
  s.search.pool_points = 600;
  return s;
}

double MinPairDistance(const Proposal& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.points.size(); ++i)
    for (std::size_t j = i + 1; j < p.points.size(); ++j)
      best = std::min(best, (p.points[i].x - p.points[j].x).norm());
  return best;
}

double MinDistanceTo(const Proposal& p, const Eigen::VectorXd& y) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pt : p.points) best = std::min(best, (pt.x - y).norm());
  return best;
}

// The bits of everything a proposal decides, for exact comparisons.
std::string Fingerprint(const Proposal& p) {
  std::ostringstream out;
  out.precision(17);
  for (const auto& pt : p.points) {
    for (Eigen::Index k = 0; k < pt.x.size(); ++k) out << pt.x[k] << ",";
    out << pt.criterion << "," << static_cast<int>(pt.source) << ";";
  }
  for (const auto& j : p.objective_models) out << j.dump();
  for (const auto& j : p.constraint_models) out << j.dump();
  out << p.max_criterion << "," << p.max_expected_improvement << "," << ToString(p.status);
  return out.str();
}

// What the store does: every value through decimal text with round-trip precision ("%.17g")
// and back through strtod (SQLite REAL holds the same double).
History RoundTrip(const History& h) {
  auto through_text = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::strtod(buf, nullptr);
  };
  History r = h;
  r.x = h.x.unaryExpr(through_text);
  r.objectives = h.objectives.unaryExpr(through_text);
  r.constraints = h.constraints.unaryExpr(through_text);
  return r;
}

TEST(ProposeBatch, BatchIsDistinctFromItselfAndFromEvaluatedDesigns) {
  const History h = MakeHistory(12);
  constexpr double kRadius = 0.05;
  const Proposal p = ProposeBatch(h, Settings(8, kRadius), 11);
  ASSERT_EQ(p.points.size(), 8u);
  EXPECT_EQ(p.status, ProposalStatus::kOk);
  EXPECT_GE(MinPairDistance(p), kRadius);
  for (int i = 0; i < h.Size(); ++i) EXPECT_GE(MinDistanceTo(p, h.x.row(i).transpose()), kRadius);
  for (const auto& pt : p.points) {
    EXPECT_TRUE((pt.x.array() >= 0.0).all() && (pt.x.array() <= 1.0).all());
    EXPECT_GT(pt.criterion, 0.0);
  }
  // The first member is the best maximum found; the criterion at it is the search's maximum.
  EXPECT_EQ(p.points.front().source, PointSource::kLocalMaximum);
  EXPECT_EQ(p.points.front().criterion, p.max_criterion);
}

TEST(ProposeBatch, UserPredicateIsRespected) {
  const History h = MakeHistory(12);
  EgoSettings s = Settings(6, 1e-3);
  // Two designs differ only when x0 differs by 0.03 (x1 never counts): the seed's rule in form.
  // The 12 evaluated x0 are 1/12 apart, so only bands between them remain.
  constexpr double kTolerance = 0.03;
  s.distinctness.distinct =
      CoordinateTolerancePredicate({kTolerance, std::numeric_limits<double>::infinity()});
  const Proposal p = ProposeBatch(h, s, 3);
  ASSERT_EQ(p.points.size(), 6u);
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    for (std::size_t j = i + 1; j < p.points.size(); ++j)
      EXPECT_GE(std::abs(p.points[i].x[0] - p.points[j].x[0]), kTolerance);
    for (int r = 0; r < h.Size(); ++r)
      EXPECT_GE(std::abs(p.points[i].x[0] - h.x(r, 0)), kTolerance);
  }
  // With a tolerance wider than the gaps nothing is acceptable: a short (empty) batch as data.
  s.distinctness.distinct =
      CoordinateTolerancePredicate({0.1, std::numeric_limits<double>::infinity()});
  const Proposal none = ProposeBatch(h, s, 3);
  EXPECT_TRUE(none.points.empty());
  EXPECT_EQ(none.status, ProposalStatus::kShortBatch);
}

TEST(ProposeBatch, CheapConstraintsScreenEveryMember) {
  const History h = MakeHistory(12);
  for (bool in_search : {true, false}) {
    for (int form = 0; form < 2; ++form) {
      EgoSettings s = Settings(6);
      s.cheap_in_search = in_search;
      // Feasible only for x0 + x1 >= 1.1 (the test function's minimum lies outside).
      if (form == 0)
        s.cheap.margins = [](const Eigen::VectorXd& x) {
          return Eigen::VectorXd::Constant(1, 1.1 - x[0] - x[1]);
        };
      else
        s.cheap.screen = [](const Eigen::VectorXd& x) { return x[0] + x[1] >= 1.1; };
      const Proposal p = ProposeBatch(h, s, 5);
      ASSERT_EQ(p.points.size(), 6u) << in_search << form;
      for (const auto& pt : p.points) EXPECT_GE(pt.x[0] + pt.x[1], 1.1) << in_search << form;
    }
  }
}

// A slow cheap constraint left out of the search (search_margins) still screens every member,
// and is called only for the candidates the batch considers, not for the search's points.
TEST(ProposeBatch, SlowCheapConstraintsScreenTheBatchButNotTheSearch) {
  const History h = MakeHistory(12);
  EgoSettings s = Settings(6);
  auto full_calls = std::make_shared<int>(0);
  auto search_calls = std::make_shared<int>(0);
  // Quick margin: x0 <= 0.9. Slow margin: x0 + x1 >= 1.1 (the test function's minimum lies
  // outside).
  s.cheap.margins = [full_calls](const Eigen::VectorXd& x) {
    ++*full_calls;
    Eigen::VectorXd g(2);
    g << x[0] - 0.9, 1.1 - x[0] - x[1];
    return g;
  };
  s.cheap.search_margins = [search_calls](const Eigen::VectorXd& x) {
    ++*search_calls;
    return Eigen::VectorXd::Constant(1, x[0] - 0.9);
  };
  const Proposal p = ProposeBatch(h, s, 5);
  ASSERT_EQ(p.points.size(), 6u);
  for (const auto& pt : p.points) {
    EXPECT_LE(pt.x[0], 0.9);
    EXPECT_GE(pt.x[0] + pt.x[1], 1.1);
  }
  EXPECT_GT(*search_calls, s.search.pool_points);
  EXPECT_LT(*full_calls, *search_calls / 10);
  // The subset used for the search and the full set agree on what they share.
  EXPECT_EQ(s.cheap.SearchViolation(Eigen::Vector2d(0.95, 0.0)),
            s.cheap.Violation(Eigen::Vector2d(0.95, 0.5)));
  EXPECT_EQ(s.cheap.SearchViolation(Eigen::Vector2d(0.2, 0.1)), 0.0);
  EXPECT_GT(s.cheap.Violation(Eigen::Vector2d(0.2, 0.1)), 0.0);
}

TEST(ProposeBatch, SameInputsGiveSameBitsAlsoAfterTextRoundTrip) {
  History h = MakeHistory(15);
  h.failed[4] = true;
  h.objectives(4, 0) = kNaN;
  const EgoSettings s = Settings(5);
  const std::string a = Fingerprint(ProposeBatch(h, s, 42));
  EXPECT_EQ(a, Fingerprint(ProposeBatch(h, s, 42)));
  EXPECT_EQ(a, Fingerprint(ProposeBatch(RoundTrip(h), s, 42)));
  const Proposal other = ProposeBatch(h, s, 43);
  EXPECT_NE(a, Fingerprint(other));
}

TEST(ProposeBatch, DifferentSeedGivesDifferentBatch) {
  const History h = MakeHistory(15);
  const Proposal a = ProposeBatch(h, Settings(5), 1);
  const Proposal b = ProposeBatch(h, Settings(5), 2);
  ASSERT_EQ(a.points.size(), b.points.size());
  bool differ = false;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    differ = differ || (a.points[i].x.array() != b.points[i].x.array()).any();
  EXPECT_TRUE(differ);
}

TEST(ProposeBatch, FailedRowsAreExcludedFromFitsButAvoided) {
  const History base = MakeHistory(14);
  const EgoSettings s = Settings(4, 0.02);
  const Proposal p0 = ProposeBatch(base, s, 9);
  ASSERT_FALSE(p0.points.empty());
  // The design the first proposal wanted most fails, with a wild value that must not be fit.
  History h = base;
  h.Append(p0.points.front().x, Eigen::VectorXd::Constant(1, 1e6), Eigen::VectorXd(0), true);
  EgoSettings sf = s;
  sf.distinctness.failed_min_distance = 0.1;
  const Proposal p1 = ProposeBatch(h, sf, 9);
  EXPECT_EQ(p1.excluded_rows, (std::vector<int>{14}));
  EXPECT_EQ(p1.fit_rows.size(), 14u);
  // Fit on the same rows with the same seed: the same model.
  EXPECT_EQ(p1.objective_models[0].dump(), p0.objective_models[0].dump());
  ASSERT_EQ(p1.points.size(), 4u);
  EXPECT_GE(MinDistanceTo(p1, p0.points.front().x), 0.1);
}

TEST(ProposeBatch, NonFiniteValuesAndFailuresNeverStallTheProposal) {
  History h = MakeHistory(10);
  h.objectives(2, 0) = kNaN;  // not flagged failed: treated as failed
  h.objectives(5, 0) = std::numeric_limits<double>::infinity();
  h.failed[7] = true;
  const Proposal p = ProposeBatch(h, Settings(5), 4);
  EXPECT_EQ(p.points.size(), 5u);
  EXPECT_EQ(p.excluded_rows, (std::vector<int>{2, 5, 7}));
  EXPECT_EQ(p.fit_rows.size(), 7u);
  bool noted = false;
  for (const auto& n : p.notes) noted = noted || n.find("row 2") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(ProposeBatch, AllFailedHistoryGivesSpaceFillingBatch) {
  History h = MakeHistory(6);
  for (auto&& f : h.failed) f = true;
  const Proposal p = ProposeBatch(h, Settings(4, 0.05), 4);
  EXPECT_EQ(p.status, ProposalStatus::kInsufficientData);
  ASSERT_EQ(p.points.size(), 4u);
  for (const auto& pt : p.points) EXPECT_EQ(pt.source, PointSource::kSpaceFilling);
  for (int i = 0; i < h.Size(); ++i) EXPECT_GE(MinDistanceTo(p, h.x.row(i).transpose()), 0.05);
  EXPECT_TRUE(p.objective_models.empty());
  EXPECT_TRUE(std::isnan(p.best_values[0]));
}

TEST(ProposeBatch, OneUsablePointIsInsufficient) {
  History h = MakeHistory(3);
  h.failed[0] = h.failed[1] = true;
  const Proposal p = ProposeBatch(h, Settings(2), 4);
  EXPECT_EQ(p.status, ProposalStatus::kInsufficientData);
  EXPECT_EQ(p.points.size(), 2u);
}

TEST(ProposeBatch, DuplicateDesignsAreFitOnce) {
  History h = MakeHistory(10);
  h.Append(h.x.row(3).transpose(), h.objectives.row(3).transpose(), Eigen::VectorXd(0), false);
  const Proposal p = ProposeBatch(h, Settings(2), 4);
  EXPECT_EQ(p.fit_rows.size(), 10u);
  EXPECT_EQ(p.points.size(), 2u);
}

TEST(ProposeBatch, EiVariantEqualsWeifAtHalfWeight) {
  const History h = MakeHistory(12);
  EgoSettings weif = Settings(3);
  weif.w = 0.5;
  EgoSettings ei = weif;
  ei.variant = InfillVariant::kEi;
  ei.w = 0.9;  // ignored by ei
  const Proposal a = ProposeBatch(h, weif, 8), b = ProposeBatch(h, ei, 8);
  EXPECT_EQ(Fingerprint(a), Fingerprint(b));
  EXPECT_EQ(b.w, 0.5);
}

TEST(ProposeBatch, WeightMovesTheBatchBetweenExploitationAndExploration) {
  // w = 1 favours low predicted values, w = 0 high uncertainty (seed §7.4.2).
  const History h = MakeHistory(12);
  EgoSettings local = Settings(1), global = Settings(1);
  local.w = 1.0;
  global.w = 0.0;
  const ProposedPoint a = ProposeBatch(h, local, 2).points.front();
  const ProposedPoint b = ProposeBatch(h, global, 2).points.front();
  EXPECT_LT(a.mean[0], b.mean[0]);
  EXPECT_GT(b.sd[0], a.sd[0]);
}

TEST(ProposeBatch, GaUpdatingProposesTheSurrogateMinimum) {
  const History h = MakeHistory(20);
  EgoSettings s = Settings(4);
  s.variant = InfillVariant::kGaUpdating;
  const Proposal p = ProposeBatch(h, s, 6);
  ASSERT_EQ(p.points.size(), 4u);
  // criterion = y_min - y_hat; the first member has the lowest prediction of the batch and of a
  // grid of the square.
  const double first = p.points.front().mean[0];
  EXPECT_NEAR(p.points.front().criterion, p.best_values[0] - first, 1e-12);
  for (const auto& pt : p.points) EXPECT_LE(first, pt.mean[0]);
  double grid_min = std::numeric_limits<double>::infinity();
  auto model = RebuildSurrogate(p.objective_models[0], h.x, h.objectives.col(0));
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j)
      grid_min = std::min(grid_min, model->Predict(Eigen::Vector2d(i / 40.0, j / 40.0)));
  EXPECT_LE(first, grid_min + 1e-9);
  EXPECT_GE(MinPairDistance(p), s.distinctness.min_distance);
}

TEST(ProposeBatch, BelieverFillsBatchWithDistinctDesigns) {
  const History h = MakeHistory(12);
  EgoSettings s = Settings(6);
  s.batch_method = BatchMethod::kBeliever;
  const Proposal p = ProposeBatch(h, s, 10);
  ASSERT_EQ(p.points.size(), 6u);
  EXPECT_EQ(p.points[0].source, PointSource::kLocalMaximum);
  int believed = 0;
  for (const auto& pt : p.points) believed += pt.source == PointSource::kBeliever;
  EXPECT_GE(believed, 1);
  EXPECT_GE(p.believer_updates, 1);
  EXPECT_GE(MinPairDistance(p), s.distinctness.min_distance);
}

TEST(ProposeBatch, RecordedModelsRebuildBitForBit) {
  const History h = MakeHistory(12);
  const Proposal p = ProposeBatch(h, Settings(3), 12);
  Eigen::MatrixXd X(static_cast<Eigen::Index>(p.fit_rows.size()), 2);
  Eigen::VectorXd y(X.rows());
  for (std::size_t i = 0; i < p.fit_rows.size(); ++i) {
    X.row(static_cast<Eigen::Index>(i)) = h.x.row(p.fit_rows[i]);
    y[static_cast<Eigen::Index>(i)] = h.objectives(p.fit_rows[i], 0);
  }
  auto model = RebuildSurrogate(p.objective_models[0], X, y);
  for (const auto& pt : p.points) {
    EXPECT_EQ(model->Predict(pt.x), pt.mean[0]);
    EXPECT_EQ(std::sqrt(std::max(0.0, model->PredictVariance(pt.x))), pt.sd[0]);
  }
}

// Expensive constraint g(x) = 0.45 - x1 <= 0 (feasible for x1 >= 0.45), or g = 0.97 - x0 x1,
// feasible only in the corner x0, x1 >= 0.97 where no stratum center of a 16-point Latin
// hypercube lies.
History ConstrainedHistory(int n, bool none_feasible) {
  History h;
  const Eigen::MatrixXd X = OptimalLatinHypercube(n, 2, 21).points;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::VectorXd x = X.row(i).transpose();
    const double g = none_feasible ? 0.97 - x[0] * x[1] : 0.45 - x[1];
    h.Append(x, Eigen::VectorXd::Constant(1, TestFunction(x)), Eigen::VectorXd::Constant(1, g),
             false);
  }
  return h;
}

TEST(ProposeBatch, ExpensiveConstraintsEnterThroughProbabilityOfFeasibility) {
  const History h = ConstrainedHistory(16, false);
  const Proposal p = ProposeBatch(h, Settings(4), 13);
  ASSERT_EQ(p.points.size(), 4u);
  ASSERT_EQ(p.constraint_models.size(), 1u);
  // y_min is the best feasible value, not the best value.
  double best_feasible = std::numeric_limits<double>::infinity();
  for (int i = 0; i < h.Size(); ++i)
    if (h.constraints(i, 0) <= 0.0) best_feasible = std::min(best_feasible, h.objectives(i, 0));
  EXPECT_EQ(p.best_values[0], best_feasible);
  const ProposedPoint& first = p.points.front();
  EXPECT_GT(first.probability_feasible, 0.5);
  EXPECT_NEAR(first.probability_feasible,
              ProbabilityOfFeasibility(first.constraint_mean[0], first.constraint_sd[0]), 1e-15);
  EXPECT_NEAR(first.criterion,
              WeightedExpectedImprovement(first.mean[0], first.sd[0], p.best_values[0], 0.5) *
                  first.probability_feasible,
              1e-15);
}

TEST(ProposeBatch, WithoutFeasibleDesignsTheCriterionIsProbabilityOfFeasibility) {
  const History h = ConstrainedHistory(16, true);
  const Proposal p = ProposeBatch(h, Settings(2), 14);
  ASSERT_FALSE(p.points.empty());
  EXPECT_EQ(p.best_rows[0], -1);
  EXPECT_TRUE(std::isnan(p.best_values[0]));
  EXPECT_EQ(p.points.front().source, PointSource::kLocalMaximum);
  EXPECT_NEAR(p.points.front().criterion, p.points.front().probability_feasible, 1e-15);
  // Heads for the feasible corner.
  EXPECT_GT(p.points.front().x[0], 0.9);
  EXPECT_GT(p.points.front().x[1], 0.9);
}

TEST(ProposeBatch, RejectsInvalidInput) {
  History h = MakeHistory(5);
  EgoSettings s = Settings(2);
  s.distinctness.min_distance = 0.0;
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("min_distance"), std::string::npos);
  EXPECT_THROW(ProposeBatch(h, s, 1), InputError);
  h.x(0, 0) = 1.5;
  EXPECT_THROW(ProposeBatch(h, Settings(2), 1), InputError);
  EgoSettings rbf = Settings(2);
  rbf.surrogate = "rbf";  // no prediction variance: only ga-updating can use it
  EXPECT_FALSE(rbf.IsValid(&why));
  EXPECT_NE(why.find("EgoSettings.surrogate = 'rbf': "), std::string::npos) << why;
  rbf.variant = InfillVariant::kGaUpdating;
  EXPECT_TRUE(rbf.IsValid(&why)) << why;
  History two = MakeHistory(5);
  two.objectives.conservativeResize(Eigen::NoChange, 2);
  EXPECT_THROW(ProposeBatch(two, Settings(2), 1), InputError);
}

}  // namespace
}  // namespace rotorstudy::sbo
