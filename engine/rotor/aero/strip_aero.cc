// Per-strip RFA + ONERA aerodynamics: state derivative, loads and acceleration sensitivities.
#include "engine/rotor/aero/strip_aero.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"

namespace rotorstudy::rotor {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Below this |U_T| [m/s] coefficients and circulation are reported as zero (loads stay exact).
constexpr double kTinySpeed = 1e-9;

}  // namespace

bool StripAeroOptions::IsValid(std::string* why) const {
  const OptionCheck check("StripAeroOptions", why);
  if (!(profile_drag >= 0.0) || !std::isfinite(profile_drag)) {
    return check.Fail("profile_drag", profile_drag, "must be finite and >= 0");
  }
  if (!(flap_drag_per_degree >= 0.0) || !std::isfinite(flap_drag_per_degree)) {
    return check.Fail("flap_drag_per_degree", flap_drag_per_degree, "must be finite and >= 0");
  }
  if (!(air_density > 0.0) || !std::isfinite(air_density)) {
    return check.Fail("air_density", air_density, "must be finite and > 0 kg/m^3");
  }
  if (!(speed_of_sound > 0.0) || !std::isfinite(speed_of_sound)) {
    return check.Fail("speed_of_sound", speed_of_sound, "must be finite and > 0 m/s");
  }
  return !dynamic_stall || onera.IsValid(why);
}

GeneralizedMotion ComputeGeneralizedMotion(const StripMotion& m, const StripSection& s) {
  const double b = s.semichord;
  const double d = s.reference_axis_aft_of_quarter_chord;
  GeneralizedMotion g;
  g.h = {m.u_t * m.pitch - m.u_p - d * m.pitch_rate, b * m.pitch_rate, m.u_t * m.flap,
         b * m.flap_rate};
  g.h_dot = {m.u_t_dot * m.pitch + m.u_t * m.pitch_rate - m.u_p_dot - d * m.pitch_accel,
             b * m.pitch_accel, m.u_t_dot * m.flap + m.u_t * m.flap_rate, b * m.flap_accel};
  return g;
}

StripAerodynamics::StripAerodynamics(const StripSection& section, RfaModel model,
                                     const StripAeroOptions& options)
    : section_(section), model_(std::move(model)), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(why);
  if (!(section_.semichord > 0.0) || !std::isfinite(section_.semichord)) {
    throw InputError(OptionMessage("StripSection.semichord", OptionValue(section_.semichord),
                                   "must be finite and > 0 m"));
  }
  if (!std::isfinite(section_.reference_axis_aft_of_quarter_chord)) {
    throw InputError(OptionMessage("StripSection.reference_axis_aft_of_quarter_chord",
                                   OptionValue(section_.reference_axis_aft_of_quarter_chord),
                                   "must be finite"));
  }
  if (section_.flapped && !model_.has_flap()) {
    throw InputError(
        OptionMessage("StripSection.flapped", "true",
                      "needs an RFA model with flap columns "
                      "(JonesRfaOptions.plain_flap or a tabulated model with has_flap)"));
  }
  rows_ = model_.num_rows();
  num_rfa_states_ =
      options_.attached_flow == AttachedFlowModel::kUnsteadyRfa ? model_.num_lags() * rows_ : 0;
  num_onera_states_ = (options_.dynamic_stall && !section_.flapped) ? kOneraStates : 0;
}

double StripAerodynamics::StallAngleDeg(const StripMotion& m) const {
  if (std::abs(m.u_t) < kTinySpeed) return 0.0;
  const double w0 =
      m.u_t * m.pitch - m.u_p - section_.reference_axis_aft_of_quarter_chord * m.pitch_rate;
  return w0 / m.u_t * kRadToDeg;
}

void StripAerodynamics::UpdateStall(const StripMotion& m, double dt, StallSwitch* stall) const {
  if (!HasStall()) return;
  if (options_.reverse_flow && m.in_reverse_flow) {
    *stall = StallSwitch{};
    return;
  }
  const double mach = std::abs(m.u_t) / options_.speed_of_sound;
  UpdateStallSwitch(StallAngleDeg(m), mach, std::abs(m.u_t) * dt / section_.semichord,
                    options_.onera, stall);
}

