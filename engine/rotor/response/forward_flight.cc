// Coupled trim / periodic response by shooting and Broyden's method; see forward_flight.h.
#include "engine/rotor/response/forward_flight.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>

#include "engine/core/constants.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/inflow/momentum_inflow.h"
#include "engine/rotor/response/blade_integrator.h"
#include "engine/rotor/solvers/blade_time_integrator.h"
#include "engine/rotor/solvers/trim_solver.h"

namespace rotorstudy::rotor {

namespace {

// ForwardFlightOptions::wake_load_tolerance between two consecutive wake updates: J_V relative
// to itself, each 4/rev force (moment) magnitude relative to the largest force (moment).
bool LoadsStationary(const WakeUpdateRecord& before, const WakeUpdateRecord& after,
                     double tolerance) {
  if (!(std::abs(after.j_v - before.j_v) <= tolerance * std::abs(after.j_v))) return false;
  const auto group = [tolerance](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    const double scale = std::max({a[0], a[1], a[2]});
    for (int c = 0; c < 3; ++c) {
      if (!(std::abs(a[c] - b[c]) <= tolerance * scale)) return false;
    }
    return true;
  };
  return group(after.vibratory_nd.force_magnitude, before.vibratory_nd.force_magnitude) &&
         group(after.vibratory_nd.moment_magnitude, before.vibratory_nd.moment_magnitude);
}

// 4/rev load c of a record: the force magnitudes (c = 0–2), then the moment magnitudes (3–5).
double LoadComponent(const WakeUpdateRecord& w, int c) {
  return c < 3 ? w.vibratory_nd.force_magnitude[c] : w.vibratory_nd.moment_magnitude[c - 3];
}

// ForwardFlightOptions::wake_load_band over the last wake_load_band_updates records of history.
bool LoadBandMet(const std::vector<WakeUpdateRecord>& history, const ForwardFlightOptions& o) {
  const int k = o.wake_load_band_updates;
  if (o.wake_load_band <= 0.0 || k < 2 || static_cast<int>(history.size()) < k) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double j_min = kInf, j_max = -kInf, j_sum = 0.0;
  std::array<double, 6> lo, hi;
  lo.fill(kInf);
  hi.fill(-kInf);
  std::array<double, 2> scale{};  // the largest force, the largest moment
  for (const WakeUpdateRecord& w : std::span(history).last(static_cast<std::size_t>(k))) {
    if (!w.full_tolerance || !(w.circulation_residual <= o.wake_load_band_residual)) return false;
    j_min = std::min(j_min, w.j_v);
    j_max = std::max(j_max, w.j_v);
    j_sum += w.j_v;
    for (int c = 0; c < 6; ++c) {
      const double v = LoadComponent(w, c);
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
      scale[c / 3] = std::max(scale[c / 3], v);
    }
  }
  if (!(j_max - j_min <= o.wake_load_band * j_sum / k)) return false;
  for (int c = 0; c < 6; ++c) {
    if (!(hi[c] - lo[c] <= o.wake_load_band * scale[c / 3])) return false;
  }
  return true;
}

// U_T / ΩR below which a station is left out of the wake residual (Solver::WakeMap).
constexpr double kResidualMinTangential = 0.1;

int StepsPerRevolution(double step_deg) { return static_cast<int>(std::lround(360.0 / step_deg)); }

bool DividesRevolution(double step_deg, int multiple) {
  const int n = StepsPerRevolution(step_deg);
  return n > 0 && std::abs(n * step_deg - 360.0) < 1e-9 && n % multiple == 0;
}

// Position of the elastic-axis point at x [m] on the deflected blade in the hub frame [m]
// (seed Eq. 2.1–2.4: B → rotating by Tbrᵀ, rotating → hub by the azimuth).
Eigen::Vector3d HubPosition(const BladeAeroelasticModel& m, double psi, double pitch, double x,
                            const FieldVector& f) {
  const double sb = std::sin(m.precone()), cb = std::cos(m.precone());
  const double st = std::sin(pitch), ct = std::cos(pitch);
  Eigen::Matrix3d rx, ry;
  rx << 1, 0, 0, 0, ct, st, 0, -st, ct;
  ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
  const Eigen::Vector3d root = m.root_offset() * Eigen::Vector3d(cb, -st * sb, -ct * sb);
  const Eigen::Vector3d p_b = root + Eigen::Vector3d(x + f(kFieldU), f(kFieldV), f(kFieldW));
  const Eigen::Vector3d p_r = (rx * ry).transpose() * p_b;
  const double c = std::cos(psi), s = std::sin(psi);
  return Eigen::Vector3d(p_r.x() * c - p_r.y() * s, p_r.x() * s + p_r.y() * c, p_r.z());
}

class Solver {
 public:
  Solver(const BladeAeroelasticModel& model, int nb, double m0, const FlightCondition& flight,
         const AircraftParameters& aircraft, const ForwardFlightOptions& options,
         const std::atomic<bool>* cancel)
      : model_(model),
        nb_(nb),
        m0_(m0),
        flight_(flight),
        aircraft_(aircraft),
        options_(options),
        cancel_(cancel),
        integrator_(model, options.integration),
        jacobian_integrator_(model) {
    for (int k = 0; k < model.num_modes(); ++k) {
      if (!model.IsFrozen(k)) active_.push_back(k);
    }
    na_ = static_cast<int>(active_.size());
    nu_ = 2 * na_ + 4;
    state_.assign(model.StateSize(), 0.0);
    switches_ = model.AttachedSwitches();
    const double vt = model.omega() * model.radius();
    const double area = std::numbers::pi * model.radius() * model.radius();
    q_area_ = model.options().air_density * area * vt * vt;
    weight_ = aircraft.weight_coefficient * q_area_;
    drag_ = 0.5 * model.options().air_density * std::pow(flight.speed_ratio * vt, 2) * area *
            aircraft.fuselage_drag_coefficient;
  }

  ForwardFlightResult Run();

 private:
  struct Evaluation {
    Eigen::VectorXd residual;
    TrimBalance balance;
    HubLoads mean;
    bool finite = true;
  };

