// Kriging fit by maximum likelihood: a global stage (isotropic scan plus seeded multistart, or
// DIRECT-L) and L-BFGS with the analytic gradient of the concentrated log-likelihood (NLopt).
#include "engine/sbo/surrogates/kriging.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <numeric>

#include "engine/core/errors.h"
#include "engine/core/seed.h"

namespace rotorstudy::sbo {

namespace {
constexpr double kLn10 = 2.302585092994045684;
constexpr double kFailedValue = 1e300;
constexpr double kMinProcessVariance = 1e-300;
}  // namespace

Eigen::MatrixXd TrendMatrix(const Eigen::MatrixXd& X, KrigingTrend trend) {
  if (trend == KrigingTrend::kConstant) return Eigen::MatrixXd::Ones(X.rows(), 1);
  Eigen::MatrixXd F(X.rows(), X.cols() + 1);
  F.col(0).setOnes();
  F.rightCols(X.cols()) = X;
  return F;
}

KrigingLikelihood::KrigingLikelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                     KrigingTrend trend, bool estimate_p, double max_condition,
                                     bool estimate_nugget)
    : X_(X),
      y_(y.array() - y.mean()),
      F_(TrendMatrix(X, trend)),
      estimate_p_(estimate_p),
      max_condition_(max_condition),
      estimate_nugget_(estimate_nugget) {
  const double sd = std::sqrt(y_.squaredNorm() / static_cast<double>(y_.size()));
  if (sd > 0.0) y_ /= sd;
}

int KrigingLikelihood::NumParameters() const {
  return static_cast<int>((estimate_p_ ? 2 * X_.cols() : X_.cols()) + (estimate_nugget_ ? 1 : 0));
}

void KrigingLikelihood::Unpack(const double* phi, Eigen::VectorXd* theta,
                               Eigen::VectorXd* p) const {
  const Eigen::Index d = X_.cols();
  theta->resize(d);
  for (Eigen::Index k = 0; k < d; ++k) (*theta)[k] = std::pow(10.0, phi[k]);
  if (estimate_p_) {
    p->resize(d);
    for (Eigen::Index k = 0; k < d; ++k) (*p)[k] = phi[d + k];
  } else {
    p->resize(0);
  }
}

