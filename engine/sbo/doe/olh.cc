// Optimal Latin hypercubes by the enhanced stochastic evolutionary algorithm; see olh.h.
// Algorithm: Jin, Chen & Sudjianto (2005) (inner loop of element exchanges with threshold
// acceptance, outer loop of threshold control in an improving and an exploration process) with the
// phi_p criterion of Morris & Mitchell (1995) updated incrementally (PhiPTracker).
#include "engine/sbo/doe/olh.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/seed.h"
#include "engine/sbo/doe/phi_p_tracker.h"

namespace rotorstudy::sbo {

namespace {

// Threshold control constants of Jin et al. (2005), their recommended values.
constexpr double kAlpha1 = 0.8;            // improving: decrease (or increase by 1/kAlpha1)
constexpr double kAlpha2 = 0.9;            // exploring: slow decrease
constexpr double kAlpha3 = 0.7;            // exploring: fast increase (divide by kAlpha3)
constexpr double kBeta1 = 0.1;             // acceptance ratio that counts as "accepting"
constexpr double kExploreLowRatio = 0.1;   // exploring: below, warm up
constexpr double kExploreHighRatio = 0.8;  // exploring: above, cool down
constexpr int kMaxAutoExchanges = 50;      // J = min(50, n_e / 5)
constexpr int kMaxAutoInner = 100;         // M = min(100, 2 n_e d / J)

// The search state of one column: pool[i] for i < movable is the stratum coordinate (s + 1/2, in
// stratum units) of movable row i; entries beyond are allowed strata no movable row uses (holes).
struct ColumnPool {
  std::vector<double> values;
  long long exchanges = 0;  // distinct element exchanges: C(r, 2) + r * holes
};

struct Move {
  int lo = 0;  // pool index of a movable row
  int hi = 0;  // pool index > lo: another movable row (swap) or a hole (move into it)
  bool operator==(const Move& other) const { return lo == other.lo && hi == other.hi; }
};

void ThrowIfInvalid(const OlhOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("OLH options: " + why);
}

// Runs ESE on the movable rows of `tracker` (stratum units), leaving the best design in it.
OlhSummary RunEse(PhiPTracker& tracker, std::vector<ColumnPool>& pools, const OlhOptions& options,
                  Rng& rng) {
  OlhSummary summary;
  const int first = tracker.first_movable();
  const int r = tracker.rows() - first;
  const int d = tracker.cols();
  long long total_exchanges = 0;
  for (const auto& pool : pools) total_exchanges += pool.exchanges;
  if (total_exchanges == 0) {
    summary.termination = OlhTermination::kNothingToOptimize;
    summary.message = "no element exchange exists; the design is the starting design";
    return summary;
  }
  const double mean_exchanges = static_cast<double>(total_exchanges) / d;
  const int j_auto = static_cast<int>(
      std::clamp(mean_exchanges / 5.0, 1.0, static_cast<double>(kMaxAutoExchanges)));
  const int j_steps = options.exchanges_per_step > 0 ? options.exchanges_per_step : j_auto;
  const int m_auto = static_cast<int>(
      std::clamp(2.0 * mean_exchanges * d / j_steps, 1.0, static_cast<double>(kMaxAutoInner)));
  const int m_inner = options.inner_iterations > 0 ? options.inner_iterations : m_auto;
  summary.inner_iterations = m_inner;
  summary.exchanges_per_step = j_steps;

  const long long row_pairs = static_cast<long long>(r) * (r - 1) / 2;
  double phi = tracker.PhiP();
  double best_phi = phi;
  Eigen::MatrixXd best = tracker.points().bottomRows(r);
  double threshold = options.initial_threshold_factor * phi;
  bool warming = false;
  int stalled = 0;
  int column = -1;
  std::vector<Move> candidates;
  candidates.reserve(static_cast<std::size_t>(j_steps));

  summary.termination = OlhTermination::kMaxOuterIterations;
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    const double old_best = best_phi;
    int accepted = 0;
    int improved = 0;
    for (int inner = 0; inner < m_inner; ++inner) {
      // Columns in turn (Jin et al.: column i mod d), skipping those without any exchange.
      do {
        column = (column + 1) % d;
      } while (pools[column].exchanges == 0);
      ColumnPool& pool = pools[column];
      const long long holes = static_cast<long long>(pool.values.size()) - r;
      const long long wanted = std::min<long long>(j_steps, pool.exchanges);

      // J distinct exchanges, uniform over the column's exchanges.
      candidates.clear();
      while (static_cast<long long>(candidates.size()) < wanted) {
        const auto e = static_cast<long long>(rng.UniformInt(pool.exchanges));
        Move move;
        if (e < row_pairs) {
          const int a = static_cast<int>(rng.UniformInt(r));
          int b = static_cast<int>(rng.UniformInt(r - 1));
          if (b >= a) ++b;
          move = {std::min(a, b), std::max(a, b)};
        } else {
          const long long h = e - row_pairs;
          move = {static_cast<int>(h / holes), r + static_cast<int>(h % holes)};
        }
        if (std::find(candidates.begin(), candidates.end(), move) == candidates.end()) {
          candidates.push_back(move);
        }
      }
      Move best_move;
      double best_try = std::numeric_limits<double>::infinity();
      for (const Move& move : candidates) {
        const double phi_try =
            move.hi < r ? tracker.PhiPAfterSwap(column, first + move.lo, first + move.hi)
                        : tracker.PhiPAfterSet(column, first + move.lo, pool.values[move.hi]);
        if (phi_try < best_try) {
          best_try = phi_try;
          best_move = move;
        }
      }
      summary.trial_moves += static_cast<long long>(candidates.size());

      // Threshold acceptance (Jin et al.): accept when f_try - f <= T_h * U(0, 1).
      if (best_try - phi <= threshold * rng.Uniform01()) {
        if (best_move.hi < r) {
          tracker.Swap(column, first + best_move.lo, first + best_move.hi);
        } else {
          tracker.Set(column, first + best_move.lo, pool.values[best_move.hi]);
        }
        std::swap(pool.values[best_move.lo], pool.values[best_move.hi]);
        phi = tracker.PhiP();
        ++accepted;
        if (phi < best_phi) {
          best_phi = phi;
          best = tracker.points().bottomRows(r);
          ++improved;
        }
      }
    }
    summary.accepted_moves += accepted;
    summary.improvements += improved;
    summary.outer_iterations = outer + 1;

    // Threshold control (Jin et al.). Improving process: lower T_h while many proposals are
    // accepted but not all improve the best, raise it when few are accepted. Exploration process:
    // raise T_h fast (1/kAlpha3) from an acceptance ratio below 0.1 until it exceeds 0.8, then
    // lower it slowly (kAlpha2) until the ratio falls below 0.1 again.
    const bool improving = old_best - best_phi > options.improvement_tolerance * old_best;
    const double ratio = static_cast<double>(accepted) / m_inner;
    if (improving) {
      if (ratio > kBeta1 && improved < accepted) {
        threshold *= kAlpha1;
      } else if (ratio <= kBeta1) {
        threshold /= kAlpha1;
      }
      stalled = 0;
    } else {
      if (ratio < kExploreLowRatio) {
        warming = true;
      } else if (ratio > kExploreHighRatio) {
        warming = false;
      }
      threshold = warming ? threshold / kAlpha3 : threshold * kAlpha2;
      ++stalled;
    }
    // Remove any rounding drift of the incremental distances (none on the integer lattice).
    tracker.Resync();
    phi = tracker.PhiP();
    if (options.max_stalled_outer_iterations > 0 &&
        stalled >= options.max_stalled_outer_iterations) {
      summary.termination = OlhTermination::kStalled;
      break;
    }
  }
  summary.final_threshold = threshold;
  summary.message =
      summary.termination == OlhTermination::kStalled
          ? fmt::format("stopped after {} outer iterations without improvement", stalled)
          : fmt::format("ran {} outer iterations", summary.outer_iterations);
  for (int i = 0; i < r; ++i) {
    for (int k = 0; k < d; ++k) tracker.Set(k, first + i, best(i, k));
  }
  return summary;
}

// Rows [first, n) of `grid` (stratum units, N strata) as unit-cube coordinates.
void CopyFromGrid(const Eigen::MatrixXd& grid, int first, int strata, Eigen::MatrixXd& points) {
  for (int k = 0; k < grid.cols(); ++k) {
    for (int i = first; i < grid.rows(); ++i) points(i, k) = grid(i, k) / strata;
  }
}

void FinishSummary(const Eigen::MatrixXd& points, double p, OlhSummary& summary) {
  summary.phi_p = PhiP(points, p);
  summary.min_distance = MinPairwiseDistance(points);
}

}  // namespace

