// Monotone transformations of a single objective before it is modelled (Jones, Schonlau & Welch
// 1998, §6: log y for Goldstein-Price, -log(-y) for the Hartmann functions, chosen by
// cross-validation), and the automatic choice among them: each admissible transformation is fit
// and scored by its leave-one-out predictive log density in the objective's own units (the
// Jacobian of the transformation included, so the scores are comparable), the best kept.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "engine/sbo/surrogates/surrogate.h"

namespace rotorstudy::sbo {

enum class ResponseTransform : int {
  kNone = 0,
  kLog = 1,        // z = log y, for y > 0
  kNegLogNeg = 2,  // z = -log(-y), for y < 0
};
const char* ToString(ResponseTransform t);  // "none", "log", "neg-log-neg"

// What EgoSettings asks for: a fixed transformation, or the cross-validated choice.
enum class TransformChoice : int {
  kNone = 0,  // the objective as it is (runs recorded before issue 19)
  kAuto = 1,  // the best leave-one-out predictive density among the admissible ones
  kLog = 2,
  kNegLogNeg = 3,
};
const char* ToString(TransformChoice c);  // "none", "auto", "log", "neg-log-neg"
// Parses ToString's names; false for anything else.
bool ParseTransformChoice(std::string_view text, TransformChoice* out);

// z = t(y) (both increasing, so minimizers and the order of values are kept).
double ApplyTransform(ResponseTransform t, double y);
// y = t^-1(z).
double InverseTransform(ResponseTransform t, double z);
// ln |dz/dy| at y.
double LogJacobian(ResponseTransform t, double y);
// Whether t is defined at every entry of y (log: all > 0; neg-log-neg: all < 0).
bool TransformAdmissible(ResponseTransform t, const Eigen::VectorXd& y);
Eigen::VectorXd ApplyTransform(ResponseTransform t, const Eigen::VectorXd& y);

// Sum over the data of ln p(y_i | the other points) in the units of y, for a surrogate fitted to
// z = t(y): the leave-one-out prediction (mean m_i, variance v_i, in z units; kriging: Dubrule
// 1983 with the hyperparameters fixed) gives ln N(z_i; m_i, v_i) + ln |t'(y_i)|. Surrogates without
// a closed-form leave-one-out variance use the mean squared leave-one-out residual for every v_i.
double LeaveOneOutLogDensity(const Surrogate& fitted_to_z, ResponseTransform t,
                             const Eigen::VectorXd& y);

}  // namespace rotorstudy::sbo
