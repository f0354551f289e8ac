// The one interface every response surface goes through: fit on unit-cube data, predict, give the
// prediction variance where the model defines one, describe its hyperparameters as JSON, and be
// rebuilt from that JSON and the same data without re-optimizing (how the store reloads fits).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace rotorstudy::sbo {

// How the hyperparameter search of kriging explores before its local polish.
enum class GlobalStage : int {
  kMultistart = 0,  // isotropic 1-D scan, then seeded random candidates around it (rotorstudy::Rng)
  kDirectL = 1,     // NLopt DIRECT-L (Gablonsky & Kelley 2001) over the whole box; deterministic
};

// Settings of the kriging maximum-likelihood fit (seed Eqs. 7.29-7.41, 7.35). Hyperparameters are
// searched as log10(theta_k) in [log10_theta_lower, log10_theta_upper] and, for general kriging,
// p_k in [p_lower, p_upper]. Inputs are in the unit cube, so theta is in 1/(unit length)^p.
struct KrigingOptions {
  double log10_theta_lower = -5.0;  // smooth trends need theta well below 1e-3
  double log10_theta_upper = 2.0;
  double p_lower =
      0.1;  // the seed's general kriging reports p_k from 0.12 to 1.95 (Tables 8.6-8.7)
  double p_upper = 2.0;
  GlobalStage global_stage = GlobalStage::kMultistart;
  int multistart_candidates = 16;    // kMultistart: random candidates scored by likelihood only
  int direct_max_evaluations = 400;  // kDirectL: likelihood evaluations of DIRECT-L
  int local_starts = 1;              // best distinct candidates polished by L-BFGS
  int local_max_evaluations = 60;    // per local start (likelihood + analytic gradient each)
  double local_tolerance = 1e-3;     // absolute change of ln L that stops L-BFGS (scale-free)
  // Nugget rule: the correlation matrix gets a nugget only when its Cholesky factorization fails
  // or its estimated 1-norm condition number exceeds max_condition; the nugget is then
  // n / max_condition, which bounds cond(R + nugget I) by about max_condition since
  // lambda_max(R) <= n for a correlation matrix (Gershgorin).
  double max_condition = 1e12;
  // Estimated nugget (issue 19 item 4): with estimate_nugget, the likelihood is maximized a
  // second time with a nugget tau (the noise variance as a fraction of the process variance,
  // log10 tau in [log10_nugget_lower, log10_nugget_upper]) as one more parameter, and the fit
  // keeps it when the data call for it: when 2 (ln L_tau - ln L_interpolating) exceeds
  // nugget_likelihood_ratio (3.84, the 95 % point of chi^2 with one degree of freedom), else it
  // stays interpolating. The predictor then smooths (regression kriging; the variance is that of
  // the underlying smooth function). Off by default: fits recorded before keep their bits.
  bool estimate_nugget = false;
  double log10_nugget_lower = -10.0;
  double log10_nugget_upper = 0.0;
  double nugget_likelihood_ratio = 3.84;

  bool IsValid(std::string* why) const;
};

// Settings of Gaussian RBF interpolation (seed Eqs. 7.42-7.48): tau is chosen by closed-form
// leave-one-out over [tau_lower, tau_upper] (unit-cube lengths), on a log grid then refined.
struct RbfOptions {
  double tau_lower = 0.1;
  double tau_upper = 10.0;
  int grid_points = 15;         // the seed used 15 values of tau (seed §7.3.4)
  int refine_iterations = 12;   // golden-section steps around the best grid value (0 = grid only)
  double max_condition = 1e12;  // same nugget rule as KrigingOptions::max_condition

  bool IsValid(std::string* why) const;
};

// Settings of the radial basis neural network built greedily as MATLAB's newrb (seed §7.3.5).
struct RbnnOptions {
  double spread = 0.5;          // seed §7.3.5; neuron response is 0.5 at distance `spread`
  double goal_fraction = 0.05;  // MSE goal = (goal_fraction * mean |y|)^2
  int max_neurons = 0;          // 0: up to the number of training points

  bool IsValid(std::string* why) const;
};

// Settings of the reduced quadratic polynomial (seed Eq. 7.28).
struct PolynomialOptions {
  double t_threshold = 1.0;  // terms with |t| below this are removed one at a time

  bool IsValid(std::string* why) const;
};

// Settings of the weighted-average ensemble (seed Eqs. 7.51-7.56).
struct EnsembleOptions {
  double d1 = 0.05;  // seed §7.3.6
  double d2 = -1.0;
  std::string kriging_type = "kriging-linear";  // seed §8.2 uses kriging with a linear trend

  bool IsValid(std::string* why) const;
};

// All fit settings in one value so that the CLI and the store can pass and record them whole;
// each surrogate reads its own part and reports what it used in Describe().
struct FitOptions {
  KrigingOptions kriging;
  RbfOptions rbf;
  RbnnOptions rbnn;
  PolynomialOptions polynomial;
  EnsembleOptions ensemble;

  bool IsValid(std::string* why) const;
};

// All fit settings as JSON ({"kriging": {...}, "rbf": {...}, "rbnn": {...}, "polynomial": {...},
// "ensemble": {...}}, field names as in the structs) for the store's fit records, and back.
// FitOptionsFromJson starts from the defaults, so missing fields keep them; unknown fields or
// wrong types throw InputError naming the field.
nlohmann::json FitOptionsToJson(const FitOptions& options);
FitOptions FitOptionsFromJson(const nlohmann::json& j);

