// Hover equilibrium, linearization and eigen-analysis; see hover_stability.h.
#include "engine/rotor/stability/hover_stability.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/inflow/momentum_inflow.h"

namespace rotorstudy::rotor {

namespace {

double Solidity(const BladeAeroelasticModel& m, int nb) {
  return nb * m.chord() / (std::numbers::pi * m.radius());
}

double ThrustCoefficient(const BladeAeroelasticModel& m, int nb, double thrust_n) {
  const double vt = m.omega() * m.radius();
  return thrust_n /
         (m.options().air_density * std::numbers::pi * m.radius() * m.radius() * vt * vt);
}

struct EquilibriumProblem {
  const BladeAeroelasticModel& model;
  const HoverStabilityOptions& options;
  FlightInputs flight;
  std::vector<double> state, dstate;
  BladeSnapshot snapshot;

  EquilibriumProblem(const BladeAeroelasticModel& m, const HoverStabilityOptions& o, double lambda)
      : model(m),
        options(o),
        flight{0.0, InflowModel::Uniform(lambda)},
        state(m.StateSize(), 0.0),
        dstate(m.StateSize(), 0.0),
        snapshot(m.MakeSnapshot()) {}

  // u = [y (n), θ0]; r = [modal accelerations d²y/dψ² (y_k for frozen modes), thrust error].
  Eigen::VectorXd Residual(const Eigen::VectorXd& u) {
    const int n = model.num_modes();
    std::fill(state.begin(), state.end(), 0.0);
    for (int k = 0; k < n; ++k) state[k] = u(k);
    model.Evaluate(0.0, state.data(), BladeControls{u(n), 0.0, 0.0}, flight, nullptr, dstate.data(),
                   &snapshot);
    Eigen::VectorXd r(n + 1);
    for (int k = 0; k < n; ++k) r(k) = model.IsFrozen(k) ? u(k) : dstate[n + k];
    const double ct =
        ThrustCoefficient(model, options.num_blades, options.num_blades * snapshot.root.force.z());
    r(n) = (ct - options.thrust_coefficient) / std::max(options.thrust_coefficient, 1e-3);
    return r;
  }
};

}  // namespace

bool HoverStabilityOptions::IsValid(std::string* why) const {
  const OptionCheck check("HoverStabilityOptions", why);
  if (!(thrust_coefficient >= 0.0 && thrust_coefficient < 0.05)) {
    return check.Fail("thrust_coefficient", thrust_coefficient, "must be in [0, 0.05)");
  }
  if (num_blades < 1) return check.Fail("num_blades", num_blades, "must be >= 1");
  if (!(min_damping >= 0.0) || !std::isfinite(min_damping)) {
    return check.Fail("min_damping", min_damping, "must be finite and >= 0");
  }
  if (max_iterations < 1) return check.Fail("max_iterations", max_iterations, "must be >= 1");
  if (!(tolerance > 0.0)) return check.Fail("tolerance", tolerance, "must be > 0");
  if (!(jacobian_step > 0.0 && jacobian_step < 1e-2)) {
    return check.Fail("jacobian_step", jacobian_step, "must be in (0, 0.01)");
  }
  return model.IsValid(why);
}

const StabilityMode* HoverStabilitySummary::Find(const std::string& name) const {
  for (const StabilityMode& m : modes) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

AeroelasticOptions StabilityModelOptions(const HoverStabilityOptions& options) {
  AeroelasticOptions o = options.model;
  o.dynamic_stall = false;
  if (options.aerodynamics == StabilityAerodynamics::kRfa) {
    o.attached_flow = AttachedFlowModel::kUnsteadyRfa;
    // Compressible indicial lift, gain 1/β and poles γβ² (Leishman 1988; docs/physics.md §3.3).
    o.mach_scaled_lags = true;
  } else {
    o.attached_flow = AttachedFlowModel::kQuasiSteady;
    o.prandtl_glauert = false;
  }
  return o;
}

HoverStabilitySummary AnalyzeHoverStability(const BladeAnalysis& blade, double chord_m,
                                            const HoverStabilityOptions& options,
                                            std::function<double(double)> ref_axis) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const BladeAeroelasticModel model(blade, chord_m, StabilityModelOptions(options),
                                    std::move(ref_axis));
  return AnalyzeHoverStability(model, options);
}

HoverStabilitySummary AnalyzeHoverStability(const BladeAeroelasticModel& model,
                                            const HoverStabilityOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  HoverStabilitySummary out;
  const int n = model.num_modes();
  const double lambda = HoverMomentumInflow(options.thrust_coefficient);
  EquilibriumProblem problem(model, options, lambda);

  // 1. Static equilibrium (seed §6.7 step 1): Newton with a forward-difference Jacobian.
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n + 1);
  {
    const double sigma = Solidity(model, options.num_blades);
    const double theta75 = HoverCollectiveForThrust(options.thrust_coefficient, sigma,
                                                    model.options().lift_curve_slope);
    const double s75 = (0.75 * model.radius() - model.root_offset()) / model.blade_length();
    u(n) = theta75 - model.PretwistAt(s75);
  }
  Eigen::VectorXd r = problem.Residual(u);
  double norm = r.lpNorm<Eigen::Infinity>();
  HoverEquilibrium& eq = out.equilibrium;
  constexpr double kStep = 1e-7;
  for (eq.iterations = 0; eq.iterations < options.max_iterations && norm > options.tolerance;
       ++eq.iterations) {
    Eigen::MatrixXd jac(n + 1, n + 1);
    for (int j = 0; j <= n; ++j) {
      Eigen::VectorXd up = u;
      up(j) += kStep;
      jac.col(j) = (problem.Residual(up) - r) / kStep;
    }
    const Eigen::VectorXd du = jac.partialPivLu().solve(-r);
    if (!du.allFinite()) break;
    double t = 1.0;
    Eigen::VectorXd u_new, r_new;
    for (int ls = 0; ls < 8; ++ls, t *= 0.5) {
      u_new = u + t * du;
      r_new = problem.Residual(u_new);
      if (r_new.allFinite() && r_new.lpNorm<Eigen::Infinity>() < norm) break;
    }
    if (!r_new.allFinite()) break;
    u = u_new;
    r = r_new;
    norm = r.lpNorm<Eigen::Infinity>();
  }
  eq.residual = norm;
  eq.converged = std::isfinite(norm) && norm <= options.tolerance;
  eq.collective_rad = u(n);
  eq.inflow_ratio = lambda;
  eq.y.assign(u.data(), u.data() + n);
  problem.Residual(u);
  eq.thrust_coefficient = ThrustCoefficient(model, options.num_blades,
                                            options.num_blades * problem.snapshot.root.force.z());
  if (!eq.converged) {
    out.termination = StabilityTermination::kNoEquilibrium;
    out.message = fmt::format(
        "no hover equilibrium at C_T = {}: scaled residual {:.3g} after {} Newton iterations",
        options.thrust_coefficient, norm, eq.iterations);
    return out;
  }