double KrigingLikelihood::NegativeLogLikelihood(const double* phi, double* grad) {
  const Eigen::Index n = X_.rows();
  const Eigen::Index d = X_.cols();
  const int np = NumParameters();
  Eigen::VectorXd theta, p;
  Unpack(phi, &theta, &p);
  BuildCorrelationLower(X_, theta, p, &R_);
  const double tau = estimate_nugget_ ? std::pow(10.0, phi[np - 1]) : 0.0;
  if (estimate_nugget_) R_.diagonal().array() += tau;
  factor_ = FactorWithNuggetRule(R_, max_condition_, &K_);
  if (!factor_.ok) {
    if (grad) std::fill(grad, grad + np, 0.0);
    return kFailedValue;
  }
  const auto L = K_.triangularView<Eigen::Lower>();
  const auto LT = K_.transpose().triangularView<Eigen::Upper>();
  const Eigen::MatrixXd ft = L.solve(F_);
  const Eigen::VectorXd yt = L.solve(y_);
  const Eigen::VectorXd beta = ft.householderQr().solve(yt);
  const Eigen::VectorXd et = yt - ft * beta;
  const double sigma2 = std::max(et.squaredNorm() / static_cast<double>(n), kMinProcessVariance);
  const double logdet = 2.0 * K_.diagonal().array().log().sum();
  const double value = 0.5 * (static_cast<double>(n) * std::log(sigma2) + logdet);
  if (!grad) return value;

  const Eigen::VectorXd a = LT.solve(et);  // R^-1 (y - F beta)
  InverseFromCholesky(K_, &inv_);
  Eigen::VectorXd g_theta = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd g_p = Eigen::VectorXd::Zero(d);
  Eigen::ArrayXd m(n), diff(n), dk(n), lg(n);
  for (Eigen::Index j = 0; j + 1 < n; ++j) {
    const Eigen::Index len = n - j - 1;
    // W_ij R_ij for i > j, W = a a^T / sigma^2 - R^-1.
    m.head(len) = ((a.segment(j + 1, len).array() * (a[j] / sigma2)) -
                   inv_.col(j).segment(j + 1, len).array()) *
                  R_.col(j).segment(j + 1, len).array();
    for (Eigen::Index k = 0; k < d; ++k) {
      diff.head(len) = X_.col(k).segment(j + 1, len).array() - X_(j, k);
      if (!estimate_p_) {
        g_theta[k] += (m.head(len) * diff.head(len).square()).sum();
      } else {
        lg.head(len) = diff.head(len).abs().log();
        dk.head(len) = (p[k] * lg.head(len)).exp();
        g_theta[k] += (m.head(len) * dk.head(len)).sum();
        g_p[k] +=
            (diff.head(len) != 0.0).select(m.head(len) * dk.head(len) * lg.head(len), 0.0).sum();
      }
    }
  }
  for (Eigen::Index k = 0; k < d; ++k) grad[k] = kLn10 * theta[k] * g_theta[k];
  if (estimate_p_)
    for (Eigen::Index k = 0; k < d; ++k) grad[d + k] = theta[k] * g_p[k];
  if (estimate_nugget_) {
    double w_diag = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) w_diag += a[i] * a[i] / sigma2 - inv_(i, i);
    grad[np - 1] = -0.5 * kLn10 * tau * w_diag;
  }
  return value;
}

std::string KrigingSurrogate::Type() const {
  if (trend_ == KrigingTrend::kLinear)
    return estimate_p_ ? "kriging-general-linear" : "kriging-linear";
  return estimate_p_ ? "kriging-general" : "kriging";
}

namespace {

// Objective wrapper for NLopt that counts evaluations and remembers the best point seen.
struct MleObjective {
  KrigingLikelihood* likelihood;
  int evaluations = 0;
  double best_value = std::numeric_limits<double>::infinity();
  std::vector<double> best_phi;

  double operator()(const double* phi, double* grad, int np) {
    ++evaluations;
    const double v = likelihood->NegativeLogLikelihood(phi, grad);
    if (v < best_value) {
      best_value = v;
      best_phi.assign(phi, phi + np);
    }
    return v;
  }
};

double NloptCallback(unsigned n, const double* x, double* grad, void* data) {
  auto* obj = static_cast<MleObjective*>(data);
  return (*obj)(x, grad, static_cast<int>(n));
}

// The local stage of a likelihood fit: L-BFGS with the analytic gradient inside [lo, hi], with
// the options' evaluation budget and tolerance.
nlopt::opt LocalLikelihoodOptimizer(int np, const std::vector<double>& lo,
                                    const std::vector<double>& hi, MleObjective* objective,
                                    int max_evaluations, double tolerance) {
  nlopt::opt local(nlopt::LD_LBFGS, static_cast<unsigned>(np));
  local.set_lower_bounds(lo);
  local.set_upper_bounds(hi);
  local.set_min_objective(NloptCallback, objective);
  local.set_maxeval(max_evaluations);
  local.set_ftol_abs(tolerance);
  return local;
}

std::vector<double> Clip(std::vector<double> x, const std::vector<double>& lo,
                         const std::vector<double>& hi) {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  return x;
}

}  // namespace