bool OlhOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (!(p >= 1.0 && p <= 100.0))
    return fail(OptionMessage("OlhOptions.p", fmt::format("{}", p), "must be in [1, 100]"));
  if (max_outer_iterations < 0) {
    return fail(OptionMessage("OlhOptions.max_outer_iterations",
                              fmt::format("{}", max_outer_iterations), "must be >= 0"));
  }
  if (max_stalled_outer_iterations < 0) {
    return fail(OptionMessage("OlhOptions.max_stalled_outer_iterations",
                              fmt::format("{}", max_stalled_outer_iterations),
                              "must be >= 0 (0 = never stop early)"));
  }
  if (inner_iterations < 0) {
    return fail(OptionMessage("OlhOptions.inner_iterations", fmt::format("{}", inner_iterations),
                              "must be >= 0 (0 = automatic)"));
  }
  if (exchanges_per_step < 0) {
    return fail(OptionMessage("OlhOptions.exchanges_per_step",
                              fmt::format("{}", exchanges_per_step),
                              "must be >= 0 (0 = automatic)"));
  }
  if (!(initial_threshold_factor > 0.0 && std::isfinite(initial_threshold_factor))) {
    return fail(OptionMessage("OlhOptions.initial_threshold_factor",
                              fmt::format("{}", initial_threshold_factor),
                              "must be finite and > 0"));
  }
  if (!(improvement_tolerance >= 0.0 && improvement_tolerance < 1.0)) {
    return fail(OptionMessage("OlhOptions.improvement_tolerance",
                              fmt::format("{}", improvement_tolerance), "must be in [0, 1)"));
  }
  return true;
}

