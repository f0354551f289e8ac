// Retarded-time root (safeguarded Newton) and the closed-form reception delay; see the header.
#include "engine/rotor/acoustics/retarded_time.h"

#include <cmath>
#include <limits>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor::acoustics {

bool RetardedTimeOptions::IsValid(std::string* message) const {
  if (!(relative_tolerance >= std::numeric_limits<double>::epsilon() / 4.0 &&
        relative_tolerance < 1e-3)) {
    if (message != nullptr) {
      *message = OptionMessage("RetardedTimeOptions.relative_tolerance",
                               std::to_string(relative_tolerance), "not in [eps/4, 1e-3)");
    }
    return false;
  }
  if (max_iterations < 1) {
    if (message != nullptr) {
      *message = OptionMessage("RetardedTimeOptions.max_iterations", std::to_string(max_iterations),
                               "must be >= 1");
    }
    return false;
  }
  return true;
}

double SolveRetardedTime(const SourceTrajectory& trajectory, const Eigen::Vector3d& observer,
                         double observer_time, double sound_speed,
                         const RetardedTimeOptions& options, RetardedTimeSummary* summary) {
  std::string message;
  if (!options.IsValid(&message)) throw InputError(message);
  if (!(sound_speed > 0.0)) {
    throw InputError(OptionMessage("SolveRetardedTime.sound_speed", OptionValue(sound_speed),
                                   "must be > 0 m/s"));
  }
  RetardedTimeSummary local;
  RetardedTimeSummary& sum = summary != nullptr ? *summary : local;
  sum = RetardedTimeSummary{};

  const double t = observer_time;
  Eigen::Vector3d y;
  Eigen::Vector3d v;
  auto g = [&](double tau, double* slope) {
    trajectory(tau, &y, &v);
    const Eigen::Vector3d rv = observer - y;
    const double r = rv.norm();
    if (slope != nullptr) *slope = 1.0 - (r > 0.0 ? v.dot(rv) / (r * sound_speed) : 0.0);
    return tau - t + r / sound_speed;
  };

  // Bracket: g(t) = r/c0 >= 0; step back until g < 0 (doubling the step).
  double hi = t;
  const double g_hi0 = g(hi, nullptr);
  if (g_hi0 == 0.0) {
    sum.termination = RetardedTimeTermination::kConverged;
    return t;
  }
  const double scale = std::max(std::abs(t), g_hi0);
  const double tol = options.relative_tolerance * scale;
  double step = g_hi0;
  double lo = t - step;
  double g_lo = g(lo, nullptr);
  int expansions = 0;
  while (g_lo > 0.0 && expansions < 200) {
    hi = lo;
    step *= 2.0;
    lo = hi - step;
    g_lo = g(lo, nullptr);
    ++expansions;
  }
  if (g_lo == 0.0) {
    sum.termination = RetardedTimeTermination::kConverged;
    return lo;
  }

  // Newton from the linear-in-distance guess, safeguarded by the bracket [lo, hi].
  double tau = lo;
  double slope = 0.0;
  double value = g(tau, &slope);
  for (int it = 0; it < options.max_iterations; ++it) {
    ++sum.iterations;
    if (value < 0.0) {
      lo = tau;
    } else {
      hi = tau;
    }
    double next = slope > 0.0 ? tau - value / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
      ++sum.bisections;
    }
    const double change = std::abs(next - tau);
    tau = next;
    value = g(tau, &slope);
    sum.residual = value;
    if (change <= tol || hi - lo <= tol || std::abs(value) <= tol) {
      sum.termination = RetardedTimeTermination::kConverged;
      return tau;
    }
  }
  sum.termination = RetardedTimeTermination::kMaxIterations;
  return tau;
}

double ReceptionDelay(const Eigen::Vector3d& d, const Eigen::Vector3d& w, double c) {
  const double dw = d.dot(w);
  const double dd = d.squaredNorm();
  const double a = c * c - w.squaredNorm();
  const double disc = std::sqrt(dw * dw + a * dd);
  // s = (dw + disc)/a; for dw < 0 use the conjugate form dd/(disc − dw) to avoid cancellation.
  if (dw >= 0.0) return (dw + disc) / a;
  return dd / (disc - dw);
}

}  // namespace rotorstudy::rotor::acoustics
