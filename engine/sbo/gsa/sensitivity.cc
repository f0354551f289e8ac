// Saltelli/Jansen estimators of Sobol' indices with bootstrap intervals, variable selection, and
// the fixed-variable view used to refit and re-optimize after elimination.
#include "engine/sbo/gsa/sensitivity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/seed.h"
#include "engine/sbo/gsa/sobol_sequence.h"

namespace rotorstudy::sbo {

bool SobolOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (base_samples < 2)
    return fail(OptionMessage("SobolOptions.base_samples", fmt::format("{}", base_samples),
                              "must be >= 2"));
  if (bootstrap_replicates < 0)
    return fail(OptionMessage("SobolOptions.bootstrap_replicates",
                              fmt::format("{}", bootstrap_replicates), "must be >= 0"));
  if (!(confidence_level > 0.0 && confidence_level < 1.0))
    return fail(OptionMessage("SobolOptions.confidence_level", fmt::format("{}", confidence_level),
                              "must be in (0, 1)"));
  return true;
}

namespace {

// Estimators on the rows `idx` of the evaluations.
void Estimate(const Eigen::VectorXd& fa, const Eigen::VectorXd& fb, const Eigen::MatrixXd& fab,
              const std::vector<int>* idx, Eigen::VectorXd* s1, Eigen::VectorXd* st,
              double* mean_out, double* var_out) {
  const Eigen::Index n = fa.size();
  const Eigen::Index d = fab.cols();
  auto row = [&](Eigen::Index j) { return idx ? (*idx)[static_cast<std::size_t>(j)] : j; };
  double sum = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) sum += fa[row(j)] + fb[row(j)];
  const double mean = sum / (2.0 * n);
  double ss = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    ss += (fa[row(j)] - mean) * (fa[row(j)] - mean) + (fb[row(j)] - mean) * (fb[row(j)] - mean);
  }
  const double var = ss / (2.0 * n);
  s1->resize(d);
  st->resize(d);
  for (Eigen::Index i = 0; i < d; ++i) {
    double a = 0.0, b = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index r = row(j);
      a += fb[r] * (fab(r, i) - fa[r]);
      b += (fa[r] - fab(r, i)) * (fa[r] - fab(r, i));
    }
    (*s1)[i] = var > 0.0 ? a / n / var : 0.0;
    (*st)[i] = var > 0.0 ? b / (2.0 * n) / var : 0.0;
  }
  if (mean_out) *mean_out = mean;
  if (var_out) *var_out = var;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (static_cast<double>(v.size()) - 1.0);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double t = pos - static_cast<double>(lo);
  return v[lo] * (1.0 - t) + v[hi] * t;
}

}  // namespace

SobolIndices ComputeSobolIndices(const ScalarFunction& f, int dimension,
                                 const SobolOptions& options, std::uint64_t seed) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (dimension < 1) {
    throw InputError(
        OptionMessage("ComputeSobolIndices.dimension", OptionValue(dimension), "must be >= 1"));
  }
  const int n = options.base_samples;
  const int d = dimension;
  Eigen::MatrixXd A, B;
  if (options.sequence == SampleSequence::kScrambledSobol) {
    // A and B are the two halves of one 2d-dimensional scrambled sequence (Saltelli 2002): two
    // scramblings of the same d-dimensional points would share their leading digits.
    if (2 * d > SobolSequence::kMaxDimension)
      throw InputError(
          fmt::format("gsa: scrambled Sobol' needs 2 d = {} <= {} dimensions; use "
                      "the random sequence for d = {}",
                      2 * d, SobolSequence::kMaxDimension, d));
    SobolSequence seq(2 * d, true, DeriveSeed(seed, "gsa-sobol"));
    const Eigen::MatrixXd AB = seq.Draw(n);
    A = AB.leftCols(d);
    B = AB.rightCols(d);
  } else {
    Rng rng(DeriveSeed(seed, "gsa-random"));
    A.resize(n, d);
    B.resize(n, d);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < d; ++k) A(j, k) = rng.Uniform01();
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < d; ++k) B(j, k) = rng.Uniform01();
  }
  Eigen::VectorXd fa(n), fb(n);
  Eigen::MatrixXd fab(n, d);
  Eigen::VectorXd x(d);
  for (int j = 0; j < n; ++j) {
    x = A.row(j).transpose();
    fa[j] = f(x);
    x = B.row(j).transpose();
    fb[j] = f(x);
    for (int i = 0; i < d; ++i) {
      x = A.row(j).transpose();
      x[i] = B(j, i);
      fab(j, i) = f(x);
    }
  }
  if (!fa.allFinite() || !fb.allFinite() || !fab.allFinite())
    throw InputError("gsa: the function returned non-finite values");
  SobolIndices out;
  out.dimension = d;
  out.base_samples = n;
  out.evaluations = n * (d + 2);
  Estimate(fa, fb, fab, nullptr, &out.first_order, &out.total, &out.mean, &out.variance);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.first_order_low = out.first_order_high = out.first_order_se =
      Eigen::VectorXd::Constant(d, nan);
  out.total_low = out.total_high = out.total_se = Eigen::VectorXd::Constant(d, nan);
  const int reps = options.bootstrap_replicates;
  if (reps > 0) {
    Rng rng(DeriveSeed(seed, "gsa-bootstrap"));
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::vector<std::vector<double>> b1(static_cast<std::size_t>(d)),
        bt(static_cast<std::size_t>(d));
    Eigen::VectorXd s1, st;
    for (int b = 0; b < reps; ++b) {
      for (int j = 0; j < n; ++j)
        idx[static_cast<std::size_t>(j)] =
            static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(n)));
      Estimate(fa, fb, fab, &idx, &s1, &st, nullptr, nullptr);
      for (int i = 0; i < d; ++i) {
        b1[static_cast<std::size_t>(i)].push_back(s1[i]);
        bt[static_cast<std::size_t>(i)].push_back(st[i]);
      }
    }
    const double alpha = 1.0 - options.confidence_level;
    auto stddev = [](const std::vector<double>& v) {
      double m = 0.0;
      for (double e : v) m += e;
      m /= static_cast<double>(v.size());
      double s = 0.0;
      for (double e : v) s += (e - m) * (e - m);
      return std::sqrt(s / std::max<double>(1.0, static_cast<double>(v.size()) - 1.0));
    };
    for (int i = 0; i < d; ++i) {
      const auto& v1 = b1[static_cast<std::size_t>(i)];
      const auto& vt = bt[static_cast<std::size_t>(i)];
      out.first_order_low[i] = Quantile(v1, alpha / 2.0);
      out.first_order_high[i] = Quantile(v1, 1.0 - alpha / 2.0);
      out.first_order_se[i] = stddev(v1);
      out.total_low[i] = Quantile(vt, alpha / 2.0);
      out.total_high[i] = Quantile(vt, 1.0 - alpha / 2.0);
      out.total_se[i] = stddev(vt);
    }
  }
  return out;
}

