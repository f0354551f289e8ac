// Glauert momentum inflow, Drees linear inflow and hover closed forms.
#include "engine/rotor/inflow/momentum_inflow.h"

#include <cmath>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {

FreeStreamRatios ComputeFreeStreamRatios(double v, double alpha_r, double theta_fp,
                                         double tip_speed) {
  const double a = alpha_r - theta_fp;
  return {v * std::cos(a) / tip_speed, v * std::sin(a) / tip_speed};
}

bool MomentumInflowOptions::IsValid(std::string* why) const {
  const OptionCheck check("MomentumInflowOptions", why);
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    return check.Fail("tolerance", tolerance, "must be finite and > 0");
  }
  if (max_iterations < 1) return check.Fail("max_iterations", max_iterations, "must be >= 1");
  return true;
}

MomentumInflowSummary SolveGlauertInflow(double ct, double mu, double lambda_c,
                                         const MomentumInflowOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  MomentumInflowSummary s;
  if (!std::isfinite(ct) || !std::isfinite(mu) || !std::isfinite(lambda_c)) {
    s.termination = InflowTermination::kNonFinite;
    s.message = "non-finite thrust coefficient, advance ratio or climb inflow";
    return s;
  }
  // f(λ) = λ − λ_c − C_T/(2 sqrt(µ² + λ²)), f'(λ) = 1 + C_T λ / (2 (µ² + λ²)^{3/2}).
  double lambda = lambda_c + std::sqrt(std::abs(ct) / 2.0);
  for (int it = 1; it <= options.max_iterations; ++it) {
    const double q = mu * mu + lambda * lambda;
    const double root = std::sqrt(q);
    const double f = lambda - lambda_c - ct / (2.0 * root);
    const double fp = 1.0 + ct * lambda / (2.0 * q * root);
    const double step = f / fp;
    lambda -= step;
    s.iterations = it;
    if (!std::isfinite(lambda)) {
      s.termination = InflowTermination::kNonFinite;
      s.message = "Newton iteration on Glauert's equation produced a non-finite inflow";
      return s;
    }
    if (std::abs(step) <= options.tolerance) {
      s.termination = InflowTermination::kConverged;
      s.message = "converged";
      break;
    }
  }
  const double root = std::sqrt(mu * mu + lambda * lambda);
  s.inflow_ratio = lambda;
  s.induced_ratio = ct / (2.0 * root);
  s.residual = std::abs(lambda - lambda_c - s.induced_ratio);
  if (s.termination != InflowTermination::kConverged) {
    s.termination = InflowTermination::kMaxIterations;
    s.message = "Glauert inflow did not converge in " + std::to_string(options.max_iterations) +
                " Newton iterations (residual " + std::to_string(s.residual) + ")";
  }
  return s;
}

double DreesInflow::Induced(double r, double psi) const {
  return mean_induced * (1.0 + kx * r * std::cos(psi) + ky * r * std::sin(psi));
}

DreesInflow MakeDreesInflow(double mean_induced, double mu, double lambda_c) {
  DreesInflow d;
  d.mean_induced = mean_induced;
  d.climb_inflow = lambda_c;
  const double lambda = lambda_c + mean_induced;
  const double q = std::sqrt(mu * mu + lambda * lambda);
  d.ky = -2.0 * mu;
  if (mu == 0.0 || q == 0.0) {
    d.kx = 0.0;
    d.skew_angle = 0.0;
    return d;
  }
  const double sin_chi = mu / q;
  const double cos_chi = lambda / q;
  d.skew_angle = std::atan2(mu, lambda);
  // (1 − cosχ)/sinχ = sinχ/(1 + cosχ) and µ²/sinχ = µ q; the first form is used for cosχ > 0.
  const double half_tan = cos_chi > 0.0 ? sin_chi / (1.0 + cos_chi) : (1.0 - cos_chi) / sin_chi;
  d.kx = (4.0 / 3.0) * (half_tan - 1.8 * mu * q);
  return d;
}

DreesInflowSolution SolveDreesInflow(double ct, double mu, double lambda_c,
                                     const MomentumInflowOptions& options) {
  DreesInflowSolution s;
  s.momentum = SolveGlauertInflow(ct, mu, lambda_c, options);
  s.inflow = MakeDreesInflow(s.momentum.induced_ratio, mu, lambda_c);
  return s;
}

double HoverMomentumInflow(double ct) { return std::sqrt(ct / 2.0); }

double HoverUntwistedInflow(double pitch, double sigma, double a) {
  const double sa = sigma * a;
  return sa / 16.0 * (std::sqrt(1.0 + 64.0 * pitch / (3.0 * sa)) - 1.0);
}

double HoverCollectiveForThrust(double ct, double sigma, double a) {
  return 6.0 * ct / (sigma * a) + 1.5 * HoverMomentumInflow(ct);
}

double BladeElementThrust(double pitch_75, double lambda, double sigma, double a) {
  return 0.5 * sigma * a * (pitch_75 / 3.0 - lambda / 2.0);
}

}  // namespace rotorstudy::rotor