void StripAerodynamics::Evaluate(const StripMotion& motion, const StallSwitch& stall,
                                 const double* x, double* x_dot, StripLoads* out) const {
  StripMotion m = motion;
  if (!section_.flapped) m.flap = m.flap_rate = m.flap_accel = 0.0;  // no flap on this strip
  const double b = section_.semichord;
  const double d = section_.reference_axis_aft_of_quarter_chord;
  const double rho = options_.air_density;
  const double u = m.u_t;
  const double speed = std::abs(u);
  const double mach = speed / options_.speed_of_sound;

  RfaCoefficients c;
  model_.CoefficientsAt(mach, &c);
  const GeneralizedMotion g = ComputeGeneralizedMotion(m, section_);
  const bool use_lags = num_rfa_states_ > 0;
  if (use_lags && x_dot != nullptr) {
    RfaStateDerivative(c, rows_, speed, b, g.h_dot.data(), x, x_dot);
  }
  const RfaOutputParts parts = RfaOutput(c, rows_, use_lags, g.h.data(), g.h_dot.data(), x);

  const bool reversed = options_.reverse_flow && m.in_reverse_flow;
  const double r_lm = reversed ? 0.0 : 1.0;
  const double r_d = reversed ? -1.0 : 1.0;

  // Attached flow (Eq. 4.29 times ρU²b or 2ρU²b²), written without dividing by U.
  double lift = rho * b * (u * parts.static_and_lag[0] + b * parts.rate[0]);
  double moment = 2.0 * rho * b * b * (u * parts.static_and_lag[1] + b * parts.rate[1]);
  double drag_coefficient = options_.profile_drag;
  double separated_drag = 0.0;
  double hinge = 0.0;
  double alpha_eff = StallAngleDeg(m);
  if (section_.flapped) {
    // Reverse flow zeroes the hinge moment with the lift and moment (R_LM, Eq. 4.48).
    hinge = 2.0 * rho * b * b * (u * parts.static_and_lag[2] + b * parts.rate[2]) * r_lm;
    drag_coefficient += options_.flap_drag_per_degree * std::abs(m.flap) * kRadToDeg;  // Eq. 4.56
  }
  if (num_onera_states_ > 0) {
    const double* q = x + num_rfa_states_;
    const StallDeficits deficits =
        reversed ? StallDeficits{} : ActiveStallDeficits(alpha_eff, mach, stall, options_.onera);
    if (x_dot != nullptr) {
      OneraStateDerivative(options_.onera, deficits, speed, b, g.h_dot[0], q,
                           x_dot + num_rfa_states_);
    }
    lift += rho * b * u * q[0];               // Eq. 4.35: ½ρc U Γl
    moment += 2.0 * rho * b * b * u * q[1];   // Eq. 4.36: ½ρc² U Γm
    separated_drag = rho * b * speed * q[2];  // Eq. 4.37: ½ρc U Γd
  }
  lift *= r_lm;
  moment *= r_lm;
  const double drag = (rho * b * u * u * drag_coefficient + separated_drag) * r_d;

  // Eq. 4.76 with U'η, U'ζ recovered from U_T, U_P and θ (inverse of Eq. 4.64); atan, not atan2,
  // so that R_D = −1 turns the drag in reverse flow (seed L3951–3975).
  const double cth = std::cos(m.pitch);
  const double sth = std::sin(m.pitch);
  const double u_eta = u * cth + m.u_p * sth;
  const double u_zeta = -u * sth + m.u_p * cth;
  const double alpha_a =
      u_eta != 0.0 ? -std::atan(u_zeta / u_eta) : (u_zeta > 0.0 ? -0.5 : 0.5) * std::numbers::pi;
  const double sa = std::sin(alpha_a);
  const double ca = std::cos(alpha_a);

  StripLoads& l = *out;
  l.lift = lift;
  l.drag = drag;
  l.moment_quarter_chord = moment;
  l.hinge_moment = hinge;
  l.alpha_a = alpha_a;
  l.p_eta = lift * sa - drag * ca;
  l.p_zeta = lift * ca + drag * sa;
  l.moment = moment + d * l.p_zeta;
  l.q_x = l.moment;
  l.alpha_eff_deg = alpha_eff;
  l.mach = mach;
  if (speed > kTinySpeed) {
    const double q_dyn = rho * u * u * b;
    l.cl = lift / q_dyn;
    l.cm = moment / (2.0 * q_dyn * b);
    l.cd = drag / q_dyn;
    l.circulation = lift / (rho * u);
  } else {
    l.cl = l.cm = l.cd = l.circulation = 0.0;
  }
}

