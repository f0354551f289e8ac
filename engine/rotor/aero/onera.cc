// ONERA stall measures (seed Eqs. 4.40–4.43), case logic (L3657–3671) and Γ equations (Eq. 4.33).
#include "engine/rotor/aero/onera.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/option_check.h"

namespace rotorstudy::rotor {
namespace {

bool CoefficientsFinite(const OneraLoadCoefficients& c) {
  return std::isfinite(c.r0) && std::isfinite(c.r2) && std::isfinite(c.a0) && std::isfinite(c.a2) &&
         std::isfinite(c.e2);
}

double ClampMach(double mach, const OneraOptions& o) { return std::clamp(mach, 0.0, o.max_mach); }

// Deficits for α >= 0 measured from αcr (Eqs. 4.40–4.43), α in degrees.
StallDeficits PositiveDeficits(double alpha_deg, double mach, const OneraOptions& o) {
  StallDeficits d;
  const double m = ClampMach(mach, o);
  const double a_cr = o.critical_angle_deg * (1.0 - m * m);
  const double alpha = std::min(alpha_deg, o.max_angle_deg);
  const double da = alpha - a_cr;
  if (!(da > 0.0)) return d;
  const double m2 = m * m;
  const double m4 = m2 * m2;
  const double p0 = 0.1 * (1.0 - m4 * m4) / std::sqrt(1.0 - m2);  // Eq. 4.43, per degree
  d.lift = (p0 - 0.1 * m4) * da -
           0.7 * (1.0 - m) * (std::exp((-0.5 + (1.5 - m) * m2) * da) - 1.0);  // Eq. 4.40
  const double dm = m - 0.6;
  d.moment = (-0.11 - 0.19 * std::exp(-40.0 * dm * dm)) *
             (std::exp((-0.4 - 0.21 * std::atan(22.0 * (0.45 - m))) * da) - 1.0);  // Eq. 4.41
  const double top = o.max_angle_deg;
  if (a_cr < top) {
    const double n = (top - a_cr) / (18.0 - 2.0 * std::atan(4.0 * m));
    const double ratio = std::max(0.0, (top - alpha) / (top - a_cr));
    d.drag = o.drag_amplitude * (1.0 - std::pow(ratio, n));  // rebuilt Eq. 4.42
  }
  return d;
}

}  // namespace

bool OneraOptions::IsValid(std::string* why) const {
  const OptionCheck check("OneraOptions", why);
  for (const auto& [name, c] :
       {std::pair{"lift", &lift}, std::pair{"moment", &moment}, std::pair{"drag", &drag}}) {
    if (!CoefficientsFinite(*c)) {
      return check.FailText(std::string(name) + ".r0/r2/a0/a2/e2",
                            fmt::format("{}/{}/{}/{}/{}", c->r0, c->r2, c->a0, c->a2, c->e2),
                            "must be finite");
    }
    if (!(c->r0 > 0.0)) return check.Fail(std::string(name) + ".r0", c->r0, "must be > 0");
    if (!(c->a0 > 0.0)) return check.Fail(std::string(name) + ".a0", c->a0, "must be > 0");
  }
  if (!(critical_angle_deg > 0.0 && critical_angle_deg < 90.0)) {
    return check.Fail("critical_angle_deg", critical_angle_deg, "must be in (0, 90) deg");
  }
  if (!(lift_delay >= 0.0) || !std::isfinite(lift_delay)) {
    return check.Fail("lift_delay", lift_delay, "must be finite and >= 0");
  }
  if (!(max_angle_deg > critical_angle_deg && max_angle_deg < 90.0)) {
    return check.Fail("max_angle_deg", max_angle_deg, "must be in (critical_angle_deg, 90) deg");
  }
  if (!std::isfinite(drag_amplitude))
    return check.Fail("drag_amplitude", drag_amplitude, "must be finite");
  if (!(max_mach >= 0.0 && max_mach < 1.0))
    return check.Fail("max_mach", max_mach, "must be in [0, 1)");
  return true;
}

double OneraCriticalAngleDeg(double mach, const OneraOptions& options) {
  const double m = ClampMach(mach, options);
  return options.critical_angle_deg * (1.0 - m * m);
}

StallDeficits OneraStallDeficits(double alpha_deg, double mach, const OneraOptions& options) {
  if (alpha_deg >= 0.0 || !options.negative_stall) {
    return PositiveDeficits(alpha_deg, mach, options);
  }
  StallDeficits d = PositiveDeficits(-alpha_deg, mach, options);
  d.lift = -d.lift;
  d.moment = -d.moment;
  return d;
}

void UpdateStallSwitch(double alpha_deg, double mach, double reduced_time_step,
                       const OneraOptions& options, StallSwitch* s) {
  const double a_cr = OneraCriticalAngleDeg(mach, options);
  const bool above_pos = alpha_deg >= a_cr;
  const bool above_neg = options.negative_stall && alpha_deg <= -a_cr;
  switch (s->phase) {
    case StallPhase::kAttached:
      if (above_pos || above_neg) {
        s->phase = options.lift_delay > 0.0 ? StallPhase::kLiftDelay : StallPhase::kSeparated;
        s->reduced_time_since_onset = 0.0;
        s->sign = above_pos ? 1 : -1;
      }
      return;
    case StallPhase::kLiftDelay:
    case StallPhase::kSeparated: {
      const bool still = s->sign > 0 ? above_pos : above_neg;
      if (!still) {
        s->phase = StallPhase::kAttached;
        s->reduced_time_since_onset = 0.0;
        return;
      }
      s->reduced_time_since_onset += reduced_time_step;
      if (s->phase == StallPhase::kLiftDelay && s->reduced_time_since_onset >= options.lift_delay) {
        s->phase = StallPhase::kSeparated;
      }
      return;
    }
  }
}

StallSwitch InitialStallSwitch(double alpha_deg, double mach, const OneraOptions& options) {
  StallSwitch s;
  const double a_cr = OneraCriticalAngleDeg(mach, options);
  if (alpha_deg >= a_cr) {
    s.phase = StallPhase::kSeparated;
    s.sign = 1;
    s.reduced_time_since_onset = options.lift_delay;
  } else if (options.negative_stall && alpha_deg <= -a_cr) {
    s.phase = StallPhase::kSeparated;
    s.sign = -1;
    s.reduced_time_since_onset = options.lift_delay;
  }
  return s;
}

StallDeficits ActiveStallDeficits(double alpha_deg, double mach, const StallSwitch& s,
                                  const OneraOptions& options) {
  if (s.phase == StallPhase::kAttached) return {};
  const double a_cr = OneraCriticalAngleDeg(mach, options);
  const double a = s.sign > 0 ? std::max(alpha_deg, a_cr) : std::min(alpha_deg, -a_cr);
  StallDeficits d = OneraStallDeficits(a, mach, options);
  if (s.phase == StallPhase::kLiftDelay) d.lift = 0.0;
  return d;
}

void OneraStateDerivative(const OneraOptions& o, const StallDeficits& d, double speed,
                          double semichord, double w0_dot, const double* x, double* x_dot) {
  const double w = speed / semichord;
  const OneraLoadCoefficients* coef[3] = {&o.lift, &o.moment, &o.drag};
  const double dc[3] = {d.lift, d.moment, d.drag};
  for (int j = 0; j < 3; ++j) {
    const OneraLoadCoefficients& c = *coef[j];
    const double d2 = dc[j] * dc[j];
    const double rr = c.r0 + c.r2 * d2;
    const double r = rr * rr;
    const double a = c.a0 + c.a2 * d2;
    const double e = c.e2 * d2;
    x_dot[j] = x[3 + j];
    x_dot[3 + j] =
        -a * w * x[3 + j] - r * w * w * x[j] - (r * w * w * speed * dc[j] + e * w * w0_dot);
  }
}

std::array<double, kOneraStates> OneraStateSensitivityToW0Dot(const OneraOptions& o,
                                                              const StallDeficits& d, double speed,
                                                              double semichord) {
  std::array<double, kOneraStates> s{};
  const double w = speed / semichord;
  const OneraLoadCoefficients* coef[3] = {&o.lift, &o.moment, &o.drag};
  const double dc[3] = {d.lift, d.moment, d.drag};
  for (int j = 0; j < 3; ++j) s[3 + j] = -coef[j]->e2 * dc[j] * dc[j] * w;
  return s;
}

}  // namespace rotorstudy::rotor