VariableSelection SelectVariables(const SobolIndices& indices, double threshold) {
  VariableSelection s;
  s.threshold = threshold;
  for (int i = 0; i < indices.dimension; ++i) {
    if (indices.total[i] < threshold)
      s.eliminated.push_back(i);
    else
      s.kept.push_back(i);
  }
  return s;
}

FixedVariables::FixedVariables(std::vector<int> kept, Eigen::VectorXd full_point)
    : kept_(std::move(kept)), full_point_(std::move(full_point)) {
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    if (kept_[i] < 0 || kept_[i] >= full_point_.size() || (i > 0 && kept_[i] <= kept_[i - 1]))
      throw InputError(
          fmt::format("fixed variables: kept index {} at position {} is out of range "
                      "[0, {}) or not ascending",
                      kept_[i], i, full_point_.size()));
  }
}

Eigen::VectorXd FixedVariables::Expand(const Eigen::Ref<const Eigen::VectorXd>& reduced) const {
  if (reduced.size() != ReducedDimension())
    throw InputError(fmt::format("fixed variables: reduced point has {} entries, expected {}",
                                 reduced.size(), ReducedDimension()));
  Eigen::VectorXd full = full_point_;
  for (std::size_t i = 0; i < kept_.size(); ++i)
    full[kept_[i]] = reduced[static_cast<Eigen::Index>(i)];
  return full;
}

Eigen::VectorXd FixedVariables::Reduce(const Eigen::Ref<const Eigen::VectorXd>& full) const {
  if (full.size() != FullDimension())
    throw InputError(fmt::format("fixed variables: full point has {} entries, expected {}",
                                 full.size(), FullDimension()));
  Eigen::VectorXd r(ReducedDimension());
  for (std::size_t i = 0; i < kept_.size(); ++i) r[static_cast<Eigen::Index>(i)] = full[kept_[i]];
  return r;
}

Eigen::MatrixXd FixedVariables::ReduceColumns(const Eigen::MatrixXd& X) const {
  if (X.cols() != FullDimension())
    throw InputError(
        fmt::format("fixed variables: X has {} columns, expected {}", X.cols(), FullDimension()));
  Eigen::MatrixXd R(X.rows(), ReducedDimension());
  for (std::size_t i = 0; i < kept_.size(); ++i)
    R.col(static_cast<Eigen::Index>(i)) = X.col(kept_[i]);
  return R;
}

ScalarFunction FixedVariables::Wrap(ScalarFunction full) const {
  return [self = *this, f = std::move(full)](const Eigen::Ref<const Eigen::VectorXd>& reduced) {
    return f(self.Expand(reduced));
  };
}

}  // namespace rotorstudy::sbo