  bool Cancelled() const { return cancel_ != nullptr && cancel_->load(); }
  TrimVariables Trim(const Eigen::VectorXd& z) const {
    TrimVariables t;
    t.shaft_angle = z(2 * na_);
    t.collective = z(2 * na_ + 1);
    t.cyclic_cos = z(2 * na_ + 2);
    t.cyclic_sin = z(2 * na_ + 3);
    return t;
  }
  double RequiredThrustCoefficient(double alpha) const {
    return (weight_ * std::cos(alpha) * std::cos(roll_) +
            drag_ * std::sin(alpha - flight_.flight_path_angle)) /
           q_area_;
  }
  FlightInputs Flight(double alpha, bool* ok) const;
  // One revolution at step_deg by the production integrator (options_.integration), or by RK4
  // (`production` false: the Broyden Jacobian's coarse revolutions).
  Evaluation Revolution(const Eigen::VectorXd& z, double step_deg, bool accept, bool record,
                        bool production = true);
  // Forward differences of revolutions at `step` [deg] from the carried state.
  bool Jacobian(const Eigen::VectorXd& z, double step, bool production, Eigen::MatrixXd* jac);
  ResponseTermination Stage(double tolerance_scale, Eigen::VectorXd* z, Evaluation* last);
  void BuildWake(double alpha);
  // One update of the wake–trim fixed point (see ForwardFlightOptions::wake_updates).
  FixedPointStep WakeMap(const std::vector<double>& u, std::vector<double>* g, bool final_trim);
  ResponseTermination SolveWake(std::string* stage);
  WakeUpdateRecord LoadsOfLastRevolution() const;
  void Finish(const Eigen::VectorXd& z, const Evaluation& e);
  // The warm start (ForwardFlightOptions::initial_solution): sets the iterate, the carried
  // states, the Jacobian and the wake's placement; true with a free wake.
  bool WarmStart(Eigen::VectorXd* z);
  ForwardFlightResult RunFrom();
  // The recorded revolution at the final iterate z_, the result and its message.
  ForwardFlightResult Complete(ResponseTermination t, const std::string& stage);
  std::shared_ptr<const ForwardFlightStart> FinalState(const Eigen::VectorXd& z) const;