FitSummary KrigingSurrogate::DoFit(const FitOptions& all_options, std::uint64_t seed) {
  options_ = all_options.kriging;
  const KrigingOptions& o = options_;
  const int d = Dimension();
  KrigingLikelihood likelihood(X_, y_, trend_, estimate_p_, o.max_condition);
  const int np = likelihood.NumParameters();
  std::vector<double> lo(static_cast<std::size_t>(np)), hi(static_cast<std::size_t>(np));
  for (int k = 0; k < d; ++k) {
    lo[static_cast<std::size_t>(k)] = o.log10_theta_lower;
    hi[static_cast<std::size_t>(k)] = o.log10_theta_upper;
    if (estimate_p_) {
      lo[static_cast<std::size_t>(d + k)] = o.p_lower;
      hi[static_cast<std::size_t>(d + k)] = o.p_upper;
    }
  }
  MleObjective objective;
  objective.likelihood = &likelihood;
  auto eval = [&](const std::vector<double>& phi) { return objective(phi.data(), nullptr, np); };
  const double p_start = std::clamp(2.0, o.p_lower, o.p_upper);
  auto isotropic = [&](double psi) {
    std::vector<double> phi(static_cast<std::size_t>(np), psi);
    for (int k = 0; k < d && estimate_p_; ++k) phi[static_cast<std::size_t>(d + k)] = p_start;
    return phi;
  };

  FitSummary s;
  s.type = Type();
  std::vector<std::pair<double, std::vector<double>>> candidates;
  int global_evaluations = 0;
  // General kriging starts from the ordinary (p_k = 2) optimum: the general model contains it,
  // and the p-gradient at p = 2 then decides whether rougher correlations pay.
  std::vector<double> center;
  double center_value = 0.0;
  int ordinary_evaluations = 0;
  if (estimate_p_) {
    KrigingSurrogate ordinary(trend_, false);
    FitOptions inner = all_options;
    inner.kriging.estimate_nugget = false;  // the nugget stage runs once, on the general model
    const FitSummary os = ordinary.Fit(X_, y_, inner, DeriveSeed(seed, "kriging-ordinary"));
    ordinary_evaluations = os.evaluations;
    center.assign(static_cast<std::size_t>(np), p_start);
    for (int k = 0; k < d; ++k)
      center[static_cast<std::size_t>(k)] =
          std::clamp(std::log10(ordinary.Theta()[k]), o.log10_theta_lower, o.log10_theta_upper);
    center_value = eval(center);
    candidates.push_back({center_value, center});
  }
  if (o.global_stage == GlobalStage::kMultistart) {
    if (!estimate_p_) {
      // Isotropic scan: a log grid of a common theta, then golden-section refinement (the common
      // theta captures the overall length scale; the anisotropy is left to the local stage).
      constexpr int kGrid = 9;
      constexpr int kGolden = 10;
      std::vector<double> grid_values(kGrid);
      int best = 0;
      for (int g = 0; g < kGrid; ++g) {
        const double psi =
            o.log10_theta_lower + (o.log10_theta_upper - o.log10_theta_lower) * g / (kGrid - 1.0);
        grid_values[static_cast<std::size_t>(g)] = eval(isotropic(psi));
        if (grid_values[static_cast<std::size_t>(g)] < grid_values[static_cast<std::size_t>(best)])
          best = g;
      }
      const double step = (o.log10_theta_upper - o.log10_theta_lower) / (kGrid - 1.0);
      double a = o.log10_theta_lower + step * std::max(best - 1, 0);
      double b = o.log10_theta_lower + step * std::min(best + 1, kGrid - 1);
      const double invphi = 0.6180339887498949;
      double c = b - invphi * (b - a), dd = a + invphi * (b - a);
      double fc = eval(isotropic(c)), fd = eval(isotropic(dd));
      for (int it = 0; it < kGolden; ++it) {
        if (fc < fd) {
          b = dd;
          dd = c;
          fd = fc;
          c = b - invphi * (b - a);
          fc = eval(isotropic(c));
        } else {
          a = c;
          c = dd;
          fc = fd;
          dd = a + invphi * (b - a);
          fd = eval(isotropic(dd));
        }
      }
      const double psi_iso = fc < fd ? c : dd;
      center = isotropic(psi_iso);
      candidates.push_back({std::min(fc, fd), center});
    }
    // Seeded candidates around the centre: +-1 decade per theta, p uniform.
    Rng rng(DeriveSeed(seed, "kriging-multistart"));
    for (int c2 = 0; c2 < o.multistart_candidates; ++c2) {
      std::vector<double> phi = center;
      for (int k = 0; k < d; ++k) phi[static_cast<std::size_t>(k)] += rng.Uniform(-1.0, 1.0);
      for (int k = 0; k < d && estimate_p_; ++k)
        phi[static_cast<std::size_t>(d + k)] = rng.Uniform(o.p_lower, o.p_upper);
      phi = Clip(phi, lo, hi);
      candidates.push_back({eval(phi), phi});
    }
  } else {
    nlopt::opt direct(nlopt::GN_DIRECT_L, static_cast<unsigned>(np));
    direct.set_lower_bounds(lo);
    direct.set_upper_bounds(hi);
    direct.set_min_objective(NloptCallback, &objective);
    direct.set_maxeval(o.direct_max_evaluations);
    std::vector<double> x(static_cast<std::size_t>(np));
    for (int k = 0; k < np; ++k)
      x[static_cast<std::size_t>(k)] =
          0.5 * (lo[static_cast<std::size_t>(k)] + hi[static_cast<std::size_t>(k)]);
    double fx = 0.0;
    try {
      direct.optimize(x, fx);
    } catch (const std::exception&) {
      // DIRECT-L stopping on roundoff or a forced stop still leaves the best point recorded.
    }
    candidates.push_back({objective.best_value, objective.best_phi});
  }
  global_evaluations = objective.evaluations;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });

  // Local stage: L-BFGS with the analytic gradient from the best candidates.
  bool budget_hit = false;
  int starts = 0;
  std::vector<std::string> local_results;
  for (std::size_t c2 = 0; c2 < candidates.size() && starts < o.local_starts; ++c2) {
    ++starts;
    nlopt::opt local = LocalLikelihoodOptimizer(np, lo, hi, &objective, o.local_max_evaluations,
                                                o.local_tolerance);
    std::vector<double> x = candidates[c2].second;
    double fx = 0.0;
    nlopt::result r = nlopt::FAILURE;
    try {
      r = local.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      r = nlopt::ROUNDOFF_LIMITED;
    } catch (const std::exception&) {
      r = nlopt::FAILURE;
    }
    if (r == nlopt::MAXEVAL_REACHED) budget_hit = true;
    local_results.push_back(fmt::format("{}", static_cast<int>(r)));
  }

  Eigen::VectorXd theta, p;
  likelihood.Unpack(objective.best_phi.data(), &theta, &p);
  theta_ = theta;
  p_ = estimate_p_ ? p : Eigen::VectorXd::Constant(d, 2.0);
  int nugget_evaluations = 0;
  const bool nugget_kept = o.estimate_nugget && FitNugget(objective.best_phi, objective.best_value,
                                                          &nugget_evaluations, &s.details);
  const FactorOutcome f = BuildModel(!nugget_kept, o.max_condition);

  s.evaluations = objective.evaluations + ordinary_evaluations + nugget_evaluations;
  s.log_likelihood = log_likelihood_;
  s.nugget_added = nugget_ > 0.0;
  s.nugget = nugget_;
  s.nugget_reason = nugget_reason_;
  s.rcond = f.rcond;
  s.termination = budget_hit ? FitTermination::kMaxEvaluations : FitTermination::kConverged;
  s.message = fmt::format(
      "maximum likelihood: {} evaluations ({} global, {} local from {} start{}{})", s.evaluations,
      global_evaluations, objective.evaluations - global_evaluations, starts,
      starts == 1 ? "" : "s",
      estimate_p_ ? fmt::format(", {} in the ordinary stage", ordinary_evaluations) : "");
  s.details["global_stage"] =
      o.global_stage == GlobalStage::kMultistart ? "multistart" : "direct-l";
  s.details["global_evaluations"] = global_evaluations;
  if (estimate_p_) s.details["ordinary_stage_evaluations"] = ordinary_evaluations;
  s.details["local_nlopt_results"] = local_results;
  s.details["best_global_negative_log_likelihood"] = candidates.front().first;
  return s;
}