enum class FitTermination : int {
  kNotRun = 0,
  kConverged = 1,       // the hyperparameter search met its tolerance (or there was none to do)
  kMaxEvaluations = 2,  // a search stopped at its evaluation budget; the best point is used
  kGoalNotMet = 3,      // RBNN: neurons ran out before the MSE goal
  kRebuilt = 4,         // rebuilt from a description; nothing was optimized
};
const char* ToString(FitTermination t);

// Termination and diagnostics of one fit, as data (stored with the fit).
struct FitSummary {
  std::string type;
  FitTermination termination = FitTermination::kNotRun;
  std::string message = "fit was not run";
  int evaluations = 0;  // objective evaluations of the hyperparameter search (all stages)
  double log_likelihood = std::numeric_limits<double>::quiet_NaN();  // kriging: Eq. 7.35
  bool nugget_added = false;
  double nugget = 0.0;  // added to the diagonal of the correlation matrix
  std::string nugget_reason;
  double rcond = std::numeric_limits<double>::quiet_NaN();  // estimated 1/cond of the final matrix
  nlohmann::json details = nlohmann::json::object();        // per-type extras (stages, member fits)
};

// A fitted response surface y(x) on inputs x in [0, 1]^d (callers map design spaces with
// DesignSpace::ToUnit). Not thread-safe for Fit; const methods may be called concurrently.
class Surrogate {
 public:
  virtual ~Surrogate() = default;

  // Factory name ("kriging", "poly-reduced", ...).
  virtual std::string Type() const = 0;

  // Fits to n points: X is n x d (rows are points), y has n entries. Throws InputError for bad
  // data (sizes, non-finite values, too few points for the model); everything else, including a
  // search stopped by its budget or a nugget, is reported in the summary. Same data, options and
  // seed give the same bits.
  FitSummary Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const FitOptions& options,
                 std::uint64_t seed);

  // Prediction at one point (d entries). Allocation-free for kriging, RBF and RBNN.
  virtual double Predict(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  // Predictions at the rows of X.
  Eigen::VectorXd PredictMany(const Eigen::MatrixXd& X) const;

  // Whether PredictVariance is defined (kriging: mean squared error, seed Eq. 7.57).
  virtual bool HasVariance() const { return false; }
  // Prediction variance in squared response units; throws InputError when !HasVariance().
  virtual double PredictVariance(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // Everything needed to rebuild the fitted model from the same (X, y): type, hyperparameters,
  // nugget, trend, settings, and informational fitted coefficients.
  virtual nlohmann::json Describe() const = 0;

  // Leave-one-out predictions with the hyperparameters held fixed (seed Eq. 7.56's yhat^(-i)):
  // closed form where one exists (polynomials and RBNN via the hat matrix, kriging by Dubrule's
  // formula, RBF by Rippa's), otherwise by rebuilding from Describe() on the n - 1 other points.
  virtual Eigen::VectorXd LeaveOneOutPredictions() const;
  // Whether LeaveOneOutPredictions is closed form rather than n rebuilds.
  virtual bool HasClosedFormLeaveOneOut() const { return false; }

  bool IsFitted() const { return fitted_; }
  int Dimension() const { return static_cast<int>(X_.cols()); }
  int NumPoints() const { return static_cast<int>(X_.rows()); }
  const Eigen::MatrixXd& TrainingInputs() const { return X_; }
  const Eigen::VectorXd& TrainingOutputs() const { return y_; }
  const FitSummary& Summary() const { return summary_; }

  // Used by RebuildSurrogate: restores the fitted state from a description and the data.
  void Rebuild(const nlohmann::json& description, const Eigen::MatrixXd& X,
               const Eigen::VectorXd& y);

 protected:
  // Fit on X_, y_ (already validated and stored); returns the summary.
  virtual FitSummary DoFit(const FitOptions& options, std::uint64_t seed) = 0;
  // Restore from a description on X_, y_ without optimizing; must reproduce Fit's final model
  // bit for bit on the same data.
  virtual void DoRebuild(const nlohmann::json& description) = 0;
  // Smallest number of points the model accepts for dimension d.
  virtual int MinimumPoints(int d) const { return 2; }
  // Throws InputError when x has the wrong size.
  void CheckPoint(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  Eigen::MatrixXd X_;
  Eigen::VectorXd y_;
  FitSummary summary_;
  bool fitted_ = false;
};

// The factory names, in the order the CLI lists them: poly, poly-reduced, kriging,
// kriging-general, kriging-linear, rbf, rbnn, ensemble, ensemble-reduced.
const std::vector<std::string>& SurrogateTypeNames();

// A new, unfitted surrogate; throws InputError naming the valid types for an unknown name.
std::unique_ptr<Surrogate> MakeSurrogate(std::string_view type);

// Fits a new surrogate of `type` (MakeSurrogate + Fit).
std::unique_ptr<Surrogate> FitSurrogate(std::string_view type, const Eigen::MatrixXd& X,
                                        const Eigen::VectorXd& y, const FitOptions& options,
                                        std::uint64_t seed);

// The fitted model described by `description` (from Describe()) on the data (X, y) it was fit
// to, without re-optimizing: predictions are bit-identical to the original fit's. On other data
// (e.g. n - 1 points) it is the model with the same hyperparameters refit to that data. Throws
// InputError for a description that does not match the data's dimension or is malformed.
std::unique_ptr<Surrogate> RebuildSurrogate(const nlohmann::json& description,
                                            const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

// SHA-256 of the bytes of X (column-major) and y, recorded in descriptions for provenance.
std::string DataFingerprint(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

}  // namespace rotorstudy::sbo
