// Incremental phi_p under single-column moves; see phi_p_tracker.h.
#include "engine/sbo/doe/phi_p_tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::sbo {

namespace {

// Largest table of integer-squared-distance terms (2 MiB); beyond it terms are computed.
constexpr std::size_t kMaxTableSize = std::size_t{1} << 18;

// base^(p/2) for base = 1 / (squared-distance ratio): repeated squaring for integer p.
inline double InverseRatioPower(double base, double p) {
  if (p != std::floor(p) || p > 1024.0) return std::pow(base, 0.5 * p);
  const auto whole = static_cast<unsigned>(p) / 2;  // base^(p/2) = base^whole * sqrt(base)^odd
  double result = (static_cast<unsigned>(p) % 2 == 1) ? std::sqrt(base) : 1.0;
  double power = base;
  for (unsigned e = whole; e != 0; e >>= 1) {
    if (e & 1u) result *= power;
    power *= power;
  }
  return result;
}

}  // namespace

double PhiPTerm(double d2_ratio, double p) { return InverseRatioPower(1.0 / d2_ratio, p); }

PhiPTracker::PhiPTracker(Eigen::MatrixXd points, int first_movable, double p)
    : x_(std::move(points)), first_movable_(first_movable), p_(p) {
  if (!(p >= 1.0 && p <= 100.0)) {
    throw InputError(OptionMessage("PhiPTracker.p", OptionValue(p), "must be in [1, 100]"));
  }
  if (first_movable < 0 || first_movable > rows()) {
    throw InputError(OptionMessage("PhiPTracker.first_movable", OptionValue(first_movable),
                                   fmt::format("must be in [0, {}]", rows())));
  }
  if (!x_.allFinite()) throw InputError("phi_p tracker: every coordinate must be finite");
  const int n = rows();
  d2_.setZero(n, n);
  t_.setZero(n, n);
  double min_d2 = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      const double d2 = (x_.row(i) - x_.row(j)).squaredNorm();
      d2_(i, j) = d2;
      d2_(j, i) = d2;
      if (Tracked(i, j)) {
        if (d2 == 0.0) {
          throw InputError(fmt::format("phi_p tracker: rows {} and {} coincide", j, i));
        }
        min_d2 = std::min(min_d2, d2);
      }
    }
  }
  ref_d2_ = std::isfinite(min_d2) ? min_d2 : 1.0;

  // Squared distances can reach sum_k (column range)^2; tabulate integer values up to that.
  double max_d2 = 0.0;
  for (int k = 0; k < cols() && n > 0; ++k) {
    const double range = x_.col(k).maxCoeff() - x_.col(k).minCoeff();
    max_d2 += range * range;
  }
  const double table_size = std::min(std::floor(max_d2) + 1.0, static_cast<double>(kMaxTableSize));
  table_.resize(n > 1 ? static_cast<std::size_t>(table_size) : 0);
  for (std::size_t k = 0; k < table_.size(); ++k) {
    table_[k] = InverseRatioPower(ref_d2_ / static_cast<double>(k), p_);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      if (!Tracked(i, j)) continue;
      t_(i, j) = Term(d2_(i, j));
      t_(j, i) = t_(i, j);
    }
  }
  sum_ = SumTerms();
}

inline double PhiPTracker::Term(double d2) const {
  if (d2 < static_cast<double>(table_.size())) {
    const auto k = static_cast<std::size_t>(d2);
    if (static_cast<double>(k) == d2) return table_[k];
  }
  // The same expression as the table, so a term does not depend on the path that computed it.
  return InverseRatioPower(ref_d2_ / d2, p_);
}

double PhiPTracker::PhiPOfSum(double sum) const {
  if (sum <= 0.0) return 0.0;
  return std::pow(sum, 1.0 / p_) / std::sqrt(ref_d2_);
}

double PhiPTracker::SumTerms() const {
  double sum = 0.0;
  for (int j = 0; j < rows(); ++j) {
    // Column j below the diagonal holds the pairs (i, j), i > j; fixed pairs hold 0.
    sum += t_.col(j).tail(rows() - j - 1).sum();
  }
  return sum;
}