int StratumIndex(double u, int strata) {
  const double s = std::floor(u * strata);
  if (!(s >= 0.0)) return 0;
  return s >= strata ? strata - 1 : static_cast<int>(s);
}

double PhiP(const Eigen::MatrixXd& points, double p) {
  if (!(p > 0.0 && std::isfinite(p))) {
    throw InputError(OptionMessage("PhiP.p", OptionValue(p), "must be finite and > 0"));
  }
  const Eigen::Index n = points.rows();
  if (n < 2) return 0.0;
  const Eigen::MatrixXd xt = points.transpose();  // columns are points: contiguous
  std::vector<double> d2;
  d2.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
  double min_d2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      d2.push_back((xt.col(i) - xt.col(j)).squaredNorm());
      min_d2 = std::min(min_d2, d2.back());
    }
  }
  if (min_d2 == 0.0) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (double v : d2) sum += PhiPTerm(v / min_d2, p);
  return std::pow(sum, 1.0 / p) / std::sqrt(min_d2);
}

double MinPairwiseDistance(const Eigen::MatrixXd& points) {
  const Eigen::Index n = points.rows();
  const Eigen::MatrixXd xt = points.transpose();
  double min_d2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      min_d2 = std::min(min_d2, (xt.col(i) - xt.col(j)).squaredNorm());
    }
  }
  return std::sqrt(min_d2);
}

namespace {

// Random centered Latin design in stratum units (values s + 1/2), drawing from `rng`.
Eigen::MatrixXd RandomGrid(int n, int d, Rng& rng) {
  Eigen::MatrixXd grid(n, d);
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < n; ++i) perm[i] = i;
    rng.Shuffle(perm);
    for (int i = 0; i < n; ++i) grid(i, k) = perm[i] + 0.5;
  }
  return grid;
}

void CheckSize(int n, int d, const char* what) {
  if (n < 1 || d < 1) {
    throw InputError(fmt::format("{}: n = {} and d = {} must both be >= 1", what, n, d));
  }
}

}  // namespace

Eigen::MatrixXd RandomLatinHypercube(int n, int d, std::uint64_t seed) {
  CheckSize(n, d, "RandomLatinHypercube");
  Rng rng(seed);
  Eigen::MatrixXd points(n, d);
  CopyFromGrid(RandomGrid(n, d, rng), 0, n, points);
  return points;
}

