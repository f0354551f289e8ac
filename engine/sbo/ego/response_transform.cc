// Response transformations and their cross-validated score; see response_transform.h.
#include "engine/sbo/ego/response_transform.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/sbo/surrogates/kriging.h"

namespace rotorstudy::sbo {

const char* ToString(ResponseTransform t) {
  switch (t) {
    case ResponseTransform::kNone:
      return "none";
    case ResponseTransform::kLog:
      return "log";
    case ResponseTransform::kNegLogNeg:
      return "neg-log-neg";
  }
  return "unknown";
}

const char* ToString(TransformChoice c) {
  switch (c) {
    case TransformChoice::kNone:
      return "none";
    case TransformChoice::kAuto:
      return "auto";
    case TransformChoice::kLog:
      return "log";
    case TransformChoice::kNegLogNeg:
      return "neg-log-neg";
  }
  return "unknown";
}

bool ParseTransformChoice(std::string_view text, TransformChoice* out) {
  for (TransformChoice c : {TransformChoice::kNone, TransformChoice::kAuto, TransformChoice::kLog,
                            TransformChoice::kNegLogNeg})
    if (text == ToString(c)) {
      *out = c;
      return true;
    }
  return false;
}

double ApplyTransform(ResponseTransform t, double y) {
  switch (t) {
    case ResponseTransform::kLog:
      return std::log(y);
    case ResponseTransform::kNegLogNeg:
      return -std::log(-y);
    case ResponseTransform::kNone:
      break;
  }
  return y;
}

double InverseTransform(ResponseTransform t, double z) {
  switch (t) {
    case ResponseTransform::kLog:
      return std::exp(z);
    case ResponseTransform::kNegLogNeg:
      return -std::exp(-z);
    case ResponseTransform::kNone:
      break;
  }
  return z;
}

double LogJacobian(ResponseTransform t, double y) {
  // d log y / dy = 1 / y; d(-log(-y))/dy = -1 / y = 1 / |y|.
  return t == ResponseTransform::kNone ? 0.0 : -std::log(std::abs(y));
}

bool TransformAdmissible(ResponseTransform t, const Eigen::VectorXd& y) {
  if (t == ResponseTransform::kLog) return y.size() > 0 && (y.array() > 0.0).all();
  if (t == ResponseTransform::kNegLogNeg) return y.size() > 0 && (y.array() < 0.0).all();
  return true;
}

Eigen::VectorXd ApplyTransform(ResponseTransform t, const Eigen::VectorXd& y) {
  Eigen::VectorXd z(y.size());
  for (Eigen::Index i = 0; i < y.size(); ++i) z[i] = ApplyTransform(t, y[i]);
  return z;
}

double LeaveOneOutLogDensity(const Surrogate& s, ResponseTransform t, const Eigen::VectorXd& y) {
  const Eigen::VectorXd& z = s.TrainingOutputs();
  const Eigen::VectorXd m = s.LeaveOneOutPredictions();
  Eigen::VectorXd v;
  if (const auto* k = dynamic_cast<const KrigingSurrogate*>(&s)) v = k->LeaveOneOutVariances();
  if (v.size() != z.size()) {
    const double mse = (z - m).squaredNorm() / static_cast<double>(z.size());
    v = Eigen::VectorXd::Constant(z.size(), mse);
  }
  const double floor = 1e-300;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double vi = std::max(v[i], floor);
    const double r = z[i] - m[i];
    sum += -0.5 * (std::log(2.0 * std::numbers::pi * vi) + r * r / vi) + LogJacobian(t, y[i]);
  }
  return std::isfinite(sum) ? sum : -std::numeric_limits<double>::infinity();
}

}  // namespace rotorstudy::sbo