  const BladeAeroelasticModel& model_;
  int nb_;
  double m0_;
  FlightCondition flight_;
  AircraftParameters aircraft_;
  ForwardFlightOptions options_;
  const std::atomic<bool>* cancel_;
  BladeTimeIntegrator integrator_;       // the revolutions at the production step
  BladeIntegrator jacobian_integrator_;  // RK4 revolutions of the Broyden Jacobian
  std::vector<int> active_;
  int na_ = 0, nu_ = 0;
  double q_area_ = 0.0, weight_ = 0.0, drag_ = 0.0;
  // Carried between accepted revolutions: aerodynamic states, stall switches and roll angle.
  std::vector<double> state_;
  std::vector<StallSwitch> switches_;
  double roll_ = 0.0;
  // Inflow.
  bool use_table_ = false;
  std::unique_ptr<RotorWake> wake_;
  InflowTable table_;
  std::vector<double> wake_gamma_;           // J × M of the last accepted revolution
  std::vector<std::vector<double>> wake_y_;  // modal coordinates at the J wake azimuths
  std::vector<double> wake_pitch_;
  std::vector<BladeRootLoads> accepted_root_;  // root loads of the last accepted revolution
  // Wake–trim fixed point: the trim iterate and its last evaluation, the failure of a stage.
  Eigen::VectorXd z_;
  Evaluation last_;
  ResponseTermination wake_failure_ = ResponseTermination::kConverged;
  std::string integration_failure_;  // why CVODE stopped in the last revolution it failed
  double previous_residual_ = 1.0;
  // The trim's Jacobian, reused across wake updates.
  TrimJacobian trim_jac_;
  ForwardFlightResult result_;
};

FlightInputs Solver::Flight(double alpha, bool* ok) const {
  const double gamma = alpha - flight_.flight_path_angle;
  const double mu = flight_.speed_ratio * std::cos(gamma);
  const double lc = flight_.speed_ratio * std::sin(gamma);
  FlightInputs f;
  f.advance_ratio = mu;
  *ok = true;
  if (use_table_) {
    f.inflow = InflowModel::WakeTable(&table_, lc, model_.omega() * model_.radius());
  } else {
    const DreesInflowSolution d = SolveDreesInflow(RequiredThrustCoefficient(alpha), mu, lc);
    if (!d.momentum.converged()) {
      *ok = false;
      f.inflow = InflowModel::Uniform(lc + std::sqrt(0.5 * RequiredThrustCoefficient(alpha)));
    } else {
      f.inflow = InflowModel::Drees(d.inflow);
    }
  }
  return f;
}

Solver::Evaluation Solver::Revolution(const Eigen::VectorXd& z, double step_deg, bool accept,
                                      bool record, bool production) {
  const int n = model_.num_modes();
  const int steps = StepsPerRevolution(step_deg);
  const double dpsi = kTwoPi / steps;
  const TrimVariables trim = Trim(z);
  bool inflow_ok = true;
  const FlightInputs flight = Flight(trim.shaft_angle, &inflow_ok);
  const BladeControls controls{trim.collective, trim.cyclic_cos, trim.cyclic_sin};
  std::vector<double> state = state_;
  std::vector<StallSwitch> switches = switches_;
  for (int i = 0; i < na_; ++i) {
    state[active_[i]] = z(i);
    state[n + active_[i]] = z(na_ + i);
  }
  const Eigen::VectorXd y0 = z.head(2 * na_);

  const int record_every =
      std::max(1, static_cast<int>(std::lround(options_.record_azimuth_step_deg / step_deg)));
  const bool capture_wake = accept && options_.inflow == ForwardInflow::kFreeWake;
  const int wake_every =
      std::max(1, static_cast<int>(std::lround(options_.wake.azimuth_step_deg / step_deg)));
  const int ns = model_.num_strips();
  if (capture_wake) {
    const int j = steps / wake_every;
    wake_gamma_.assign(static_cast<std::size_t>(j) * ns, 0.0);
    wake_y_.assign(j, std::vector<double>(n, 0.0));
    wake_pitch_.assign(j, 0.0);
  }
  if (record) {
    ForwardFlightResult& r = result_;
    r.psi.clear();
    r.root_loads.clear();
    r.tip_deflection.clear();
    r.tip_twist.clear();
    r.flaps.clear();
    r.record_psi.clear();
    r.record_y.clear();
    r.record_pitch.clear();
    r.record_strips.clear();
    r.record_section_loads.clear();
    r.acoustic_sources.clear();
  }
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  std::vector<BladeRootLoads> root;
  if (accept) root.reserve(steps);
  long long forward_samples = 0, stalled_samples = 0;  // for ForwardFlightResult::stall_fraction
  auto recorder = [&](int s, double psi, const double* x, const BladeSnapshot& snap) {
    if (accept) root.push_back(snap.root);
    const HubLoads fixed = RotatingToFixed(snap.root, psi);
    force += fixed.force;
    moment += fixed.moment;
    if (record) {
      ForwardFlightResult& r = result_;
      for (const StripSample& strip : snap.strips) {
        if (strip.reverse_flow) continue;
        ++forward_samples;
        if (strip.separated) ++stalled_samples;
      }
      r.psi.push_back(psi);
      r.root_loads.push_back(snap.root);
      r.tip_deflection.push_back(snap.tip_deflection);
      r.tip_twist.push_back(snap.tip_twist_rad);
      if (options_.record_acoustic_sources) {
        r.acoustic_sources.emplace_back();
        model_.AcousticSamples(psi, x, controls, flight, switches.data(),
                               &r.acoustic_sources.back());
      }
      if (!snap.flaps.empty()) r.flaps.push_back(snap.flaps);
      if (s % record_every == 0) {
        r.record_psi.push_back(psi);
        r.record_y.emplace_back(x, x + n);
        r.record_pitch.push_back(controls.Pitch(psi));
        r.record_strips.push_back(snap.strips);
        r.record_section_loads.push_back(snap.section_loads);
      }
    }
    if (capture_wake && s % wake_every == 0) {
      const int j = s / wake_every;
      if (!options_.wake_circulation_average) {
        for (int i = 0; i < ns; ++i) wake_gamma_[j * ns + i] = snap.strips[i].circulation;
      }
      wake_y_[j].assign(x, x + n);
      wake_pitch_[j] = controls.Pitch(psi);
    }
    if (capture_wake && options_.wake_circulation_average) {
      // Box mean over ψ_j ± Δψ_w/2 (half weight at the ends): the wake element released at ψ_j
      // stands for the vorticity shed over its interval, not for the instant ψ_j.
      const int r = s % wake_every;
      const int j_count = steps / wake_every;
      auto add = [&](int j, double w) {
        j = (j + j_count) % j_count;
        for (int i = 0; i < ns; ++i) wake_gamma_[j * ns + i] += w * snap.strips[i].circulation;
      };
      const double unit = 1.0 / wake_every;
      if (2 * r == wake_every) {
        add(s / wake_every, 0.5 * unit);
        add(s / wake_every + 1, 0.5 * unit);
      } else {
        add(2 * r < wake_every ? s / wake_every : s / wake_every + 1, unit);
      }
    }
  };
  bool integrated = true;
  if (production) {
    const long long before = integrator_.rhs_evaluations();
    std::string why;
    integrated = integrator_.Integrate(0.0, dpsi, steps, controls, flight, state.data(),
                                       switches.data(), recorder, &why);
    if (!integrated) integration_failure_ = why;
    result_.rhs_evaluations += integrator_.rhs_evaluations() - before;
  } else {
    const long long before = jacobian_integrator_.rhs_evaluations();
    jacobian_integrator_.Integrate(0.0, dpsi, steps, controls, flight, state.data(),
                                   switches.data(), recorder);
    result_.rhs_evaluations += jacobian_integrator_.rhs_evaluations() - before;
  }
  ++result_.revolutions;
  if (record) {
    result_.stall_fraction =
        forward_samples > 0 ? static_cast<double>(stalled_samples) / forward_samples : 0.0;
  }

  Evaluation e;
  e.mean.force = (static_cast<double>(nb_) / steps) * force;
  e.mean.moment = (static_cast<double>(nb_) / steps) * moment;
  TrimFlight tf{weight_, drag_, model_.radius(), flight_.flight_path_angle};
  e.balance = EvaluateTrimBalance(e.mean, trim.shaft_angle, tf, aircraft_);
  e.residual.resize(nu_);
  for (int i = 0; i < na_; ++i) {
    e.residual(i) = state[active_[i]] - y0(i);
    e.residual(na_ + i) = state[n + active_[i]] - y0(na_ + i);
  }
  e.residual(2 * na_ + 0) = e.balance.residuals[0];  // pitch
  e.residual(2 * na_ + 1) = e.balance.residuals[1];  // roll
  e.residual(2 * na_ + 2) = e.balance.residuals[3];  // vertical
  e.residual(2 * na_ + 3) = e.balance.residuals[4];  // longitudinal
  e.finite = inflow_ok && integrated && e.residual.allFinite();
  for (double v : state) {
    if (!std::isfinite(v)) e.finite = false;
  }
  if (accept && e.finite) {
    state_ = state;
    switches_ = switches;
    roll_ = e.balance.roll;
    accepted_root_ = std::move(root);
  }
  return e;
}

bool Solver::Jacobian(const Eigen::VectorXd& z, double step, bool production,
                      Eigen::MatrixXd* jac) {
  const Evaluation base = Revolution(z, step, false, false, production);
  if (!base.finite) return false;
  jac->resize(nu_, nu_);
  for (int j = 0; j < nu_; ++j) {
    if (Cancelled()) return false;
    const double h = 1e-4 * std::max(1.0, std::abs(z(j)));
    Eigen::VectorXd zp = z;
    zp(j) += h;
    const Evaluation e = Revolution(zp, step, false, false, production);
    if (!e.finite) return false;
    jac->col(j) = (e.residual - base.residual) / h;
  }
  return true;
}

ResponseTermination Solver::Stage(double tolerance_scale, Eigen::VectorXd* z, Evaluation* last) {
  // Every residual is a revolution at the production step whose state is carried on (Broyden
  // and KINSOL alike); the solver leaves z at the last finite one, *last.
  TrimSystem system;
  system.residual = [&](const Eigen::VectorXd& zz, Eigen::VectorXd* r) {
    Evaluation e = Revolution(zz, options_.azimuth_step_deg, true, false);
    if (!e.finite) return false;
    *r = e.residual;
    *last = std::move(e);
    return true;
  };
  // Broyden corrects a Jacobian of coarse revolutions (jacobian_azimuth_step_deg); KINSOL's line
  // search needs the Jacobian of the residual it searches on, so it differences revolutions at
  // the production step (with the coarse one its Newton directions were not descent directions
  // at the standard level: the line search failed at 30× the tolerances).
  const bool kinsol = options_.trim_solver == TrimSolverMethod::kKinsolNewton;
  const double jacobian_step =
      kinsol ? options_.azimuth_step_deg : options_.jacobian_azimuth_step_deg;
  system.jacobian = [&, jacobian_step, kinsol](const Eigen::VectorXd& zz, Eigen::MatrixXd* j) {
    return Jacobian(zz, jacobian_step, kinsol, j);
  };
  system.cancelled = [&] { return Cancelled(); };
  system.tolerance.resize(nu_);
  system.step_limit.resize(nu_);
  system.bound.resize(nu_);
  for (int i = 0; i < nu_; ++i) {
    const bool trim = i >= 2 * na_;
    system.tolerance(i) = trim ? options_.trim_tolerance : options_.periodicity_tolerance;
    system.step_limit(i) = trim ? 3.0 * kDeg : 0.2;  // 3° on the trim angles, 0.2 modal
    system.bound(i) = trim ? 0.6 : 2.0;              // the physical range (kDiverged beyond)
  }
  TrimSolveOptions o;
  o.method = options_.trim_solver;
  o.max_iterations = options_.max_iterations;
  o.tolerance_scale = tolerance_scale;
  trim_jac_.max_computed = options_.max_jacobians;
  const TrimSolveSummary s = SolveTrim(system, o, &trim_jac_, z);
  result_.iterations += s.iterations;
  result_.jacobians = trim_jac_.computed;
  switch (s.status) {
    case TrimSolveStatus::kConverged:
      return ResponseTermination::kConverged;
    case TrimSolveStatus::kMaxIterations:
      return ResponseTermination::kMaxIterations;
    case TrimSolveStatus::kDiverged:
      return ResponseTermination::kDiverged;
    case TrimSolveStatus::kNonFinite:
      return ResponseTermination::kNonFinite;
    case TrimSolveStatus::kCancelled:
      return ResponseTermination::kCancelled;
  }
  return ResponseTermination::kNonFinite;
}

void Solver::BuildWake(double alpha) {
  const int ns = model_.num_strips();
  const int j_count = static_cast<int>(wake_y_.size());
  WakeSettings ws = options_.wake;
  ws.num_blades = nb_;
  ws.chord = model_.chord();
  const double gamma = alpha - flight_.flight_path_angle;
  WakeFlightState wf;
  wf.omega = model_.omega();
  wf.radius = model_.radius();
  wf.advance_ratio = flight_.speed_ratio * std::cos(gamma);
  wf.climb_inflow = flight_.speed_ratio * std::sin(gamma);
  const MomentumInflowSummary m =
      SolveGlauertInflow(RequiredThrustCoefficient(alpha), wf.advance_ratio, wf.climb_inflow);
  wf.mean_induced_inflow = m.converged() ? m.induced_ratio : 0.0;
  BladeLiftingLine line;
  line.num_azimuths = j_count;
  for (int i = 0; i < ns; ++i) line.boundary_radii.push_back(model_.strips()[i].r_lower_m);
  line.boundary_radii.push_back(model_.strips().back().r_upper_m);
  for (int j = 0; j < j_count; ++j) {
    const double psi = kTwoPi * j / j_count;
    for (double r : line.boundary_radii) {
      const double x = r - model_.root_offset();
      const FieldVector f = model_.FieldAt(x / model_.blade_length(), wake_y_[j].data());
      line.boundaries.push_back(HubPosition(model_, psi, wake_pitch_[j], x, f));
    }
  }
  wake_ = std::make_unique<RotorWake>(ws, wf, std::move(line));
}

WakeUpdateRecord Solver::LoadsOfLastRevolution() const {
  WakeUpdateRecord w;
  const std::vector<HubLoads> hub = HubLoadsFromIdenticalBlades(accepted_root_, nb_);
  w.vibratory_nd = Nondimensionalize(HubLoadHarmonics(hub, nb_),
                                     MakeHubLoadScales(m0_, model_.omega(), model_.radius()));
  w.j_v = VibrationObjective(w.vibratory_nd);
  w.power_w = PowerObjective(hub, model_.omega());
  return w;
}

FixedPointStep Solver::WakeMap(const std::vector<double>& u, std::vector<double>* g,
                               bool final_trim) {
  if (Cancelled()) {
    wake_failure_ = ResponseTermination::kCancelled;
    return FixedPointStep::kFailed;
  }
  wake_->SetCirculation(u);
  RelaxationSummary sweep;
  for (int s = 0; s < options_.relaxation_sweeps; ++s) sweep = wake_->RelaxationSweep();
  wake_->UpdateInfluenceCoefficients();
  table_ = wake_->ComputeInflowTable();
  use_table_ = true;
  ++result_.wake_updates;
  const int iterations_before = result_.iterations;
  const Eigen::VectorXd z_before = z_;
  const std::vector<double> state_before = state_;
  const std::vector<StallSwitch> switches_before = switches_;
  const double roll_before = roll_;
  ResponseTermination t = Stage(final_trim ? 1.0 : 30.0, &z_, &last_);
  if (t == ResponseTermination::kDiverged || t == ResponseTermination::kMaxIterations) {
    // The Broyden Jacobian carried over from the previous inflow can send the trim away after a
    // large change of the wake: once more from the last trim with a fresh Jacobian.
    z_ = z_before;
    state_ = state_before;
    switches_ = switches_before;
    roll_ = roll_before;
    trim_jac_.valid = false;
    t = Stage(final_trim ? 1.0 : 30.0, &z_, &last_);
  }
  if (t != ResponseTermination::kConverged) {
    wake_failure_ = t;
    return FixedPointStep::kFailed;
  }
  *g = wake_gamma_;
  // Stations with U_T < 0.1 ΩR (r/R + µ sin ψ < 0.1: reverse flow and its edge on the retreating
  // side, < 1 % of the tip's dynamic pressure) are left out of the residual: their circulation
  // jumps with the stall and flow-direction switches from one trim to the next (at µ = 0.35 by
  // up to 1.7 Γ_max, keeping the RMS at 4–7 % with the geometry settled to millimetres and J_V
  // steady to 1 %; docs/physics.md §4.4), and they carry no wake strength that matters.
  const int ns_all = model_.num_strips();
  const int j_all = static_cast<int>(g->size()) / ns_all;
  const double mu = flight_.speed_ratio * std::cos(z_(2 * na_) - flight_.flight_path_angle);
  double peak = 0.0, change = 0.0, sum2 = 0.0;
  std::size_t at = 0, counted = 0;
  const double min_tangential =
      std::max(kResidualMinTangential, options_.wake_hold_below_tangential);
  for (std::size_t i = 0; i < g->size(); ++i) {
    const int jj = static_cast<int>(i) / ns_all;
    const double r = model_.strips()[static_cast<int>(i) % ns_all].r_m / model_.radius();
    const double ut = r + mu * std::sin(kTwoPi * jj / j_all);
    if (ut < options_.wake_hold_below_tangential) (*g)[i] = u[i];
    if (ut < min_tangential) continue;
    ++counted;
    peak = std::max(peak, std::abs((*g)[i]));
    const double d = std::abs((*g)[i] - u[i]);
    sum2 += d * d;
    if (d > change) {
      change = d;
      at = i;
    }
  }
  WakeUpdateRecord w = LoadsOfLastRevolution();
  const bool loads_stationary =
      options_.wake_load_tolerance <= 0.0 ||
      (!result_.wake_history.empty() &&
       LoadsStationary(result_.wake_history.back(), w, options_.wake_load_tolerance));
  const int ns = model_.num_strips();
  w.residual_azimuth = static_cast<int>(at) / ns;
  w.residual_station = static_cast<int>(at) % ns;
  w.circulation_residual =
      peak > 0.0 && counted > 0 ? std::sqrt(sum2 / static_cast<double>(counted)) / peak : 0.0;
  w.update = result_.wake_updates;
  w.circulation_max = peak > 0.0 ? change / peak : 0.0;
  w.geometry_rms_m = sweep.rotor_rms_change;
  w.geometry_max_m = sweep.rotor_max_change;
  w.trim_iterations = result_.iterations - iterations_before;
  w.full_tolerance = final_trim;
  result_.wake_history.push_back(w);
  result_.wake_residual = w.circulation_residual;
  result_.wake_geometry_rms_m = w.geometry_rms_m;
  previous_residual_ = w.circulation_residual;
  const double tol = options_.wake_circulation_tolerance;
  if (tol > 0.0 && final_trim) {
    // The first test met names the stop; extra_wake_updates after it do not rename it.
    const bool circulation_met = w.circulation_residual <= tol && loads_stationary;
    if (circulation_met || LoadBandMet(result_.wake_history, options_)) {
      if (result_.wake_stop == WakeStopTest::kNone) {
        result_.wake_stop = circulation_met ? WakeStopTest::kCirculation : WakeStopTest::kLoadBand;
      }
      return FixedPointStep::kConverged;
    }
  }
  return FixedPointStep::kContinue;
}

ResponseTermination Solver::SolveWake(std::string* stage) {
  BuildWake(z_(2 * na_));
  std::vector<double> u = wake_gamma_;
  const ForwardFlightStart* warm = options_.initial_solution.get();
  const WakeStart* start = options_.initial_wake ? options_.initial_wake.get()
                           : warm != nullptr     ? warm->wake.get()
                                                 : nullptr;
  if (start != nullptr) {
    if (start->num_azimuths != wake_->NumAzimuths() || start->num_ages != wake_->NumAges() ||
        start->num_panels != wake_->NumStations() || start->circulation.size() != u.size()) {
      throw InputError(
          OptionMessage("ForwardFlightOptions.initial_wake",
                        fmt::format("a {} x {} x {} grid", start->num_azimuths, start->num_ages,
                                    start->num_panels),
                        fmt::format("must match the wake's {} x {} x {}", wake_->NumAzimuths(),
                                    wake_->NumAges(), wake_->NumStations())));
    }
    wake_->SetDistortion(start->tip_distortion, start->inboard_distortion);
    u = start->circulation;
  }
  const double tol = options_.wake_circulation_tolerance;
  const int budget = options_.wake_updates;
  if (budget < 1) return ResponseTermination::kConverged;
  *stage = "wake updates";
  // The trim of an update is loose (30× the tolerances) until the circulation residual is near
  // the tolerance (or a third of the budget is used); convergence is declared only after a fully
  // trimmed update. With the legacy
  // fixed count (tol = 0) only the last update is trimmed fully.
  FixedPointOptions fo;
  fo.method = tol > 0.0 ? options_.wake_solver : FixedPointMethod::kRelaxation;
  fo.max_iterations = budget;
  fo.anderson_depth = options_.wake_anderson_depth;
  fo.damping = options_.wake_circulation_relaxation;
  // With Anderson the wake geometry can be part of the iterate, x = [Γ/Γ_ref, D/c], so that the
  // acceleration acts on the relaxation of the geometry too (not only on the circulation).
  const bool with_geometry =
      fo.method == FixedPointMethod::kAnderson && options_.wake_anderson_geometry;
  const std::size_t n_gamma = u.size();
  double gamma_ref = 0.0;
  for (double v : u) gamma_ref = std::max(gamma_ref, std::abs(v));
  if (!(gamma_ref > 0.0)) gamma_ref = 1.0;
  const double chord = model_.chord();
  auto pack = [&](const std::vector<double>& gamma, std::vector<double>* x) {
    x->resize(n_gamma);
    for (std::size_t i = 0; i < n_gamma; ++i) (*x)[i] = gamma[i] / gamma_ref;
    if (!with_geometry) return;
    for (const auto* d : {&wake_->TipDistortions(), &wake_->InboardDistortions()}) {
      for (const Eigen::Vector3d& v : *d) {
        for (int c = 0; c < 3; ++c) x->push_back(v(c) / chord);
      }
    }
  };
  auto unpack = [&](const std::vector<double>& x, std::vector<double>* gamma) {
    gamma->resize(n_gamma);
    for (std::size_t i = 0; i < n_gamma; ++i) (*gamma)[i] = x[i] * gamma_ref;
    if (!with_geometry) return;
    const std::size_t nodes = wake_->TipDistortions().size();
    std::vector<Eigen::Vector3d> tip(nodes), inboard(nodes);
    std::size_t k = n_gamma;
    for (auto* d : {&tip, &inboard}) {
      for (Eigen::Vector3d& v : *d) {
        for (int c = 0; c < 3; ++c) v(c) = x[k++] * chord;
      }
    }
    wake_->SetDistortion(tip, inboard);
  };
  // extra_wake_updates continue the same iteration (Anderson or relaxation) after convergence;
  // the budget applies to reaching convergence.
  int calls = 0;
  int extra_left = options_.extra_wake_updates;
  bool reached = false;
  std::vector<double> gamma, gamma_new;
  const FixedPointMap map = [&](const std::vector<double>& x, std::vector<double>* g) {
    ++calls;
    if (!reached && calls > budget) {
      wake_failure_ = ResponseTermination::kWakeNotConverged;
      return FixedPointStep::kFailed;
    }
    // Full trims once the residual is near the tolerance, or after a third of the budget: a
    // loosely trimmed circulation carries noise of its own (at µ = 0.35 it kept the residual at
    // 4–6 % for 30 loose updates).
    const bool final_trim =
        reached ||
        (tol > 0.0 ? previous_residual_ <= 3.0 * tol || 3 * calls > budget : calls == budget);
    if (reached) *stage = fmt::format("extra wake update {}", calls - budget);
    unpack(x, &gamma);
    const FixedPointStep step = WakeMap(gamma, &gamma_new, final_trim);
    if (step == FixedPointStep::kFailed) return step;
    pack(gamma_new, g);
    if (reached) return --extra_left <= 0 ? FixedPointStep::kConverged : FixedPointStep::kContinue;
    if (step == FixedPointStep::kConverged) {
      reached = true;
      return extra_left <= 0 ? FixedPointStep::kConverged : FixedPointStep::kContinue;
    }
    return step;
  };
  fo.max_iterations = budget + std::max(0, options_.extra_wake_updates);
  std::vector<double> x;
  pack(u, &x);
  const FixedPointSummary fp = SolveFixedPoint(&x, map, fo);
  // The circulation of the iterate evaluated last; the wake keeps the geometry its sweeps
  // produced, which is the one the last trim flew in.
  for (std::size_t i = 0; i < n_gamma; ++i) u[i] = x[i] * gamma_ref;
  if (fp.status == FixedPointStatus::kMapFailed) return wake_failure_;
  if (tol > 0.0 && !reached) return ResponseTermination::kWakeNotConverged;
  if (fp.status == FixedPointStatus::kSolverError) {
    *stage = "wake fixed point: " + fp.message;
    return ResponseTermination::kNonFinite;
  }
  if (tol > 0.0 && fp.status != FixedPointStatus::kConverged) {
    return ResponseTermination::kWakeNotConverged;
  }
  if (tol <= 0.0) result_.wake_stop = WakeStopTest::kFixedCount;
  auto final_wake = std::make_shared<WakeStart>();
  final_wake->num_azimuths = wake_->NumAzimuths();
  final_wake->num_ages = wake_->NumAges();
  final_wake->num_panels = wake_->NumStations();
  final_wake->circulation = u;
  final_wake->tip_distortion = wake_->TipDistortions();
  final_wake->inboard_distortion = wake_->InboardDistortions();
  result_.final_wake = std::move(final_wake);
  return ResponseTermination::kConverged;
}

void Solver::Finish(const Eigen::VectorXd& z, const Evaluation& e) {
  ForwardFlightResult& r = result_;
  r.trim = Trim(z);
  r.trim.tail_thrust_n = e.balance.tail_thrust_n;
  r.trim.roll = e.balance.roll;
  r.trim_residuals = e.balance.residuals;
  r.periodicity_residual = e.residual.head(2 * na_).cwiseAbs().maxCoeff();
  const double gamma = r.trim.shaft_angle - flight_.flight_path_angle;
  r.rotor_advance_ratio = flight_.speed_ratio * std::cos(gamma);
  r.climb_inflow = flight_.speed_ratio * std::sin(gamma);
  r.thrust_coefficient = e.mean.force.z() / q_area_;
  // A solve that stopped before the recorded revolution (diverged, non-finite) has no loads.
  if (!r.root_loads.empty()) {
    r.hub_loads = HubLoadsFromIdenticalBlades(r.root_loads, nb_);
    r.vibratory = HubLoadHarmonics(r.hub_loads, nb_);
    r.vibratory_nd =
        Nondimensionalize(r.vibratory, MakeHubLoadScales(m0_, model_.omega(), model_.radius()));
    r.j_v = VibrationObjective(r.vibratory_nd);
    r.power_w = PowerObjective(r.hub_loads, model_.omega());
  }
  r.power_coefficient = r.power_w / (q_area_ * model_.omega() * model_.radius());
  r.strip_radius_m.clear();
  double sum = 0.0, weight = 0.0;
  for (int i = 0; i < model_.num_strips(); ++i) {
    const AeroStrip& s = model_.strips()[i];
    r.strip_radius_m.push_back(s.r_m);
    for (const auto& row : r.record_strips) {
      sum += row[i].inflow_ratio * s.r_m * s.width_m;
      weight += s.r_m * s.width_m;
    }
  }
  r.mean_inflow = weight > 0.0 ? sum / weight : 0.0;
}

bool Solver::WarmStart(Eigen::VectorXd* z) {
  const ForwardFlightStart& w = *options_.initial_solution;
  const bool wake = options_.inflow == ForwardInflow::kFreeWake;
  if (w.iterate.size() != nu_ || w.aero_state.size() != state_.size() ||
      w.switches.size() != switches_.size() || (wake && (w.wake == nullptr || w.wake_y.empty()))) {
    throw InputError(OptionMessage("ForwardFlightOptions.initial_solution", "a start",
                                   "must be of this model and inflow"));
  }
  *z = w.iterate;
  state_ = w.aero_state;
  switches_ = w.switches;
  roll_ = w.roll;
  if (w.trim_jacobian.rows() == nu_ && w.trim_jacobian.cols() == nu_) {
    trim_jac_.matrix = w.trim_jacobian;
    trim_jac_.valid = true;
  }
  if (wake) {
    wake_y_ = w.wake_y;
    wake_pitch_ = w.wake_pitch;
    wake_gamma_ = w.wake->circulation;
    previous_residual_ = 0.0;  // every update trimmed fully: the start is converged
    if (options_.freeze_wake) {
      if (w.inflow == nullptr) {
        throw InputError(OptionMessage("ForwardFlightOptions.freeze_wake", "true",
                                       "needs a start with a wake inflow"));
      }
      table_ = *w.inflow;
      use_table_ = true;
      result_.final_wake = w.wake;
    }
  }
  return wake;
}

std::shared_ptr<const ForwardFlightStart> Solver::FinalState(const Eigen::VectorXd& z) const {
  auto w = std::make_shared<ForwardFlightStart>();
  w->iterate = z;
  w->aero_state = state_;
  w->switches = switches_;
  w->roll = roll_;
  if (trim_jac_.valid) w->trim_jacobian = trim_jac_.matrix;
  w->wake = result_.final_wake;
  w->wake_y = wake_y_;
  w->wake_pitch = wake_pitch_;
  if (use_table_) w->inflow = std::make_shared<const InflowTable>(table_);
  return w;
}

ForwardFlightResult Solver::Run() {
  result_ = ForwardFlightResult{};
  if (options_.initial_solution) return RunFrom();
  // Initial trim: blade-element/momentum collective and the rigid-blade cyclic that cancels the
  // first-harmonic flapping (Johnson, Helicopter Theory §5-6), shaft tilt balancing the drag.
  const double sigma = nb_ * model_.chord() / (std::numbers::pi * model_.radius());
  const double a = model_.options().lift_curve_slope;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nu_);
  {
    const double alpha = std::asin(std::clamp(drag_ / weight_, -0.5, 0.5));
    const double ct = RequiredThrustCoefficient(alpha);
    const double gamma = alpha - flight_.flight_path_angle;
    const double mu = flight_.speed_ratio * std::cos(gamma);
    const MomentumInflowSummary m =
        SolveGlauertInflow(ct, mu, flight_.speed_ratio * std::sin(gamma));
    const double lambda = m.converged() ? m.inflow_ratio : std::sqrt(0.5 * ct);
    const double theta75 = (6.0 * ct / (sigma * a) + 1.5 * lambda) / (1.0 + 1.5 * mu * mu);
    const double s75 = (0.75 * model_.radius() - model_.root_offset()) / model_.blade_length();
    z(2 * na_) = alpha;
    z(2 * na_ + 1) = theta75 - model_.PretwistAt(s75);
    const double beta0 = std::min(0.1, (6.0 / 8.0) * (theta75 - 4.0 / 3.0 * lambda));
    z(2 * na_ + 2) = (4.0 / 3.0) * mu * beta0 / (1.0 + 0.5 * mu * mu);
    z(2 * na_ + 3) = -(8.0 / 3.0 * mu * theta75 - 2.0 * mu * lambda) / (1.0 + 0.5 * mu * mu);
  }
  // Time marching at the initial trim to start the shooting near the periodic orbit.
  for (int rev = 0; rev < options_.initial_revolutions; ++rev) {
    if (Cancelled()) break;
    const Evaluation e = Revolution(z, options_.azimuth_step_deg, true, false);
    if (!e.finite) break;
    const int n = model_.num_modes();
    for (int i = 0; i < na_; ++i) {
      z(i) = state_[active_[i]];
      z(na_ + i) = state_[n + active_[i]];
    }
  }
  ResponseTermination t = ResponseTermination::kConverged;
  const bool wake = options_.inflow == ForwardInflow::kFreeWake;
  z_ = z;
  t = Stage(wake ? 30.0 : 1.0, &z_, &last_);
  std::string stage = "Drees inflow";
  if (wake && t == ResponseTermination::kConverged) t = SolveWake(&stage);
  return Complete(t, stage);
}

ForwardFlightResult Solver::RunFrom() {
  const bool wake = WarmStart(&z_);
  std::string stage = "warm start";
  ResponseTermination t =
      wake && !options_.freeze_wake ? SolveWake(&stage) : Stage(1.0, &z_, &last_);
  return Complete(t, stage);
}

ForwardFlightResult Solver::Complete(ResponseTermination t, const std::string& stage) {
  Eigen::VectorXd z = z_;
  Evaluation last = last_;
  if (t == ResponseTermination::kConverged || t == ResponseTermination::kMaxIterations ||
      t == ResponseTermination::kWakeNotConverged) {
    if (Cancelled()) {
      t = ResponseTermination::kCancelled;
    } else {
      // The recorded revolution at the final iterate.
      last = Revolution(z, options_.azimuth_step_deg, true, true);
      if (!last.finite) t = ResponseTermination::kNonFinite;
    }
  }
  result_.termination = t;
  if (last.residual.size() == nu_) Finish(z, last);
  if (t == ResponseTermination::kConverged) result_.final_state = FinalState(z);
  const double periodic = result_.periodicity_residual;
  const auto& tr = result_.trim_residuals;
  double trim_max = 0.0;
  for (double v : tr) trim_max = std::max(trim_max, std::abs(v));
  switch (t) {
    case ResponseTermination::kConverged:
      result_.message = fmt::format(
          "trimmed periodic response: {} iterations, {} revolutions, periodicity {:.2e}, trim "
          "{:.2e}",
          result_.iterations, result_.revolutions, periodic, trim_max);
      break;
    case ResponseTermination::kMaxIterations:
      result_.message = fmt::format(
          "trim not converged ({}): {} iterations, periodicity residual {:.3e} (tolerance "
          "{:.1e}), trim residuals pitch {:.3e} roll {:.3e} vertical {:.3e} longitudinal {:.3e} "
          "(tolerance {:.1e})",
          stage, result_.iterations, periodic, options_.periodicity_tolerance, tr[0], tr[1], tr[3],
          tr[4], options_.trim_tolerance);
      break;
    case ResponseTermination::kDiverged:
      result_.message = fmt::format(
          "trim diverged ({}): iterates left the physical range after {} iterations (shaft angle "
          "{:.2f} deg, collective {:.2f} deg)",
          stage, result_.iterations, result_.trim.shaft_angle / kDeg,
          result_.trim.collective / kDeg);
      break;
    case ResponseTermination::kNonFinite:
      result_.message = fmt::format("non-finite response or inflow ({}) after {} iterations", stage,
                                    result_.iterations);
      if (!integration_failure_.empty()) result_.message += "; " + integration_failure_;
      break;
    case ResponseTermination::kCancelled:
      result_.message = "cancelled";
      break;
    case ResponseTermination::kWakeNotConverged: {
      std::string residuals;
      const auto& h = result_.wake_history;
      for (std::size_t i = h.size() > 4 ? h.size() - 4 : 0; i < h.size(); ++i) {
        residuals +=
            fmt::format("{}{:.3e}", residuals.empty() ? "" : ", ", h[i].circulation_residual);
      }
      const std::string band =
          options_.wake_load_band > 0.0
              ? fmt::format(", load band {:.1e} over {} updates not met", options_.wake_load_band,
                            options_.wake_load_band_updates)
              : std::string();
      result_.message = fmt::format(
          "wake-trim fixed point not converged: {} wake updates ({}), circulation residuals of "
          "the last updates {} (tolerance {:.1e} of Gamma_max){}, geometry change {:.3e} m",
          result_.wake_updates, ToString(options_.wake_solver), residuals,
          options_.wake_circulation_tolerance, band, result_.wake_geometry_rms_m);
      break;
    }
    case ResponseTermination::kNotRun:
      break;
  }
  return std::move(result_);
}

}  // namespace

