// Error measures, leave-one-out cross-validation (closed form or refits) and robustness.
#include "engine/sbo/validation/accuracy_measures.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/core/seed.h"

namespace rotorstudy::sbo {

const char* ToString(LooMode mode) { return mode == LooMode::kFullRefit ? "refit" : "fixed"; }

LooMode ParseLooMode(const std::string& text) {
  if (text == "fixed") return LooMode::kFixedHyperparameters;
  if (text == "refit") return LooMode::kFullRefit;
  throw InputError(fmt::format("LOO mode '{}' is not fixed or refit", text));
}

double MeanAbsoluteResponse(const Eigen::VectorXd& y) {
  if (y.size() == 0) throw InputError("mean absolute response of an empty vector");
  return y.cwiseAbs().mean();
}

ErrorMeasures ComputeErrors(const Eigen::VectorXd& actual, const Eigen::VectorXd& predicted,
                            double normalizer) {
  if (actual.size() == 0 || actual.size() != predicted.size())
    throw InputError(fmt::format("error measures: {} actual and {} predicted values", actual.size(),
                                 predicted.size()));
  if (!(normalizer > 0.0) || !std::isfinite(normalizer))
    throw InputError(OptionMessage("ComputeErrors.normalizer", OptionValue(normalizer),
                                   "must be finite and > 0"));
  ErrorMeasures e;
  e.count = static_cast<int>(actual.size());
  e.normalizer = normalizer;
  const Eigen::ArrayXd abs_err = (actual - predicted).array().abs();
  const Eigen::ArrayXd rel = abs_err / normalizer;  // Eq. 8.7 / 8.11
  e.average = rel.mean();                           // Eq. 8.8 / 8.12
  e.maximum = rel.maxCoeff();                       // Eq. 8.9 / 8.13
  e.minimum = rel.minCoeff();                       // Eq. 8.10 / 8.14
  e.rmse = std::sqrt(abs_err.square().mean());
  e.mae = abs_err.mean();
  e.max_abs = abs_err.maxCoeff();
  const double sst = (actual.array() - actual.mean()).square().sum();
  e.r_squared =
      sst > 0.0 ? 1.0 - abs_err.square().sum() / sst : std::numeric_limits<double>::quiet_NaN();
  return e;
}

ErrorMeasures TestErrors(const Surrogate& surrogate, const Eigen::MatrixXd& X_test,
                         const Eigen::VectorXd& y_test, double normalizer) {
  if (X_test.rows() != y_test.size())
    throw InputError(
        fmt::format("test errors: {} test points but {} responses", X_test.rows(), y_test.size()));
  const double ybar = std::isnan(normalizer) ? MeanAbsoluteResponse(y_test) : normalizer;
  return ComputeErrors(y_test, surrogate.PredictMany(X_test), ybar);
}

bool LooOptions::IsValid(std::string* why) const {
  if (mode == LooMode::kFullRefit) return fit_options.IsValid(why);
  return true;
}

LooResult LeaveOneOut(const Surrogate& fitted, const LooOptions& options) {
  if (!fitted.IsFitted()) throw InputError("leave-one-out of a surrogate that is not fitted");
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const Eigen::MatrixXd& X = fitted.TrainingInputs();
  const Eigen::VectorXd& y = fitted.TrainingOutputs();
  const Eigen::Index n = X.rows();
  LooResult r;
  r.mode = options.mode;
  if (options.mode == LooMode::kFixedHyperparameters) {
    r.predictions = fitted.LeaveOneOutPredictions();
    r.closed_form = fitted.HasClosedFormLeaveOneOut();
    r.refits = r.closed_form ? 0 : static_cast<int>(n);
  } else {
    r.predictions.resize(n);
    Eigen::MatrixXd Xi(n - 1, X.cols());
    Eigen::VectorXd yi(n - 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index row = 0, w = 0; row < n; ++row) {
        if (row == i) continue;
        Xi.row(w) = X.row(row);
        yi[w++] = y[row];
      }
      const auto model =
          FitSurrogate(fitted.Type(), Xi, yi, options.fit_options,
                       DeriveSeed(options.seed, "loo", static_cast<std::uint64_t>(i)));
      r.predictions[i] = model->Predict(X.row(i).transpose());
    }
    r.refits = static_cast<int>(n);
  }
  r.residuals = y - r.predictions;
  r.press = r.residuals.squaredNorm();
  r.gmse = r.press / static_cast<double>(n);
  return r;
}

ErrorMeasures LooErrors(const LooResult& loo, const Eigen::VectorXd& y, double normalizer) {
  return ComputeErrors(y, loo.predictions, normalizer);
}

ErrorRatio Ratio(const ErrorMeasures& numerator, const ErrorMeasures& denominator) {
  ErrorRatio r;
  r.average = numerator.average / denominator.average;
  r.maximum = numerator.maximum / denominator.maximum;
  return r;
}

Robustness ComputeRobustness(const std::vector<ErrorMeasures>& per_response) {
  Robustness r;
  r.responses = static_cast<int>(per_response.size());
  if (per_response.size() < 2) return r;
  auto variance = [&](auto get) {
    double mean = 0.0;
    for (const auto& e : per_response) mean += get(e);
    mean /= static_cast<double>(per_response.size());
    double s = 0.0;
    for (const auto& e : per_response) s += (get(e) - mean) * (get(e) - mean);
    return s / static_cast<double>(per_response.size() - 1);
  };
  r.average_variance = variance([](const ErrorMeasures& e) { return e.average; });
  r.maximum_variance = variance([](const ErrorMeasures& e) { return e.maximum; });
  return r;
}

}  // namespace rotorstudy::sbo