bool KrigingSurrogate::FitNugget(const std::vector<double>& phi0, double value0, int* evaluations,
                                 nlohmann::json* details) {
  const KrigingOptions& o = options_;
  const int d = Dimension();
  KrigingLikelihood likelihood(X_, y_, trend_, estimate_p_, o.max_condition, true);
  const int np = likelihood.NumParameters();
  std::vector<double> lo(static_cast<std::size_t>(np)), hi(static_cast<std::size_t>(np));
  for (int k = 0; k < np - 1; ++k) {
    const bool is_p = k >= d;
    lo[static_cast<std::size_t>(k)] = is_p ? o.p_lower : o.log10_theta_lower;
    hi[static_cast<std::size_t>(k)] = is_p ? o.p_upper : o.log10_theta_upper;
  }
  lo.back() = o.log10_nugget_lower;
  hi.back() = o.log10_nugget_upper;
  MleObjective objective;
  objective.likelihood = &likelihood;
  // Starts: the interpolating optimum with tau at every second decade of its range (the
  // likelihood in tau is often flat at the lower end, so one start there would not move).
  std::vector<std::pair<double, std::vector<double>>> starts;
  for (double t = o.log10_nugget_upper - 1.0; t >= o.log10_nugget_lower; t -= 2.0) {
    std::vector<double> phi = phi0;
    phi.push_back(t);
    phi = Clip(phi, lo, hi);
    starts.push_back({objective(phi.data(), nullptr, np), phi});
  }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  for (std::size_t c = 0; c < starts.size() && c < 2; ++c) {
    nlopt::opt local = LocalLikelihoodOptimizer(np, lo, hi, &objective, o.local_max_evaluations,
                                                o.local_tolerance);
    std::vector<double> x = starts[c].second;
    double fx = 0.0;
    try {
      local.optimize(x, fx);
    } catch (const std::exception&) {
      // Round-off or a forced stop: the best point seen is kept by the objective.
    }
  }
  *evaluations = objective.evaluations;
  // -ln L of both stages is of the same standardized response, so the difference is exact.
  const double gain = value0 - objective.best_value;
  const double tau = std::pow(10.0, objective.best_phi.back());
  const bool keep = 2.0 * gain > o.nugget_likelihood_ratio;
  (*details)["nugget_stage"] = {{"evaluations", objective.evaluations},
                                {"log10_nugget", objective.best_phi.back()},
                                {"log_likelihood_gain", gain},
                                {"kept", keep}};
  if (!keep) return false;
  Eigen::VectorXd theta, p;
  likelihood.Unpack(objective.best_phi.data(), &theta, &p);
  theta_ = theta;
  if (estimate_p_) p_ = p;
  nugget_ = tau;
  nugget_reason_ = fmt::format(
      "maximum likelihood: nugget {:.3g} of the process variance (ln L {:+.3g} over the "
      "interpolating fit)",
      tau, gain);
  return true;
}