double PhiPTracker::PhiPAfterSwap(int column, int row_a, int row_b) const {
  const double ua = x_(row_a, column);
  const double ub = x_(row_b, column);
  const double* xk = x_.col(column).data();
  const double* d2a = d2_.col(row_a).data();
  const double* d2b = d2_.col(row_b).data();
  const double* ta = t_.col(row_a).data();
  const double* tb = t_.col(row_b).data();
  double old_terms = 0.0;
  double new_terms = 0.0;
  for (int j = 0; j < rows(); ++j) {
    if (j == row_a || j == row_b) continue;
    const double da = (ua - xk[j]) * (ua - xk[j]);
    const double db = (ub - xk[j]) * (ub - xk[j]);
    old_terms += ta[j] + tb[j];
    new_terms += Term(d2a[j] + (db - da)) + Term(d2b[j] + (da - db));
  }
  return PhiPOfSum(SumWithout(row_a, row_b, old_terms) + new_terms);
}

double PhiPTracker::PhiPAfterSet(int column, int row, double value) const {
  const double ua = x_(row, column);
  const double* xk = x_.col(column).data();
  const double* d2a = d2_.col(row).data();
  const double* ta = t_.col(row).data();
  double old_terms = 0.0;
  double new_terms = 0.0;
  for (int j = 0; j < rows(); ++j) {
    if (j == row) continue;
    const double da = (ua - xk[j]) * (ua - xk[j]);
    const double dv = (value - xk[j]) * (value - xk[j]);
    old_terms += ta[j];
    new_terms += Term(d2a[j] + (dv - da));
  }
  return PhiPOfSum(SumWithout(row, row, old_terms) + new_terms);
}

double PhiPTracker::SumWithout(int row_a, int row_b, double old_terms) const {
  // sum_ - old_terms has absolute error ~ eps * sum_: fine while old_terms <= sum_ / 2, else the
  // remaining pairs are added afresh (positive terms: relative error ~ n^2 eps at worst).
  if (old_terms <= 0.5 * sum_) return sum_ - old_terms;
  double rest = 0.0;
  for (int j = 0; j < rows(); ++j) {
    if (j == row_a || j == row_b) continue;
    const double* tj = t_.col(j).data();
    for (int i = j + 1; i < rows(); ++i) {
      if (i != row_a && i != row_b) rest += tj[i];
    }
  }
  // The pair (a, b) itself is kept by a swap (its distance does not change).
  return row_a != row_b ? rest + t_(row_a, row_b) : rest;
}

void PhiPTracker::Swap(int column, int row_a, int row_b) {
  // The same arithmetic, in the same order, as PhiPAfterSwap: PhiP() afterwards equals its value.
  const double ua = x_(row_a, column);
  const double ub = x_(row_b, column);
  double old_terms = 0.0;
  double new_terms = 0.0;
  for (int j = 0; j < rows(); ++j) {
    if (j == row_a || j == row_b) continue;
    const double xj = x_(j, column);
    const double da = (ua - xj) * (ua - xj);
    const double db = (ub - xj) * (ub - xj);
    const double new_a = d2_(j, row_a) + (db - da);
    const double new_b = d2_(j, row_b) + (da - db);
    const double term_a = Term(new_a);
    const double term_b = Term(new_b);
    old_terms += t_(j, row_a) + t_(j, row_b);
    new_terms += term_a + term_b;
    d2_(j, row_a) = d2_(row_a, j) = new_a;
    d2_(j, row_b) = d2_(row_b, j) = new_b;
    t_(j, row_a) = t_(row_a, j) = term_a;
    t_(j, row_b) = t_(row_b, j) = term_b;
  }
  x_(row_a, column) = ub;
  x_(row_b, column) = ua;
  // SumWithout reads only pairs away from rows a and b (and the unchanged pair (a, b)).
  sum_ = SumWithout(row_a, row_b, old_terms) + new_terms;
}

void PhiPTracker::Set(int column, int row, double value) {
  const double ua = x_(row, column);
  double old_terms = 0.0;
  double new_terms = 0.0;
  for (int j = 0; j < rows(); ++j) {
    if (j == row) continue;
    const double xj = x_(j, column);
    const double da = (ua - xj) * (ua - xj);
    const double dv = (value - xj) * (value - xj);
    const double new_d2 = d2_(j, row) + (dv - da);
    const double term = Term(new_d2);
    old_terms += t_(j, row);
    new_terms += term;
    d2_(j, row) = d2_(row, j) = new_d2;
    t_(j, row) = t_(row, j) = term;
  }
  x_(row, column) = value;
  sum_ = SumWithout(row, row, old_terms) + new_terms;
}

void PhiPTracker::Resync() {
  const int n = rows();
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      const double d2 = (x_.row(i) - x_.row(j)).squaredNorm();
      d2_(i, j) = d2_(j, i) = d2;
      if (Tracked(i, j)) t_(i, j) = t_(j, i) = Term(d2);
    }
  }
  sum_ = SumTerms();
}

}  // namespace rotorstudy::sbo
