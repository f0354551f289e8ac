// Cheap-constraint screening and distinctness of batch members; see batch_selection.h.
#include "engine/sbo/ego/batch_selection.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::sbo {

DistinctPredicate CoordinateTolerancePredicate(std::vector<double> unit_tolerances) {
  if (unit_tolerances.empty()) throw InputError("distinctness: no coordinate tolerances given");
  for (std::size_t k = 0; k < unit_tolerances.size(); ++k)
    if (!(unit_tolerances[k] > 0.0))
      throw InputError(OptionMessage(fmt::format("CoordinateTolerancePredicate.tolerances[{}]", k),
                                     OptionValue(unit_tolerances[k]), "must be > 0"));
  return [tol = std::move(unit_tolerances)](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    for (std::size_t k = 0; k < tol.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      if (std::abs(a[i] - b[i]) >= tol[k]) return true;
    }
    return false;
  };
}

namespace {

double MarginViolation(const Eigen::VectorXd& g) {
  double v = 0.0;
  for (Eigen::Index k = 0; k < g.size(); ++k) {
    if (std::isnan(g[k]))
      v += 1.0;
    else if (g[k] > 0.0)
      v += g[k];
  }
  return v;
}

}  // namespace

double CheapConstraints::Violation(const Eigen::VectorXd& x) const {
  double v = margins ? MarginViolation(margins(x)) : 0.0;
  if (screen && !screen(x)) v += 1.0;
  return v;
}

double CheapConstraints::SearchViolation(const Eigen::VectorXd& x) const {
  if (!search_margins) return Violation(x);
  double v = MarginViolation(search_margins(x));
  if (screen && !screen(x)) v += 1.0;
  return v;
}

BatchSelector::BatchSelector(const History& history, DistinctnessRule rule, CheapConstraints cheap)
    : history_(history), rule_(std::move(rule)), cheap_(std::move(cheap)) {}

bool BatchSelector::Acceptable(const Eigen::VectorXd& x) {
  // Distinctness first: it is arithmetic, the cheap constraints may run a structural analysis.
  const double failed_radius = std::max(rule_.min_distance, rule_.failed_min_distance);
  for (int i = 0; i < history_.Size(); ++i) {
    const bool failed = history_.failed[static_cast<std::size_t>(i)];
    const double r = failed ? failed_radius : rule_.min_distance;
    bool same = (history_.x.row(i).transpose() - x).norm() < r;
    if (!same && rule_.distinct) same = !rule_.distinct(x, history_.x.row(i).transpose());
    if (same) {
      ++(failed ? rejected_failed_ : rejected_evaluated_);
      return false;
    }
  }
  for (const Eigen::VectorXd& q : accepted_) {
    if ((q - x).norm() < rule_.min_distance || (rule_.distinct && !rule_.distinct(x, q))) {
      ++rejected_batch_;
      return false;
    }
  }
  // The cheap constraints are pure in x, and the kriging believer asks about the same
  // candidates after every update: each design is analysed once.
  const std::vector<double> key(x.data(), x.data() + x.size());
  auto known = cheap_feasible_.find(key);
  if (known == cheap_feasible_.end())
    known = cheap_feasible_.emplace(key, !(cheap_.Violation(x) > 0.0)).first;
  if (!known->second) {
    ++rejected_cheap_;
    return false;
  }
  return true;
}

double BatchSelector::NearestDistance(const Eigen::VectorXd& x) const {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < history_.Size(); ++i)
    best = std::min(best, (history_.x.row(i).transpose() - x).norm());
  for (const Eigen::VectorXd& q : accepted_) best = std::min(best, (q - x).norm());
  return best;
}

std::string BatchSelector::RejectionSummary() const {
  return fmt::format(
      "candidates rejected: {} by cheap constraints, {} near an evaluated design, {} near a failed "
      "design, {} near a batch member",
      rejected_cheap_, rejected_evaluated_, rejected_failed_, rejected_batch_);
}

}  // namespace rotorstudy::sbo