FactorOutcome KrigingSurrogate::BuildModel(bool decide_nugget, double max_condition) {
  const Eigen::Index n = X_.rows();
  Eigen::MatrixXd R;
  const Eigen::VectorXd p_arg = estimate_p_ ? p_ : Eigen::VectorXd();
  BuildCorrelationLower(X_, theta_, p_arg, &R);
  FactorOutcome f = decide_nugget ? FactorWithNuggetRule(R, max_condition, &L_)
                                  : FactorWithNugget(R, nugget_, &L_);
  if (!f.ok) {
    throw Error(fmt::format("{}: correlation matrix is not positive definite even with nugget {}",
                            Type(), f.nugget));
  }
  nugget_ = f.nugget;
  if (decide_nugget) nugget_reason_ = f.reason;
  L_.triangularView<Eigen::StrictlyUpper>().setZero();
  const auto L = L_.triangularView<Eigen::Lower>();
  const auto LT = L_.transpose().triangularView<Eigen::Upper>();
  F_ = TrendMatrix(X_, trend_);
  RinvF_ = LT.solve(L.solve(F_));
  ftrf_.compute(F_.transpose() * RinvF_);
  beta_ = ftrf_.solve(RinvF_.transpose() * y_);  // Eq. 7.33 / 7.39
  const Eigen::VectorXd e = y_ - F_ * beta_;
  gamma_ = LT.solve(L.solve(e));
  sigma2_ = std::max(e.dot(gamma_) / static_cast<double>(n), kMinProcessVariance);  // Eq. 7.34
  const double logdet = 2.0 * L_.diagonal().array().log().sum();
  log_likelihood_ = -0.5 * (static_cast<double>(n) * std::log(sigma2_) + logdet);  // Eq. 7.35
  kernel_.Set(X_, theta_, p_arg, gamma_);
  return f;
}