void StripAerodynamics::AccelerationSensitivity(const StripMotion& m, const StallSwitch& stall,
                                                StripAccelerationSensitivity* out) const {
  const double b = section_.semichord;
  const double d = section_.reference_axis_aft_of_quarter_chord;
  const double rho = options_.air_density;
  const double speed = std::abs(m.u_t);
  const double mach = speed / options_.speed_of_sound;
  RfaCoefficients c;
  model_.CoefficientsAt(mach, &c);
  const bool reversed = options_.reverse_flow && m.in_reverse_flow;
  const double r_lm = reversed ? 0.0 : 1.0;

  // ∂ḣ/∂(u_t_dot, u_p_dot, pitch_accel, flap_accel), from ComputeGeneralizedMotion.
  const double flap = section_.flapped ? m.flap : 0.0;
  const double flap_b = section_.flapped ? b : 0.0;
  const double dh[kRfaInputs][kAccelInputs] = {
      {m.pitch, -1.0, -d, 0.0}, {0.0, 0.0, b, 0.0}, {flap, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, flap_b}};
  std::array<double, kOneraStates> onera_w0{};
  if (num_onera_states_ > 0) {
    const StallDeficits deficits =
        reversed ? StallDeficits{}
                 : ActiveStallDeficits(StallAngleDeg(m), mach, stall, options_.onera);
    onera_w0 = OneraStateSensitivityToW0Dot(options_.onera, deficits, speed, b);
  }
  const double cth = std::cos(m.pitch);
  const double sth = std::sin(m.pitch);
  const double u_eta = m.u_t * cth + m.u_p * sth;
  const double u_zeta = -m.u_t * sth + m.u_p * cth;
  const double alpha_a =
      u_eta != 0.0 ? -std::atan(u_zeta / u_eta) : (u_zeta > 0.0 ? -0.5 : 0.5) * std::numbers::pi;

  *out = StripAccelerationSensitivity{};
  for (int k = 0; k < kAccelInputs; ++k) {
    double rate[kRfaOutputs] = {0.0, 0.0, 0.0};
    for (int r = 0; r < rows_; ++r)
      for (int i = 0; i < kRfaInputs; ++i) rate[r] += c.c1[r][i] * dh[i][k];
    const double dl = rho * b * b * rate[0] * r_lm;
    const double dm = 2.0 * rho * b * b * b * rate[1] * r_lm;
    out->loads[0][k] = dl;
    out->loads[1][k] = dm + d * std::cos(alpha_a) * dl;
    out->loads[2][k] = 0.0;
    out->loads[3][k] = section_.flapped ? 2.0 * rho * b * b * b * rate[2] * r_lm : 0.0;
    out->loads[4][k] = std::sin(alpha_a) * dl;
    out->loads[5][k] = std::cos(alpha_a) * dl;
    if (num_rfa_states_ > 0) {
      for (int n = 0; n < c.num_lags; ++n)
        for (int r = 0; r < rows_; ++r) {
          double v = 0.0;
          for (int i = 0; i < kRfaInputs; ++i) v += c.lag[n][r][i] * dh[i][k];
          out->states[n * rows_ + r][k] = v;
        }
    }
    if (num_onera_states_ > 0) {
      for (int j = 0; j < kOneraStates; ++j) {
        out->states[num_rfa_states_ + j][k] = onera_w0[j] * dh[0][k];
      }
    }
  }
}

}  // namespace rotorstudy::rotor
