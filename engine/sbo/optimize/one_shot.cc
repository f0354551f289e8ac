// One-shot optimization: DIRECT-L or a seeded multi-island GA on an exact penalty, then COBYLA.
#include "engine/sbo/optimize/one_shot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/seed.h"

namespace rotorstudy::sbo {

Constraint Constraint::AtMost(std::string name, ScalarFunction f, double upper, bool surrogate) {
  return {std::move(name),
          [f = std::move(f), upper](const Eigen::Ref<const Eigen::VectorXd>& x) {
            return f(x) - upper;
          },
          surrogate};
}

Constraint Constraint::AtLeast(std::string name, ScalarFunction f, double lower, bool surrogate) {
  return {std::move(name),
          [f = std::move(f), lower](const Eigen::Ref<const Eigen::VectorXd>& x) {
            return lower - f(x);
          },
          surrogate};
}

bool OneShotOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (global_max_evaluations < 1)
    return fail(OptionMessage("OneShotOptions.global_max_evaluations",
                              fmt::format("{}", global_max_evaluations), "must be >= 1"));
  if (islands < 1)
    return fail(
        OptionMessage("OneShotOptions.islands", fmt::format("{}", islands), "must be >= 1"));
  if (population < 5)
    return fail(
        OptionMessage("OneShotOptions.population", fmt::format("{}", population), "must be >= 5"));
  if (migration_interval < 1)
    return fail(OptionMessage("OneShotOptions.migration_interval",
                              fmt::format("{}", migration_interval), "must be >= 1"));
  if (local_max_evaluations < 0)
    return fail(OptionMessage("OneShotOptions.local_max_evaluations",
                              fmt::format("{}", local_max_evaluations), "must be >= 0"));
  if (!(penalty > 0.0))
    return fail(OptionMessage("OneShotOptions.penalty", fmt::format("{}", penalty), "must be > 0"));
  if (!(feasibility_tolerance >= 0.0))
    return fail(OptionMessage("OneShotOptions.feasibility_tolerance",
                              fmt::format("{}", feasibility_tolerance), "must be >= 0"));
  return true;
}

