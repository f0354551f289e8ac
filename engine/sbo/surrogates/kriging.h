// Kriging (seed Eqs. 7.29-7.41) with hyperparameters by maximum likelihood (Eq. 7.35) and the
// mean squared error of the predictor (Eq. 7.57): ordinary (constant trend, p_k = 2), general
// (constant trend, p_k estimated too) and linear trend (p_k = 2).
#pragma once

#include <Eigen/Dense>

#include "engine/sbo/surrogates/gaussian_kernel.h"
#include "engine/sbo/surrogates/surrogate.h"

namespace rotorstudy::sbo {

enum class KrigingTrend : int { kConstant = 0, kLinear = 1 };

// The concentrated log-likelihood of seed Eq. 7.35, -(n ln sigma^2 + ln|R|) / 2 with beta and
// sigma^2 at their generalized least-squares estimates (Eqs. 7.33-7.34, 7.39-7.40), as a function
// of the parameters phi = (log10 theta_1..d [, p_1..d]). Its gradient is analytic:
//   d(ln L)/d phi = 1/2 sum_ij (a_i a_j / sigma^2 - (R^-1)_ij) dR_ij/d phi,  a = R^-1 (y - F beta)
// (e.g. Rasmussen & Williams 2006, Eq. 5.9, with sigma^2 profiled out; the beta term vanishes at
// the GLS estimate). The response is standardized first, which shifts -ln L by a constant.
// Holds workspaces, so one instance serves one thread.
class KrigingLikelihood {
 public:
  // estimate_nugget: one more parameter, phi_last = log10 tau, R + tau I in place of R (the
  // gradient entry is -1/2 ln 10 tau sum_i W_ii, dR/dtau = I).
  KrigingLikelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, KrigingTrend trend,
                    bool estimate_p, double max_condition, bool estimate_nugget = false);

  int NumParameters() const;
  // -ln L at phi (NumParameters() entries); fills grad (d(-ln L)/d phi) when non-null. A matrix
  // that cannot be factored even with the nugget gives +1e300 and a zero gradient.
  double NegativeLogLikelihood(const double* phi, double* grad);
  // Nugget decision and rcond of the last evaluation.
  const FactorOutcome& LastFactor() const { return factor_; }

  // theta and p from phi.
  void Unpack(const double* phi, Eigen::VectorXd* theta, Eigen::VectorXd* p) const;

 private:
  const Eigen::MatrixXd& X_;
  // y centred and divided by its standard deviation: -ln L only shifts by a constant, and the
  // search sees the same numbers for responses that differ by a scale (or a power-of-two factor
  // exactly).
  Eigen::VectorXd y_;
  Eigen::MatrixXd F_;
  bool estimate_p_;
  double max_condition_;
  bool estimate_nugget_;
  Eigen::MatrixXd R_, K_, inv_;
  FactorOutcome factor_;
};

// Trend basis f(x): [1] (constant) or [1, x_1, ..., x_d] (linear), seed Eq. 7.38.
Eigen::MatrixXd TrendMatrix(const Eigen::MatrixXd& X, KrigingTrend trend);

class KrigingSurrogate : public Surrogate {
 public:
  // "kriging": (kConstant, false); "kriging-general": (kConstant, true); "kriging-linear":
  // (kLinear, false).
  KrigingSurrogate(KrigingTrend trend, bool estimate_p) : trend_(trend), estimate_p_(estimate_p) {}

  std::string Type() const override;
  // Seed Eq. 7.36 / 7.41: f(x)^T beta + r(x)^T R^-1 (y - F beta).
  double Predict(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  bool HasVariance() const override { return true; }
  // Seed Eq. 7.57 for the constant trend, and its universal-kriging form
  // s^2 = sigma^2 [1 - r^T R^-1 r + u^T (F^T R^-1 F)^-1 u], u = F^T R^-1 r - f(x), for the linear
  // trend (Sacks, Welch, Mitchell & Wynn 1989); clamped at 0.
  double PredictVariance(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  nlohmann::json Describe() const override;
  // Dubrule (1983): with the hyperparameters fixed and beta re-estimated on the n - 1 points,
  // y_i - yhat^(-i)_i = (Q y)_i / Q_ii, Q = R^-1 - R^-1 F (F^T R^-1 F)^-1 F^T R^-1.
  Eigen::VectorXd LeaveOneOutPredictions() const override;
  bool HasClosedFormLeaveOneOut() const override { return true; }
  // Their variances, sigma^2 / Q_ii (Dubrule 1983), response units squared.
  Eigen::VectorXd LeaveOneOutVariances() const;

  const Eigen::VectorXd& Theta() const { return theta_; }
  const Eigen::VectorXd& P() const { return p_; }
  const Eigen::VectorXd& Beta() const { return beta_; }
  double ProcessVariance() const { return sigma2_; }
  double Nugget() const { return nugget_; }

 protected:
  FitSummary DoFit(const FitOptions& options, std::uint64_t seed) override;
  void DoRebuild(const nlohmann::json& description) override;
  int MinimumPoints(int d) const override { return trend_ == KrigingTrend::kLinear ? d + 2 : 2; }

 private:
  // Builds the model at theta_, p_ with the given nugget (rule applied when decide_nugget).
  FactorOutcome BuildModel(bool decide_nugget, double max_condition);
  // The nugget stage of KrigingOptions::estimate_nugget from the interpolating optimum
  // (phi, -ln L = value); returns whether the nugget model was kept (theta_, p_, nugget_ and
  // nugget_reason_ set) and adds its likelihood evaluations to *evaluations.
  bool FitNugget(const std::vector<double>& phi, double value, int* evaluations,
                 nlohmann::json* details);
  // Q_ii of the leave-one-out formulas.
  Eigen::VectorXd LeaveOneOutQDiagonal() const;

  KrigingTrend trend_;
  bool estimate_p_;
  KrigingOptions options_;
  Eigen::VectorXd theta_, p_, beta_;
  double sigma2_ = 0.0;
  double nugget_ = 0.0;
  double log_likelihood_ = 0.0;
  std::string nugget_reason_;
  Eigen::MatrixXd L_;                 // Cholesky factor of R + nugget I (lower)
  Eigen::MatrixXd F_;                 // trend matrix at the data
  Eigen::MatrixXd RinvF_;             // R^-1 F
  Eigen::LLT<Eigen::MatrixXd> ftrf_;  // F^T R^-1 F
  Eigen::VectorXd gamma_;             // R^-1 (y - F beta)
  GaussianKernelSum kernel_;
};

}  // namespace rotorstudy::sbo
