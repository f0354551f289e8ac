// Validation and derived views of an EGO history; see history.h.
#include "engine/sbo/ego/history.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::sbo {

void History::Validate() const {
  const Eigen::Index n = x.rows();
  if (x.cols() < 1) throw InputError("ego history: x has no columns (dimension must be >= 1)");
  if (objectives.cols() < 1) throw InputError("ego history: there is no objective column");
  if (objectives.rows() != n)
    throw InputError(
        fmt::format("ego history: {} objective rows for {} design points", objectives.rows(), n));
  if (constraints.cols() > 0 && constraints.rows() != n)
    throw InputError(
        fmt::format("ego history: {} constraint rows for {} design points", constraints.rows(), n));
  if (constraints.cols() == 0 && constraints.rows() != 0 && constraints.rows() != n)
    throw InputError(
        fmt::format("ego history: {} constraint rows for {} design points", constraints.rows(), n));
  if (failed.size() != static_cast<std::size_t>(n))
    throw InputError(
        fmt::format("ego history: {} failure flags for {} design points", failed.size(), n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < x.cols(); ++k)
      if (!std::isfinite(x(i, k)) || x(i, k) < 0.0 || x(i, k) > 1.0)
        throw InputError(fmt::format("ego history: x[{}][{}] = {} is not in the unit cube [0, 1]",
                                     i, k, x(i, k)));
}

void History::Append(const Eigen::VectorXd& x_row, const Eigen::VectorXd& objective_row,
                     const Eigen::VectorXd& constraint_row, bool failed_flag) {
  const Eigen::Index n = x.rows();
  if (n > 0 && (x_row.size() != x.cols() || objective_row.size() != objectives.cols() ||
                constraint_row.size() != constraints.cols()))
    throw InputError(
        fmt::format("ego history: appending a row of sizes {}/{}/{} to columns {}/{}/{}",
                    x_row.size(), objective_row.size(), constraint_row.size(), x.cols(),
                    objectives.cols(), constraints.cols()));
  x.conservativeResize(n + 1, x_row.size());
  x.row(n) = x_row.transpose();
  objectives.conservativeResize(n + 1, objective_row.size());
  objectives.row(n) = objective_row.transpose();
  constraints.conservativeResize(n + 1, constraint_row.size());
  if (constraint_row.size() > 0) constraints.row(n) = constraint_row.transpose();
  failed.push_back(failed_flag);
}

std::vector<bool> UsableRows(const History& history) {
  const auto n = static_cast<std::size_t>(history.Size());
  std::vector<bool> ok(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    ok[i] = !history.failed[i] && history.objectives.row(r).allFinite() &&
            (history.NumConstraints() == 0 || history.constraints.row(r).allFinite());
  }
  return ok;
}

std::vector<bool> FeasibleRows(const History& history, double tolerance) {
  std::vector<bool> ok = UsableRows(history);
  for (std::size_t i = 0; i < ok.size(); ++i) {
    if (!ok[i]) continue;
    for (int k = 0; k < history.NumConstraints(); ++k)
      if (!(history.constraints(static_cast<Eigen::Index>(i), k) <= tolerance)) ok[i] = false;
  }
  return ok;
}

BestPoint BestFeasible(const History& history, int objective, double tolerance) {
  if (objective < 0 || objective >= history.NumObjectives())
    throw InputError(fmt::format("ego history: objective {} outside 0..{}", objective,
                                 history.NumObjectives() - 1));
  const std::vector<bool> feasible = FeasibleRows(history, tolerance);
  BestPoint best;
  best.value = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < feasible.size(); ++i) {
    if (!feasible[i]) continue;
    const double v = history.objectives(static_cast<Eigen::Index>(i), objective);
    if (best.index < 0 || v < best.value) {
      best.index = static_cast<int>(i);
      best.value = v;
    }
  }
  return best;
}

History SelectObjective(const History& history, int objective) {
  if (objective < 0 || objective >= history.NumObjectives())
    throw InputError(fmt::format("ego history: objective {} outside 0..{}", objective,
                                 history.NumObjectives() - 1));
  History h = history;
  h.objectives = history.objectives.col(objective);
  return h;
}

History WeightedSumHistory(const History& history, const Eigen::VectorXd& weights,
                           const Eigen::VectorXd& baseline) {
  const int m = history.NumObjectives();
  if (weights.size() != m || baseline.size() != m)
    throw InputError(
        fmt::format("weighted sum: {} weights and {} baseline values for {} objectives",
                    weights.size(), baseline.size(), m));
  double sum = 0.0;
  for (int i = 0; i < m; ++i) {
    if (!(weights[i] >= 0.0 && weights[i] <= 1.0))
      throw InputError(OptionMessage(fmt::format("WeightedSum.weights[{}]", i),
                                     OptionValue(weights[i]), "must be in [0, 1]"));
    if (!std::isfinite(baseline[i]) || baseline[i] == 0.0)
      throw InputError(OptionMessage(fmt::format("WeightedSum.baseline[{}]", i),
                                     OptionValue(baseline[i]), "must be finite and nonzero"));
    sum += weights[i];
  }
  if (std::abs(sum - 1.0) > 1e-12)
    throw InputError(fmt::format("weighted sum: weights sum to {}, not 1", sum));
  History h = history;
  h.objectives.resize(history.Size(), 1);
  for (int r = 0; r < history.Size(); ++r) {
    double j = 0.0;
    for (int i = 0; i < m; ++i)
      if (weights[i] != 0.0) j += weights[i] * history.objectives(r, i) / baseline[i];
    h.objectives(r, 0) = j;
  }
  return h;
}

std::vector<double> WeightGrid(int points) {
  if (points < 2) {
    throw InputError(OptionMessage("WeightGrid.points", OptionValue(points), "must be >= 2"));
  }
  std::vector<double> w(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i)
    w[static_cast<std::size_t>(i)] = static_cast<double>(i) / static_cast<double>(points - 1);
  return w;
}

}  // namespace rotorstudy::sbo