const char* ToString(OneShotTermination t) {
  switch (t) {
    case OneShotTermination::kNotRun:
      return "not_run";
    case OneShotTermination::kFeasible:
      return "feasible";
    case OneShotTermination::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

namespace {

struct Problem {
  const ScalarFunction* objective;
  const std::vector<Constraint>* constraints;
  double penalty;
  int evaluations = 0;

  double Penalized(const Eigen::Ref<const Eigen::VectorXd>& x) {
    ++evaluations;
    double v = (*objective)(x);
    for (const auto& c : *constraints) v += penalty * std::max(0.0, c.g(x));
    return std::isfinite(v) ? v : std::numeric_limits<double>::max();
  }
};

double PenalizedCallback(unsigned n, const double* x, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  return p->Penalized(Eigen::Map<const Eigen::VectorXd>(x, n));
}

// pagmo user-defined problem around the penalized objective (not thread-safe: runs in this
// thread only).
struct PagmoProblem {
  Problem* problem = nullptr;
  int dimension = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {problem->Penalized(Eigen::Map<const Eigen::VectorXd>(x.data(), dimension))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(static_cast<std::size_t>(dimension), 0.0),
            pagmo::vector_double(static_cast<std::size_t>(dimension), 1.0)};
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
};

struct LocalData {
  const ScalarFunction* objective;
  const Constraint* constraint;
  int* evaluations;
};

double LocalObjective(unsigned n, const double* x, double*, void* data) {
  auto* d = static_cast<LocalData*>(data);
  ++*d->evaluations;
  const double v = (*d->objective)(Eigen::Map<const Eigen::VectorXd>(x, n));
  return std::isfinite(v) ? v : std::numeric_limits<double>::max();
}

double LocalConstraint(unsigned n, const double* x, double*, void* data) {
  auto* d = static_cast<LocalData*>(data);
  return d->constraint->g(Eigen::Map<const Eigen::VectorXd>(x, n));
}

void Assess(const ScalarFunction& objective, const std::vector<Constraint>& constraints,
            double tolerance, const Eigen::VectorXd& x, double* f, std::vector<double>* g,
            double* violation) {
  *f = objective(x);
  g->clear();
  *violation = 0.0;
  for (const auto& c : constraints) {
    g->push_back(c.g(x));
    *violation += std::max(0.0, g->back() - tolerance);
  }
}

}  // namespace

OneShotResult OptimizeOneShot(const ScalarFunction& objective, int dimension,
                              const std::vector<Constraint>& constraints,
                              const OneShotOptions& options, std::uint64_t seed) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (dimension < 1)
    throw InputError(
        OptionMessage("OptimizeOneShot.dimension", OptionValue(dimension), "must be >= 1"));
  Problem problem{&objective, &constraints, options.penalty};
  Eigen::VectorXd x_global(dimension);
  OneShotResult r;
  if (options.method == GlobalMethod::kDirectL) {
    r.method = "direct-l";
    nlopt::opt opt(nlopt::GN_DIRECT_L, static_cast<unsigned>(dimension));
    opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(dimension), 0.0));
    opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(dimension), 1.0));
    opt.set_min_objective(PenalizedCallback, &problem);
    opt.set_maxeval(options.global_max_evaluations);
    std::vector<double> x(static_cast<std::size_t>(dimension), 0.5);
    double fx = 0.0;
    try {
      opt.optimize(x, fx);
    } catch (const std::exception&) {
      // DIRECT-L stopped on roundoff; x holds its best point.
    }
    x_global = Eigen::Map<const Eigen::VectorXd>(x.data(), dimension);
  } else {
    r.method = "island-ga";
    PagmoProblem udp{&problem, dimension};
    pagmo::problem prob(udp);
    const int generations_total =
        std::max(1, options.global_max_evaluations / (options.islands * options.population) - 1);
    std::vector<pagmo::population> pops;
    for (int i = 0; i < options.islands; ++i) {
      pops.emplace_back(
          prob, static_cast<pagmo::population::size_type>(options.population),
          static_cast<unsigned>(
              DeriveSeed(seed, "island-population", static_cast<std::uint64_t>(i)) & 0xffffffffu));
    }
    int done = 0;
    int epoch = 0;
    while (done < generations_total) {
      const int gens = std::min(options.migration_interval, generations_total - done);
      for (int i = 0; i < options.islands; ++i) {
        pagmo::sga algo(static_cast<unsigned>(gens), 0.9, 1.0, 0.02, 1.0, 2u, "sbx", "polynomial",
                        "tournament",
                        static_cast<unsigned>(
                            DeriveSeed(seed, "island-ga",
                                       static_cast<std::uint64_t>(epoch * options.islands + i)) &
                            0xffffffffu));
        pops[static_cast<std::size_t>(i)] = algo.evolve(pops[static_cast<std::size_t>(i)]);
      }
      // Ring migration: island i's best replaces island i+1's worst.
      if (options.islands > 1) {
        std::vector<std::pair<pagmo::vector_double, pagmo::vector_double>> best;
        for (const auto& p : pops)
          best.push_back({p.get_x()[p.best_idx()], p.get_f()[p.best_idx()]});
        for (int i = 0; i < options.islands; ++i) {
          auto& dst = pops[static_cast<std::size_t>((i + 1) % options.islands)];
          const auto& src = best[static_cast<std::size_t>(i)];
          dst.set_xf(dst.worst_idx(), src.first, src.second);
        }
      }
      done += gens;
      ++epoch;
    }
    double best_f = std::numeric_limits<double>::infinity();
    for (const auto& p : pops) {
      const auto idx = p.best_idx();
      if (p.get_f()[idx][0] < best_f) {
        best_f = p.get_f()[idx][0];
        x_global = Eigen::Map<const Eigen::VectorXd>(p.get_x()[idx].data(), dimension);
      }
    }
  }
  r.global_evaluations = problem.evaluations;

  double f_best = 0.0, viol_best = 0.0;
  std::vector<double> g_best;
  Assess(objective, constraints, options.feasibility_tolerance, x_global, &f_best, &g_best,
         &viol_best);
  Eigen::VectorXd x_best = x_global;
  if (options.local_max_evaluations > 0) {
    nlopt::opt local(nlopt::LN_COBYLA, static_cast<unsigned>(dimension));
    local.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(dimension), 0.0));
    local.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(dimension), 1.0));
    LocalData obj{&objective, nullptr, &r.local_evaluations};
    local.set_min_objective(LocalObjective, &obj);
    std::vector<LocalData> cdata;
    cdata.reserve(constraints.size());
    for (const auto& c : constraints) cdata.push_back({&objective, &c, &r.local_evaluations});
    for (auto& cd : cdata) local.add_inequality_constraint(LocalConstraint, &cd, 0.0);
    local.set_maxeval(options.local_max_evaluations);
    local.set_xtol_rel(options.local_tolerance);
    std::vector<double> x(x_global.data(), x_global.data() + dimension);
    double fx = 0.0;
    try {
      local.optimize(x, fx);
    } catch (const std::exception&) {
      // COBYLA stopped on roundoff; x holds its last point, assessed below.
    }
    const Eigen::VectorXd x_local = Eigen::Map<const Eigen::VectorXd>(x.data(), dimension);
    double f_local = 0.0, viol_local = 0.0;
    std::vector<double> g_local;
    Assess(objective, constraints, options.feasibility_tolerance, x_local, &f_local, &g_local,
           &viol_local);
    const bool better = (viol_local == 0.0 && (viol_best > 0.0 || f_local <= f_best)) ||
                        (viol_local > 0.0 && viol_best > 0.0 && viol_local < viol_best);
    if (better) {
      x_best = x_local;
      f_best = f_local;
      g_best = g_local;
      viol_best = viol_local;
    }
  }
  r.x = x_best;
  r.objective = f_best;
  r.constraint_values = g_best;
  r.feasible = viol_best == 0.0;
  r.termination = r.feasible ? OneShotTermination::kFeasible : OneShotTermination::kInfeasible;
  r.message = fmt::format("{}: {} global + {} local evaluations, objective {:.6g}{}", r.method,
                          r.global_evaluations, r.local_evaluations, r.objective,
                          r.feasible ? "" : fmt::format(", violation {:.3g}", viol_best));
  return r;
}