void KrigingSurrogate::DoRebuild(const nlohmann::json& j) {
  const auto theta = j.at("theta").get<std::vector<double>>();
  const auto p = j.at("p").get<std::vector<double>>();
  if (static_cast<int>(theta.size()) != Dimension() || static_cast<int>(p.size()) != Dimension())
    throw InputError(fmt::format("{} description: theta/p have {}/{} entries, data has {} inputs",
                                 Type(), theta.size(), p.size(), Dimension()));
  theta_ = Eigen::Map<const Eigen::VectorXd>(theta.data(), Dimension());
  p_ = Eigen::Map<const Eigen::VectorXd>(p.data(), Dimension());
  nugget_ = j.at("nugget").get<double>();
  nugget_reason_ = j.value("nugget_reason", std::string());
  const auto& st = j.at("settings");
  options_.log10_theta_lower = st.at("log10_theta_lower").get<double>();
  options_.log10_theta_upper = st.at("log10_theta_upper").get<double>();
  options_.p_lower = st.at("p_lower").get<double>();
  options_.p_upper = st.at("p_upper").get<double>();
  options_.global_stage = st.at("global_stage").get<std::string>() == "direct-l"
                              ? GlobalStage::kDirectL
                              : GlobalStage::kMultistart;
  options_.multistart_candidates = st.at("multistart_candidates").get<int>();
  options_.direct_max_evaluations = st.at("direct_max_evaluations").get<int>();
  options_.local_starts = st.at("local_starts").get<int>();
  options_.local_max_evaluations = st.at("local_max_evaluations").get<int>();
  options_.local_tolerance = st.at("local_tolerance").get<double>();
  options_.max_condition = st.at("max_condition").get<double>();
  options_.estimate_nugget = st.value("estimate_nugget", false);
  options_.log10_nugget_lower = st.value("log10_nugget_lower", options_.log10_nugget_lower);
  options_.log10_nugget_upper = st.value("log10_nugget_upper", options_.log10_nugget_upper);
  options_.nugget_likelihood_ratio =
      st.value("nugget_likelihood_ratio", options_.nugget_likelihood_ratio);
  const FactorOutcome f = BuildModel(false, options_.max_condition);
  summary_.rcond = f.rcond;
  summary_.log_likelihood = log_likelihood_;
  summary_.nugget = nugget_;
  summary_.nugget_added = nugget_ > 0.0;
  summary_.nugget_reason = nugget_reason_;
}