const char* ToString(WakeStopTest t) {
  switch (t) {
    case WakeStopTest::kNone:
      return "none";
    case WakeStopTest::kCirculation:
      return "circulation";
    case WakeStopTest::kLoadBand:
      return "load band";
    case WakeStopTest::kFixedCount:
      return "fixed count";
  }
  return "unknown";
}

const char* ToString(ResponseTermination t) {
  switch (t) {
    case ResponseTermination::kNotRun:
      return "not_run";
    case ResponseTermination::kConverged:
      return "converged";
    case ResponseTermination::kMaxIterations:
      return "max_iterations";
    case ResponseTermination::kDiverged:
      return "diverged";
    case ResponseTermination::kNonFinite:
      return "non_finite";
    case ResponseTermination::kCancelled:
      return "cancelled";
    case ResponseTermination::kWakeNotConverged:
      return "wake_not_converged";
  }
  return "unknown";
}

bool ForwardFlightOptions::IsValid(std::string* why) const {
  const OptionCheck check("ForwardFlightOptions", why);
  if (!(azimuth_step_deg > 0.0 && azimuth_step_deg <= 10.0)) {
    return check.Fail("azimuth_step_deg", azimuth_step_deg, "must be in (0, 10] deg");
  }
  if (!(jacobian_azimuth_step_deg >= azimuth_step_deg && jacobian_azimuth_step_deg <= 10.0)) {
    return check.Fail("jacobian_azimuth_step_deg", jacobian_azimuth_step_deg,
                      fmt::format("must be in [azimuth_step_deg = {}, 10] deg", azimuth_step_deg));
  }
  if (!(record_azimuth_step_deg >= azimuth_step_deg) ||
      std::abs(record_azimuth_step_deg / azimuth_step_deg -
               std::round(record_azimuth_step_deg / azimuth_step_deg)) > 1e-9) {
    return check.Fail("record_azimuth_step_deg", record_azimuth_step_deg,
                      fmt::format("must be a multiple of azimuth_step_deg = {}", azimuth_step_deg));
  }
  if (max_iterations < 1) return check.Fail("max_iterations", max_iterations, "must be >= 1");
  if (max_jacobians < 1) return check.Fail("max_jacobians", max_jacobians, "must be >= 1");
  if (initial_revolutions < 0) {
    return check.Fail("initial_revolutions", initial_revolutions, "must be >= 0");
  }
  if (!(periodicity_tolerance > 0.0)) {
    return check.Fail("periodicity_tolerance", periodicity_tolerance, "must be > 0");
  }
  if (!(trim_tolerance > 0.0)) return check.Fail("trim_tolerance", trim_tolerance, "must be > 0");
  if (!integration.IsValid(why)) return false;
  if (inflow == ForwardInflow::kFreeWake && !wake.IsValid(why)) return false;
  if (!(wake_circulation_relaxation > 0.0 && wake_circulation_relaxation <= 1.0)) {
    return check.Fail("wake_circulation_relaxation", wake_circulation_relaxation,
                      "must be in (0, 1]");
  }
  if (wake_updates < 0) return check.Fail("wake_updates", wake_updates, "must be >= 0");
  if (relaxation_sweeps < 0)
    return check.Fail("relaxation_sweeps", relaxation_sweeps, "must be >= 0");
  if (extra_wake_updates < 0) {
    return check.Fail("extra_wake_updates", extra_wake_updates, "must be >= 0");
  }
  if (!(wake_load_tolerance >= 0.0 && wake_load_tolerance < 1.0)) {
    return check.Fail("wake_load_tolerance", wake_load_tolerance, "must be in [0, 1)");
  }
  if (!(wake_hold_below_tangential >= 0.0 && wake_hold_below_tangential < 1.0)) {
    return check.Fail("wake_hold_below_tangential", wake_hold_below_tangential,
                      "must be in [0, 1)");
  }
  if (!(wake_load_band >= 0.0 && wake_load_band < 1.0)) {
    return check.Fail("wake_load_band", wake_load_band, "must be in [0, 1)");
  }
  if (wake_load_band_updates < 2) {
    return check.Fail("wake_load_band_updates", wake_load_band_updates, "must be >= 2");
  }
  if (!(wake_load_band_residual > 0.0 && wake_load_band_residual < 1.0)) {
    return check.Fail("wake_load_band_residual", wake_load_band_residual, "must be in (0, 1)");
  }
  if (!(wake_circulation_tolerance >= 0.0 && wake_circulation_tolerance < 1.0)) {
    return check.Fail("wake_circulation_tolerance", wake_circulation_tolerance,
                      "must be in [0, 1)");
  }
  if (wake_anderson_depth < 0 || wake_anderson_depth > 20) {
    return check.Fail("wake_anderson_depth", wake_anderson_depth, "must be in [0, 20]");
  }
  return true;
}

