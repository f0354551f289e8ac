// Optimal Latin hypercube designs (OLH) in the unit hypercube: phi_p-optimal (near-maximin) Latin
// hypercubes built by the enhanced stochastic evolutionary algorithm (ESE) of Jin, Chen &
// Sudjianto (2005, J. Stat. Plan. Inference 134:268-287), and their augmentation by new points.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

namespace rotorstudy::sbo {

// Placement: every point sits at the center of its strata, x = (s + 1/2) / n for stratum s in
// 0..n-1 of each axis. Centering maximizes the maximin distance a Latin design can guarantee:
// any two points differ by at least 1/n in every coordinate, so their distance is >= sqrt(d) / n,
// whereas jittered points in neighbouring strata can come arbitrarily close, and jitter lowers the
// minimum distance of an optimized design (it moves its closest pairs at random). Centered designs
// also make the combinatorial search exact (integer squared distances in stratum units).

// Stratum of coordinate u in [0, 1] on a grid of `strata` equal intervals [s/strata, (s+1)/strata);
// u = 1 belongs to the last stratum.
int StratumIndex(double u, int strata);

// phi_p of Morris & Mitchell (1995, J. Stat. Plan. Inference 43:381-402, Eq. 4):
// (sum over pairs i < j of d_ij^(-p))^(1/p), d_ij Euclidean distances between rows of `points`.
// 0 for fewer than two points, +inf when two points coincide. p > 0, finite (else InputError).
// Computed with terms scaled by the smallest distance, so it neither overflows nor underflows.
double PhiP(const Eigen::MatrixXd& points, double p);

// Smallest Euclidean distance between two rows; +inf for fewer than two rows.
double MinPairwiseDistance(const Eigen::MatrixXd& points);

// A random centered Latin hypercube (n x d in [0, 1]): each column an independent uniform random
// permutation of the n strata centers. The ESE of OptimalLatinHypercube starts from exactly this
// design for the same seed. n >= 1 and d >= 1 (else InputError).
Eigen::MatrixXd RandomLatinHypercube(int n, int d, std::uint64_t seed);

// The most points an optimized (or augmented) design may have. The search keeps two n x n double
// matrices (squared distances and phi_p terms, 16 n^2 bytes) and the final summary another n^2 / 2
// distances, so memory grows as 20 n^2 bytes: 2 GB at this cap, 200 GB at 10^5 (where the
// allocation fails). Every caller (sample --olh, ego's initial design) refuses more up front.
inline constexpr int kMaxOlhPoints = 10000;

enum class OlhTermination : int {
  kMaxOuterIterations = 0,  // ran max_outer_iterations outer iterations
  kStalled = 1,             // max_stalled_outer_iterations passed without improvement
  kNothingToOptimize = 2,   // no element exchange exists (n = 1, or no free point to move)
};

struct OlhOptions {
  // Exponent p of phi_p; large p makes phi_p minimization approach maximin (Morris & Mitchell
  // 1995). In [1, 100] (beyond, the terms' dynamic range exceeds double precision).
  double p = 50.0;
  // Outer iterations of ESE (each: M inner iterations, then one threshold update). >= 0; 0 returns
  // the random starting design.
  int max_outer_iterations = 60;
  // Stop early after this many consecutive outer iterations without improving the best design;
  // 0 = never stop early. >= 0.
  int max_stalled_outer_iterations = 0;
  // M, inner iterations per outer iteration; 0 = Jin et al.'s choice min(100, 2 n_e d / J), n_e
  // the number of distinct element exchanges in a column. >= 0.
  int inner_iterations = 0;
  // J, candidate exchanges tried per inner iteration (the best is proposed); 0 = Jin et al.'s
  // min(50, n_e / 5), at least 1. >= 0.
  int exchanges_per_step = 0;
  // Initial acceptance threshold T_h = factor * phi_p(start) (Jin et al.: 0.005). > 0, finite.
  double initial_threshold_factor = 0.005;
  // An outer iteration counts as improving when the best phi_p fell by more than this fraction.
  // In [0, 1).
  double improvement_tolerance = 1e-9;

  // False with a message naming the field, its value and the rule when an option is invalid.
  bool IsValid(std::string* why) const;
};

struct OlhSummary {
  OlhTermination termination = OlhTermination::kMaxOuterIterations;
  std::string message;
  // Of the returned design (all its points; unit-cube distances).
  double phi_p = 0.0;
  double min_distance = 0.0;
  // Of the random starting design.
  double initial_phi_p = 0.0;
  double initial_min_distance = 0.0;
  int outer_iterations = 0;      // outer iterations run
  int inner_iterations = 0;      // M used
  int exchanges_per_step = 0;    // J used
  long long trial_moves = 0;     // candidate exchanges evaluated (each O(n))
  long long accepted_moves = 0;  // proposals accepted by the threshold rule
  long long improvements = 0;    // times the best design improved
  // T_h after the last outer iteration, in phi_p of the search (distances in stratum widths,
  // tracked pairs only).
  double final_threshold = 0.0;
};

struct OlhDesign {
  Eigen::MatrixXd points;  // n x d, in [0, 1]
  OlhSummary summary;
};

// A phi_p-optimal Latin hypercube of n points in [0, 1]^d at stratum centers, by ESE from
// RandomLatinHypercube(n, d, seed). Deterministic, no clock: the same arguments give the same
// bits. Across platforms too as far as IEEE arithmetic goes; the one libm call on the search path
// is std::pow for the 1/p-th root of the phi_p sum (and for the terms when p is not an integer).
// 1 <= n <= kMaxOlhPoints, d >= 1 and valid options, else InputError.
OlhDesign OptimalLatinHypercube(int n, int d, std::uint64_t seed, const OlhOptions& options = {});

// Adds m points to `existing` (n0 x d in [0, 1]) without moving it. With N = n0 + m, in every
// column the new points take distinct strata of the N-grid that hold no existing point (at their
// centers), chosen and paired across columns by ESE to minimize phi_p of the union; when the
// existing points leave more than m strata of a column empty, which of them are used is part of
// the search. Only pairs involving a new point enter the search criterion (existing pairs are
// constant). The result holds the existing rows first, bit-identical, then the m new rows.
//
// The union is a Latin hypercube on the N-grid (each stratum of each axis holds one point) exactly
// when the existing points occupy distinct N-strata in every column. That holds when
//   - existing is a stratum-centered Latin design on its own n0-grid (e.g. from this file), for any
//     m >= 0: its centers are 1/n0 >= 1/N apart, so they fall in distinct N-strata; or
//   - existing is any Latin design on the n0-grid (jittered too) and m is a multiple of n0: every
//     n0-stratum is then a union of N / n0 whole N-strata.
// Otherwise existing points share N-strata and the union cannot be Latin; the new points still
// never share a stratum with an existing point or with each other.
// existing.cols() >= 1, m >= 0, n0 + m <= kMaxOlhPoints, values finite in [0, 1] and valid
// options, else InputError.
// Summary phi_p and min_distance are of the union (phi_p = +inf if existing points coincide).
OlhDesign AugmentLatinHypercube(const Eigen::MatrixXd& existing, int m, std::uint64_t seed,
                                const OlhOptions& options = {});

}  // namespace rotorstudy::sbo
