// Multi-objective EGO step by expected hypervolume improvement with a kriging-believer batch;
// see ehvi_batch.h.
#include "engine/sbo/ego/ehvi_batch.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/seed.h"
#include "engine/sbo/ego/ego_models.h"
#include "engine/sbo/ego/ehvi.h"
#include "engine/sbo/ego/iteration_decisions.h"
#include "engine/sbo/ego/weif.h"
#include "engine/sbo/pareto/pareto.h"
#include "engine/sbo/pareto/pareto_set.h"

namespace rotorstudy::sbo {

bool EhviEgoSettings::IsValid(std::string* why) const {
  const OptionCheck check("EhviEgoSettings", why);
  if (!ego.IsValid(why)) return false;
  if (max_boxes < 1) return check.Fail("max_boxes", max_boxes, "must be >= 1");
  if (monte_carlo_samples < 1) {
    return check.Fail("monte_carlo_samples", monte_carlo_samples, "must be >= 1");
  }
  return true;
}

namespace {

using Surrogates = std::vector<std::shared_ptr<const Surrogate>>;

// EHVI * prod_k P(G_k <= tol) under a set of models and a front; the probability alone when
// there is no reference.
class EhviCriterion {
 public:
  EhviCriterion(Surrogates objectives, Surrogates constraints, const Eigen::MatrixXd& front,
                const Eigen::VectorXd& reference, double tolerance, const EhviEgoSettings& s,
                const Eigen::MatrixXd* normals)
      : objectives_(std::move(objectives)),
        constraints_(std::move(constraints)),
        tolerance_(tolerance),
        front_(front),
        reference_(reference),
        normals_(normals) {
    if (reference_.size() > 0 && reference_.allFinite()) {
      boxes_.emplace(front, reference);
      if (boxes_->NumBoxes() > s.max_boxes) {
        front_ = boxes_->Front();
        boxes_.reset();
        use_monte_carlo_ = true;
      }
    }
  }

  bool HasReference() const { return boxes_.has_value() || use_monte_carlo_; }
  bool MonteCarlo() const { return use_monte_carlo_; }
  int NumBoxes() const { return boxes_ ? boxes_->NumBoxes() : 0; }

  double operator()(const Eigen::VectorXd& x) const {
    double p = 1.0;
    for (const auto& c : constraints_) {
      const double g = c->Predict(x);
      const double s = c->HasVariance() ? std::sqrt(std::max(0.0, c->PredictVariance(x))) : 0.0;
      p *= ProbabilityOfFeasibility(g - tolerance_, s);
    }
    if (!HasReference()) return p;
    if (!(p > 0.0)) return 0.0;
    const auto m = static_cast<Eigen::Index>(objectives_.size());
    Eigen::VectorXd mean(m), sd(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Surrogate& f = *objectives_[static_cast<std::size_t>(i)];
      mean[i] = f.Predict(x);
      sd[i] = std::sqrt(std::max(0.0, f.PredictVariance(x)));
    }
    const double e = use_monte_carlo_ ? MonteCarloExpectedHypervolumeImprovement(
                                            front_, reference_, mean, sd, *normals_)
                                      : boxes_->Expected(mean, sd);
    return e * p;
  }