ForwardFlightResult SolveForwardFlight(const BladeAeroelasticModel& model, int num_blades,
                                       double reference_mass_kg_m, const FlightCondition& flight,
                                       const AircraftParameters& aircraft,
                                       const ForwardFlightOptions& options,
                                       const std::atomic<bool>* cancel) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!aircraft.IsValid(&why)) throw InputError(why);
  if (num_blades < 1) {
    throw InputError(
        OptionMessage("SolveForwardFlight.num_blades", OptionValue(num_blades), "must be >= 1"));
  }
  for (const auto& [field, step] :
       {std::pair{"azimuth_step_deg", options.azimuth_step_deg},
        std::pair{"jacobian_azimuth_step_deg", options.jacobian_azimuth_step_deg}}) {
    if (!DividesRevolution(step, num_blades)) {
      throw InputError(OptionMessage(
          std::string("ForwardFlightOptions.") + field, OptionValue(step),
          fmt::format("must divide 360 deg into a multiple of Nb = {} steps", num_blades)));
    }
  }
  if (options.inflow == ForwardInflow::kFreeWake) {
    const double ratio = options.wake.azimuth_step_deg / options.azimuth_step_deg;
    if (std::abs(ratio - std::round(ratio)) > 1e-9) {
      throw InputError(OptionMessage(
          "WakeSettings.azimuth_step_deg", OptionValue(options.wake.azimuth_step_deg),
          fmt::format("must be a multiple of ForwardFlightOptions.azimuth_step_deg = {}",
                      options.azimuth_step_deg)));
    }
  }
  if (!(flight.speed_ratio >= 0.0 && flight.speed_ratio < 0.6)) {
    throw InputError(OptionMessage("FlightCondition.speed_ratio", OptionValue(flight.speed_ratio),
                                   "must be in [0, 0.6)"));
  }
  if (!(std::abs(flight.flight_path_angle) < 0.5)) {
    throw InputError(OptionMessage("FlightCondition.flight_path_angle",
                                   OptionValue(flight.flight_path_angle),
                                   "must be in (-0.5, 0.5) rad"));
  }
  Solver solver(model, num_blades, reference_mass_kg_m, flight, aircraft, options, cancel);
  return solver.Run();
}

}  // namespace rotorstudy::rotor