  // 2. Linearization about the equilibrium (Eqs. 6.52–6.62): central differences of the
  // first-order right-hand side in the active states (frozen modes removed).
  const int ns = model.StateSize();
  std::vector<int> active;
  for (int i = 0; i < ns; ++i) {
    const bool frozen = (i < 2 * n) && model.IsFrozen(i % n);
    if (!frozen) active.push_back(i);
  }
  const int na = static_cast<int>(active.size());
  std::vector<double> z0(ns, 0.0), zp(ns), fp(ns), fm(ns);
  for (int k = 0; k < n; ++k) z0[k] = eq.y[k];
  const BladeControls controls{eq.collective_rad, 0.0, 0.0};
  Eigen::MatrixXd a(na, na);
  for (int jj = 0; jj < na; ++jj) {
    const int j = active[jj];
    const double h = options.jacobian_step * std::max(1.0, std::abs(z0[j]));
    zp = z0;
    zp[j] = z0[j] + h;
    model.Derivative(0.0, zp.data(), controls, problem.flight, nullptr, fp.data());
    zp[j] = z0[j] - h;
    model.Derivative(0.0, zp.data(), controls, problem.flight, nullptr, fm.data());
    for (int ii = 0; ii < na; ++ii) {
      const int i = active[ii];
      a(ii, jj) = (fp[i] - fm[i]) / (2.0 * h);
    }
  }
  out.system_size = na;