 private:
  Surrogates objectives_, constraints_;
  double tolerance_;
  Eigen::MatrixXd front_;
  Eigen::VectorXd reference_;
  const Eigen::MatrixXd* normals_;
  std::optional<NonDominatedBoxes> boxes_;
  bool use_monte_carlo_ = false;
};

}  // namespace

Proposal ProposeEhviBatch(const History& history, const EhviEgoSettings& settings,
                          std::uint64_t seed) {
  std::string why;
  if (!settings.IsValid(&why)) throw InputError(why);
  const int m = RequireMultiObjectiveHistory(history, "ehvi");
  const EgoSettings& s = settings.ego;
  const int d = history.Dimension();
  const int np = s.batch_size;
  const double tol = s.feasibility_tolerance;
  Proposal p;
  BatchSelector selector(history, s.distinctness, s.cheap);
  EgoModels models;
  Eigen::MatrixXd pool;
  if (!StartProposal(history, s, seed, m, &selector, &models, &pool, &p)) return p;
  p.max_criterion = std::numeric_limits<double>::quiet_NaN();
  p.max_criteria = Eigen::VectorXd::Constant(1, p.max_criterion);
  p.max_expected_improvements = p.max_criteria;
  // The original models describe every point (EI, mean, sd per objective; P(feasible)).
  const InfillModel original(models.objectives, models.constraints, p.best_values,
                             InfillVariant::kEi, 0.5, tol, s.ga_penalty, ScalesFromData(models));
  const PointFunction violation = CheapSearchViolation(s);

  Eigen::MatrixXd front = FeasibleObjectives(history, 0, history.Size(), tol);
  Eigen::VectorXd reference = settings.reference;
  if (reference.size() != m || !reference.allFinite()) {
    reference = front.rows() > 0
                    ? NadirReference(front, 0.1)
                    : Eigen::VectorXd::Constant(m, std::numeric_limits<double>::quiet_NaN());
    p.notes.push_back(
        reference.allFinite()
            ? fmt::format("ehvi reference: nadir of the feasible evaluations + 10 % of the range")
            : std::string("no feasible evaluation yet: the criterion is the probability of "
                          "feasibility"));
  }
  if (reference.allFinite() && front.rows() > 0 && settings.extend_reference) {
    bool inside = false;
    for (Eigen::Index r = 0; r < front.rows() && !inside; ++r)
      inside = (front.row(r).array() < reference.transpose().array()).all();
    if (!inside) {
      // Nothing feasible dominates the reference: the EHVI would be the product of the
      // objectives' EIs over the reference, which vanishes (to the last bit) far from it. The
      // criterion takes the reference out to the nadir of the non-dominated feasible
      // evaluations (+ 10 % of their range) until an evaluation enters the reference box.
      const std::vector<int> nd = NonDominatedIndices(front);
      Eigen::MatrixXd F(static_cast<Eigen::Index>(nd.size()), m);
      for (std::size_t j = 0; j < nd.size(); ++j)
        F.row(static_cast<Eigen::Index>(j)) = front.row(nd[j]);
      reference = reference.cwiseMax(NadirReference(F, 0.1));
      p.notes.push_back(
          "no feasible evaluation dominates the reference point: the ehvi reference is extended to "
          "the nadir of the non-dominated feasible evaluations + 10 % of their range");
    }
  }
  const Eigen::MatrixXd normals =
      StandardNormalDraws(settings.monte_carlo_samples, m, DeriveSeed(seed, "ego-ehvi-mc"));

  // The data and models the believer grows.
  Eigen::MatrixXd X = models.X, Y = models.Y, G = models.G;
  Surrogates f = models.objectives, g = models.constraints;
  std::vector<nlohmann::json> f_desc, g_desc;
  for (const auto& o : f) f_desc.push_back(o->Describe());
  for (const auto& c : g) g_desc.push_back(c->Describe());
  Eigen::MatrixXd evaluated = history.x;

  SearchOutcome initial;  // the first search, whose pool and maxima the believer re-scores
  bool first = true;
  while (static_cast<int>(p.points.size()) < np) {
    const EhviCriterion criterion(f, g, front, reference, tol, settings, &normals);
    if (first && criterion.MonteCarlo())
      p.notes.push_back(
          fmt::format("ehvi by Monte Carlo ({} draws): the decomposition exceeds "
                      "{} boxes",
                      settings.monte_carlo_samples, settings.max_boxes));
    const PointFunction fn = [&criterion](const Eigen::VectorXd& x) { return criterion(x); };
    if (!first && !settings.believer_full_search) {
      // The believer's cheap step (as FillByBeliever, propose.cc): re-score the first search's
      // best pool points and maxima under the updated models, polish the best acceptable ones.
      std::vector<SearchPoint> candidates;
      const int rescore =
          std::min<int>(s.search.believer_rescore, static_cast<int>(initial.pool.size()));
      for (int i = 0; i < rescore; ++i)
        candidates.push_back(initial.pool[static_cast<std::size_t>(i)]);
      candidates.insert(candidates.end(), initial.maxima.begin(), initial.maxima.end());
      for (SearchPoint& c : candidates) {
        const double v = c.violation > 0.0 ? 0.0 : fn(c.x);
        c.value = std::isfinite(v) ? v : 0.0;
        ++p.criterion_evaluations;
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [&](const SearchPoint& a, const SearchPoint& b) {
                         return initial.penalty.Apply(a.value, a.violation) >
                                initial.penalty.Apply(b.value, b.violation);
                       });
      SearchPoint best;
      bool found = false;
      int polished = 0;
      for (const SearchPoint& c : candidates) {
        if (!(c.value > 0.0) || c.violation > 0.0) break;
        if (!selector.Acceptable(c.x)) continue;
        if (!found) {
          best = c;
          found = true;
        }
        if (polished >= s.search.believer_starts) break;
        ++polished;
        const SearchPoint q = PolishMaximum(fn, violation, initial.penalty, c.x,
                                            InitialStep(c.x, evaluated, s.search), s.search,
                                            &p.criterion_evaluations);
        if (q.violation == 0.0 && q.value > best.value && selector.Acceptable(q.x)) best = q;
      }
      if (!found) break;
      selector.Accept(best.x);
      p.points.push_back(DescribePoint(&original, best.x, PointSource::kBeliever, best.value));
    } else {
      const SearchOutcome so =
          SearchMaxima(fn, violation, pool, evaluated, s.search.LocalStarts(np),
                       s.search.StartSpacing(d), s.distinctness.min_distance, s.search);
      p.criterion_evaluations += so.evaluations;
      p.local_starts += so.starts;
      if (first) {
        p.local_maxima = static_cast<int>(so.maxima.size());
        for (const auto* list : {&so.maxima, &so.pool})
          for (const SearchPoint& q : *list)
            if (q.violation == 0.0 && !(p.max_criterion >= q.value)) p.max_criterion = q.value;
        p.max_expected_improvement = p.max_criterion;
        p.max_criteria[0] = p.max_criterion;
        p.max_expected_improvements[0] = p.max_criterion;
      }
      std::vector<SearchPoint> candidates = so.maxima;
      candidates.insert(candidates.end(), so.pool.begin(), so.pool.end());
      const SearchPoint* chosen = nullptr;
      PointSource source = first ? PointSource::kLocalMaximum : PointSource::kBeliever;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const SearchPoint& c = candidates[i];
        if (c.violation > 0.0 || !(c.value > 0.0)) continue;
        if (!selector.Acceptable(c.x)) continue;
        chosen = &c;
        if (first && i >= so.maxima.size()) source = PointSource::kPool;
        break;
      }
      if (!chosen) break;
      selector.Accept(chosen->x);
      p.points.push_back(DescribePoint(&original, chosen->x, source, chosen->value));
      if (!s.kriging_believer) {
        // The rest of the batch from this search, by the original criterion.
        for (const SearchPoint& c : candidates) {
          if (static_cast<int>(p.points.size()) >= np) break;
          if (c.violation > 0.0 || !(c.value > 0.0) || !selector.Acceptable(c.x)) continue;
          selector.Accept(c.x);
          p.points.push_back(DescribePoint(&original, c.x, PointSource::kPool, c.value));
        }
        break;
      }
      if (first) initial = so;
    }
    const Eigen::VectorXd x = p.points.back().x;
    first = false;
    if (static_cast<int>(p.points.size()) >= np) break;
    // Kriging believer: x joins the data at its predicted values, same hyperparameters.
    Eigen::VectorXd y_hat(m), g_hat(static_cast<Eigen::Index>(g.size()));
    for (int i = 0; i < m; ++i) y_hat[i] = f[static_cast<std::size_t>(i)]->Predict(x);
    bool feasible = true;
    for (std::size_t k = 0; k < g.size(); ++k) {
      g_hat[static_cast<Eigen::Index>(k)] = g[k]->Predict(x);
      if (!(g_hat[static_cast<Eigen::Index>(k)] <= tol)) feasible = false;
    }
    X.conservativeResize(X.rows() + 1, Eigen::NoChange);
    X.row(X.rows() - 1) = x.transpose();
    Y.conservativeResize(Y.rows() + 1, Eigen::NoChange);
    Y.row(Y.rows() - 1) = y_hat.transpose();
    G.conservativeResize(G.rows() + 1, Eigen::NoChange);
    if (G.cols() > 0) G.row(G.rows() - 1) = g_hat.transpose();
    evaluated.conservativeResize(evaluated.rows() + 1, Eigen::NoChange);
    evaluated.row(evaluated.rows() - 1) = x.transpose();
    if (feasible) {
      front.conservativeResize(front.rows() + 1, m);
      front.row(front.rows() - 1) = y_hat.transpose();
    }
    try {
      for (int i = 0; i < m; ++i)
        f[static_cast<std::size_t>(i)] =
            RebuildSurrogate(f_desc[static_cast<std::size_t>(i)], X, Y.col(i));
      for (std::size_t k = 0; k < g.size(); ++k)
        g[k] = RebuildSurrogate(g_desc[k], X, G.col(static_cast<Eigen::Index>(k)));
    } catch (const Error& e) {
      p.notes.push_back(fmt::format("kriging believer stopped: {}", e.what()));
      break;
    }
    ++p.believer_updates;
  }
  p.notes.push_back(fmt::format(
      "ehvi of a front of {} feasible evaluation(s), reference ({})",
      FeasibleObjectives(history, 0, history.Size(), tol).rows(),
      fmt::join(std::vector<double>(reference.data(), reference.data() + reference.size()), ", ")));
  if (static_cast<int>(p.points.size()) < np) FillSpaceFilling(pool, np, &original, &selector, &p);
  FinishProposal(np, selector, &p);
  return p;
}

}  // namespace rotorstudy::sbo