double KrigingSurrogate::Predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  CheckPoint(x);
  double trend = beta_[0];
  if (trend_ == KrigingTrend::kLinear) trend += beta_.tail(beta_.size() - 1).dot(x);
  return trend + kernel_.Sum(x.data());
}

double KrigingSurrogate::PredictVariance(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  CheckPoint(x);
  const Eigen::Index n = X_.rows();
  Eigen::VectorXd r(n);
  kernel_.Correlations(x.data(), r.data());
  const Eigen::VectorXd v = L_.triangularView<Eigen::Lower>().solve(r);
  Eigen::VectorXd fx(F_.cols());
  fx[0] = 1.0;
  if (trend_ == KrigingTrend::kLinear) fx.tail(x.size()) = x;
  const Eigen::VectorXd u = RinvF_.transpose() * r - fx;
  const double s2 = sigma2_ * (1.0 - v.squaredNorm() + u.dot(ftrf_.solve(u)));
  return std::max(s2, 0.0);
}

Eigen::VectorXd KrigingSurrogate::LeaveOneOutQDiagonal() const {
  const Eigen::Index n = X_.rows();
  const Eigen::VectorXd rinv_diag = InverseDiagonalFromCholesky(L_);
  const Eigen::MatrixXd g = ftrf_.solve(RinvF_.transpose());  // q x n
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) q[i] = rinv_diag[i] - RinvF_.row(i).dot(g.col(i));
  return q;
}

Eigen::VectorXd KrigingSurrogate::LeaveOneOutPredictions() const {
  const Eigen::VectorXd q = LeaveOneOutQDiagonal();
  return y_.array() - gamma_.array() / q.array();
}

Eigen::VectorXd KrigingSurrogate::LeaveOneOutVariances() const {
  return sigma2_ / LeaveOneOutQDiagonal().array();
}

nlohmann::json KrigingSurrogate::Describe() const {
  nlohmann::json j;
  j["type"] = Type();
  j["dimension"] = Dimension();
  j["points"] = NumPoints();
  j["trend"] = trend_ == KrigingTrend::kLinear ? "linear" : "constant";
  j["estimate_p"] = estimate_p_;
  j["theta"] = std::vector<double>(theta_.data(), theta_.data() + theta_.size());
  std::vector<double> lt(static_cast<std::size_t>(theta_.size()));
  for (Eigen::Index k = 0; k < theta_.size(); ++k)
    lt[static_cast<std::size_t>(k)] = std::log10(theta_[k]);
  j["log10_theta"] = lt;
  j["p"] = std::vector<double>(p_.data(), p_.data() + p_.size());
  j["nugget"] = nugget_;
  j["nugget_reason"] = nugget_reason_;
  j["beta"] = std::vector<double>(beta_.data(), beta_.data() + beta_.size());
  j["process_variance"] = sigma2_;
  j["log_likelihood"] = log_likelihood_;
  const KrigingOptions& o = options_;
  j["settings"] = {
      {"log10_theta_lower", o.log10_theta_lower},
      {"log10_theta_upper", o.log10_theta_upper},
      {"p_lower", o.p_lower},
      {"p_upper", o.p_upper},
      {"global_stage", o.global_stage == GlobalStage::kDirectL ? "direct-l" : "multistart"},
      {"multistart_candidates", o.multistart_candidates},
      {"direct_max_evaluations", o.direct_max_evaluations},
      {"local_starts", o.local_starts},
      {"local_max_evaluations", o.local_max_evaluations},
      {"local_tolerance", o.local_tolerance},
      {"max_condition", o.max_condition},
  };
  if (o.estimate_nugget) {
    j["settings"]["estimate_nugget"] = true;
    j["settings"]["log10_nugget_lower"] = o.log10_nugget_lower;
    j["settings"]["log10_nugget_upper"] = o.log10_nugget_upper;
    j["settings"]["nugget_likelihood_ratio"] = o.nugget_likelihood_ratio;
  }
  return j;
}

}  // namespace rotorstudy::sbo