  // 3. Eigenvalues (per rev, since the independent variable is ψ) and mode identification by the
  // structural energy M_kk(|λ|² + ν_k²)|v_k|² of each eigenvector.
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, true);
  if (solver.info() != Eigen::Success) {
    out.termination = StabilityTermination::kNoEquilibrium;
    out.message = "eigenvalue solver did not converge";
    return out;
  }
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  out.eigenvalues.assign(values.data(), values.data() + na);
  std::vector<int> y_row(n, -1);
  for (int ii = 0; ii < na; ++ii) {
    if (active[ii] < n) y_row[active[ii]] = ii;
  }
  const ModalModel& mm = model.modal();
  // Each eigenvector's structural energy fractions and its structural share of the unit norm.
  std::vector<std::vector<double>> fractions(na, std::vector<double>(n, 0.0));
  std::vector<double> structural_share(na, 0.0);
  for (int e = 0; e < na; ++e) {
    if (values(e).imag() < -1e-9) continue;
    double total = 0.0, norm_y = 0.0;
    const double l2 = std::norm(values(e));
    for (int ii = 0; ii < na; ++ii) {
      if (active[ii] < 2 * n) norm_y += std::norm(vectors(ii, e));
    }
    for (int k = 0; k < n; ++k) {
      if (y_row[k] < 0) continue;
      fractions[e][k] = mm.mass(k, k) * (l2 + mm.modes[k].per_rev * mm.modes[k].per_rev) *
                        std::norm(vectors(y_row[k], e));
      total += fractions[e][k];
    }
    if (total > 0.0) {
      for (double& f : fractions[e]) f /= total;
    }
    structural_share[e] = norm_y / std::max(vectors.col(e).squaredNorm(), 1e-300);
  }
  struct Candidate {
    int eig;
    int mode;
    double score;
  };
  std::vector<int> mode_eig(n, -1);
  std::vector<char> used(na, 0);
  // Stage 1: oscillatory eigenvalues (Im > 0) by the largest energy fraction; stage 2: modes left
  // without one (divergence, overdamping) take the real eigenvalue whose eigenvector is most
  // structural and most of that mode.
  for (int stage = 0; stage < 2; ++stage) {
    std::vector<Candidate> candidates;
    for (int e = 0; e < na; ++e) {
      if (used[e]) continue;
      const bool oscillatory = values(e).imag() > 1e-6;
      const bool real = std::abs(values(e).imag()) <= 1e-6;
      if ((stage == 0 && !oscillatory) || (stage == 1 && !real)) continue;
      for (int k = 0; k < n; ++k) {
        if (y_row[k] < 0 || mode_eig[k] >= 0) continue;
        const double score = fractions[e][k] * (stage == 0 ? 1.0 : structural_share[e]);
        candidates.push_back({e, k, score});
      }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
    for (const Candidate& c : candidates) {
      if (mode_eig[c.mode] >= 0 || used[c.eig]) continue;
      mode_eig[c.mode] = c.eig;
      used[c.eig] = 1;
    }
  }
  // Margins (Eq. 7.9): per mode, and the worst over every eigenvalue that is not assigned to a
  // mode outside margin_modes, so an unidentified instability still counts.
  auto counts = [&](const std::string& name) {
    return options.margin_modes.empty() ||
           std::find(options.margin_modes.begin(), options.margin_modes.end(), name) !=
               options.margin_modes.end();
  };
  std::vector<std::string> eig_mode(na);
  for (int k = 0; k < n; ++k) {
    const int e = mode_eig[k];
    if (e < 0) continue;
    eig_mode[e] = mm.modes[k].Name();
    // The conjugate partner belongs to the same mode.
    int partner = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int f = 0; f < na; ++f) {
      const double d = std::abs(values(f) - std::conj(values(e)));
      if (f != e && d < best && eig_mode[f].empty()) {
        best = d;
        partner = f;
      }
    }
    if (partner >= 0 && values(e).imag() > 1e-6 && best <= 1e-8 * (1.0 + std::abs(values(e)))) {
      eig_mode[partner] = eig_mode[e];
    }
  }
  out.stability_margin = -std::numeric_limits<double>::infinity();
  for (int e = 0; e < na; ++e) {
    const std::string& name = eig_mode[e];
    if (!name.empty() && !counts(name)) continue;
    const double g = values(e).real() + options.min_damping;
    if (g > out.stability_margin) {
      out.stability_margin = g;
      out.critical_mode = name.empty() ? "unidentified" : name;
    }
  }
  for (int k = 0; k < n; ++k) {
    if (model.IsFrozen(k)) continue;
    StabilityMode sm;
    sm.name = mm.modes[k].Name();
    if (mode_eig[k] >= 0) {
      sm.identified = true;
      sm.eigenvalue = values(mode_eig[k]);
      sm.participation = fractions[mode_eig[k]][k];
      sm.margin = sm.eigenvalue.real() + options.min_damping;
    } else {
      sm.eigenvalue = std::complex<double>(std::numeric_limits<double>::quiet_NaN(), 0.0);
      sm.margin = std::numeric_limits<double>::quiet_NaN();
    }
    out.modes.push_back(sm);
  }
  out.state_matrix = std::move(a);
  out.termination = StabilityTermination::kConverged;
  out.message = fmt::format("worst margin {:.4g} ({}), {} states", out.stability_margin,
                            out.critical_mode, na);
  return out;
}

std::vector<RootLocusPoint> HoverRootLocus(const BladeAeroelasticModel& model,
                                           const HoverStabilityOptions& options,
                                           const std::vector<double>& ct_over_sigma) {
  std::vector<RootLocusPoint> out;
  const double sigma = Solidity(model, options.num_blades);
  for (double value : ct_over_sigma) {
    HoverStabilityOptions o = options;
    o.thrust_coefficient = value * sigma;
    out.push_back({value, AnalyzeHoverStability(model, o)});
  }
  return out;
}

}  // namespace rotorstudy::rotor