OlhDesign OptimalLatinHypercube(int n, int d, std::uint64_t seed, const OlhOptions& options) {
  CheckSize(n, d, "OptimalLatinHypercube");
  if (n > kMaxOlhPoints) {
    throw InputError(
        fmt::format("OptimalLatinHypercube: n = {} exceeds {} points", n, kMaxOlhPoints));
  }
  ThrowIfInvalid(options);
  Rng rng(seed);
  Eigen::MatrixXd grid = RandomGrid(n, d, rng);
  std::vector<ColumnPool> pools(static_cast<std::size_t>(d));
  for (int k = 0; k < d; ++k) {
    pools[k].values.assign(grid.col(k).data(), grid.col(k).data() + n);
    pools[k].exchanges = static_cast<long long>(n) * (n - 1) / 2;
  }
  OlhDesign design;
  design.points.resize(n, d);
  CopyFromGrid(grid, 0, n, design.points);
  const double initial_phi = PhiP(design.points, options.p);
  const double initial_min = MinPairwiseDistance(design.points);

  PhiPTracker tracker(std::move(grid), 0, options.p);
  design.summary = RunEse(tracker, pools, options, rng);
  CopyFromGrid(tracker.points(), 0, n, design.points);
  design.summary.initial_phi_p = initial_phi;
  design.summary.initial_min_distance = initial_min;
  FinishSummary(design.points, options.p, design.summary);
  return design;
}

OlhDesign AugmentLatinHypercube(const Eigen::MatrixXd& existing, int m, std::uint64_t seed,
                                const OlhOptions& options) {
  const int n0 = static_cast<int>(existing.rows());
  const int d = static_cast<int>(existing.cols());
  if (d < 1) throw InputError("AugmentLatinHypercube: the existing design has no columns");
  if (m < 0) {
    throw InputError(OptionMessage("AugmentLatinHypercube.m", OptionValue(m), "must be >= 0"));
  }
  if (static_cast<long long>(n0) + m > kMaxOlhPoints) {
    throw InputError(fmt::format("AugmentLatinHypercube: {} existing and {} new points exceed {}",
                                 n0, m, kMaxOlhPoints));
  }
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < n0; ++i) {
      const double u = existing(i, k);
      if (!(u >= 0.0 && u <= 1.0)) {
        throw InputError(fmt::format(
            "AugmentLatinHypercube: existing point {} coordinate {} = {} is outside [0, 1]", i, k,
            u));
      }
    }
  }
  ThrowIfInvalid(options);
  const int n = n0 + m;
  OlhDesign design;
  design.points.resize(n, d);
  design.points.topRows(n0) = existing;
  if (m == 0) {
    design.summary.termination = OlhTermination::kNothingToOptimize;
    design.summary.message = "no point to add";
    FinishSummary(design.points, options.p, design.summary);
    design.summary.initial_phi_p = design.summary.phi_p;
    design.summary.initial_min_distance = design.summary.min_distance;
    return design;
  }

  // Stratum units of the N-grid: existing points at u * N, new points at stratum centers s + 1/2.
  Rng rng(seed);
  Eigen::MatrixXd grid(n, d);
  grid.topRows(n0) = existing * static_cast<double>(n);
  std::vector<ColumnPool> pools(static_cast<std::size_t>(d));
  std::vector<char> occupied(static_cast<std::size_t>(n));
  std::vector<double> empty;
  for (int k = 0; k < d; ++k) {
    std::fill(occupied.begin(), occupied.end(), 0);
    for (int i = 0; i < n0; ++i) occupied[StratumIndex(existing(i, k), n)] = 1;
    empty.clear();
    for (int s = 0; s < n; ++s) {
      if (!occupied[s]) empty.push_back(s + 0.5);
    }
    // At most n0 strata are occupied, so at least m are empty.
    rng.Shuffle(empty);
    for (int i = 0; i < m; ++i) grid(n0 + i, k) = empty[i];
    const long long holes = static_cast<long long>(empty.size()) - m;
    pools[k].values = empty;
    pools[k].exchanges =
        static_cast<long long>(m) * (m - 1) / 2 + static_cast<long long>(m) * holes;
  }
  CopyFromGrid(grid, n0, n, design.points);
  const double initial_phi = PhiP(design.points, options.p);
  const double initial_min = MinPairwiseDistance(design.points);

  PhiPTracker tracker(std::move(grid), n0, options.p);
  design.summary = RunEse(tracker, pools, options, rng);
  CopyFromGrid(tracker.points(), n0, n, design.points);
  design.summary.initial_phi_p = initial_phi;
  design.summary.initial_min_distance = initial_min;
  FinishSummary(design.points, options.p, design.summary);
  return design;
}

}  // namespace rotorstudy::sbo
