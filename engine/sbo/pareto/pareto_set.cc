// Pareto-set analysis of recorded evaluations and reference-point rules; see pareto_set.h.
#include "engine/sbo/pareto/pareto_set.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/sbo/pareto/hypervolume.h"
#include "engine/sbo/pareto/pareto.h"

namespace rotorstudy::sbo {

const char* ToString(ReferenceRule rule) {
  switch (rule) {
    case ReferenceRule::kExplicit:
      return "explicit";
    case ReferenceRule::kNadirMargin:
      return "nadir-margin";
    case ReferenceRule::kSpec:
      return "spec";
    case ReferenceRule::kEgoRun:
      return "ego-run";
  }
  return "unknown";
}

ParetoSet AnalyzePareto(const Eigen::MatrixXd& F, const Eigen::VectorXd& reference,
                        const std::vector<bool>& usable) {
  ParetoSet set;
  set.reference = reference;
  set.ranks = ParetoRanks(F, usable);
  for (std::size_t i = 0; i < set.ranks.size(); ++i)
    if (set.ranks[i] == 1) set.members.push_back(static_cast<int>(i));
  Eigen::MatrixXd front(static_cast<Eigen::Index>(set.members.size()), F.cols());
  for (std::size_t i = 0; i < set.members.size(); ++i)
    front.row(static_cast<Eigen::Index>(i)) = F.row(set.members[i]);
  set.hypervolume = Hypervolume(front, reference);
  set.contributions = HypervolumeContributions(front, reference);
  set.crowding = CrowdingDistances(F, set.members);
  return set;
}

Eigen::VectorXd NadirReference(const Eigen::MatrixXd& F, double margin,
                               const std::vector<bool>& usable) {
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw InputError(
        OptionMessage("NadirReference.margin", OptionValue(margin), "must be finite and >= 0"));
  if (!usable.empty() && usable.size() != static_cast<std::size_t>(F.rows()))
    throw InputError(fmt::format("pareto reference: usable has {} entries for {} rows",
                                 usable.size(), F.rows()));
  Eigen::VectorXd worst = Eigen::VectorXd::Constant(F.cols(), -INFINITY);
  Eigen::VectorXd best = Eigen::VectorXd::Constant(F.cols(), INFINITY);
  bool any = false;
  for (Eigen::Index i = 0; i < F.rows(); ++i) {
    if (!F.row(i).allFinite() || (!usable.empty() && !usable[static_cast<std::size_t>(i)]))
      continue;
    any = true;
    worst = worst.cwiseMax(F.row(i).transpose());
    best = best.cwiseMin(F.row(i).transpose());
  }
  if (!any) throw InputError("pareto reference: no usable row to take the nadir from");
  Eigen::VectorXd r(F.cols());
  for (Eigen::Index k = 0; k < F.cols(); ++k) {
    const double range = worst[k] - best[k];
    r[k] = worst[k] + margin * (range > 0.0 ? range : std::max(1.0, std::abs(worst[k])));
  }
  return r;
}

}  // namespace rotorstudy::sbo