OneShotComparison CompareOneShot(const std::vector<OneShotCandidate>& candidates, int dimension,
                                 const OneShotOptions& options, std::uint64_t seed) {
  OneShotComparison c;
  const Eigen::Index m = static_cast<Eigen::Index>(candidates.size());
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& cand = candidates[static_cast<std::size_t>(i)];
    c.names.push_back(cand.name);
    c.optima.push_back(
        OptimizeOneShot(cand.objective, dimension, cand.constraints, options,
                        DeriveSeed(seed, "one-shot", static_cast<std::uint64_t>(i))));
  }
  c.predictions.resize(m, m);
  c.constraint_values.assign(static_cast<std::size_t>(m),
                             std::vector<std::vector<double>>(static_cast<std::size_t>(m)));
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::VectorXd& x = c.optima[static_cast<std::size_t>(i)].x;
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto& cand = candidates[static_cast<std::size_t>(j)];
      c.predictions(i, j) = cand.objective(x);
      for (const auto& g : cand.constraints)
        c.constraint_values[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].push_back(
            g.g(x));
    }
  }
  const double diag = std::sqrt(static_cast<double>(dimension));
  c.relative_distances.resize(m, m);
  double sum = 0.0;
  int pairs = 0;
  c.max_distance = 0.0;
  c.min_distance = m > 1 ? std::numeric_limits<double>::infinity() : 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const double dist =
          (c.optima[static_cast<std::size_t>(i)].x - c.optima[static_cast<std::size_t>(j)].x)
              .norm() /
          diag;
      c.relative_distances(i, j) = dist;
      if (j > i) {
        sum += dist;
        ++pairs;
        c.max_distance = std::max(c.max_distance, dist);
        c.min_distance = std::min(c.min_distance, dist);
      }
    }
  }
  c.mean_distance = pairs > 0 ? sum / pairs : 0.0;
  return c;
}

}  // namespace rotorstudy::sbo
