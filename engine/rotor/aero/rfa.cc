// Roger-form RFA coefficient sets (Jones/Theodorsen–Garrick analytic set and Mach tables) and the
// per-strip state equation and output (seed Eqs. 4.12–4.29).
#include "engine/rotor/aero/rfa.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "engine/rotor/aero/theodorsen.h"

namespace rotorstudy::rotor {
namespace {

bool AllFinite(const RfaMatrix& m) {
  for (const auto& row : m)
    for (double v : row)
      if (!std::isfinite(v)) return false;
  return true;
}

void Axpy(double a, const RfaMatrix& x, RfaMatrix* y) {
  for (int r = 0; r < kRfaOutputs; ++r)
    for (int c = 0; c < kRfaInputs; ++c) (*y)[r][c] += a * x[r][c];
}

}  // namespace

RfaComplexMatrix RfaCoefficients::Transfer(std::complex<double> s_bar) const {
  RfaComplexMatrix q{};
  for (int r = 0; r < kRfaOutputs; ++r) {
    for (int c = 0; c < kRfaInputs; ++c) {
      std::complex<double> v = c0[r][c] + c1[r][c] * s_bar;
      for (int n = 0; n < num_lags; ++n) v += s_bar / (s_bar + poles[n]) * lag[n][r][c];
      q[r][c] = v;
    }
  }
  return q;
}

bool RfaCoefficients::IsValid(std::string* why) const {
  const OptionCheck check("RfaCoefficients", why);
  if (num_lags < 0 || num_lags > kMaxRfaLags) {
    return check.Fail("num_lags", num_lags, fmt::format("must be in [0, {}]", kMaxRfaLags));
  }
  if (!AllFinite(c0)) return check.FailText("c0", "(not finite)", "must be finite");
  if (!AllFinite(c1)) return check.FailText("c1", "(not finite)", "must be finite");
  for (int n = 0; n < num_lags; ++n) {
    if (!(poles[n] > 0.0) || !std::isfinite(poles[n])) {
      return check.Fail(fmt::format("poles[{}]", n), poles[n], "must be finite and > 0");
    }
    if (!AllFinite(lag[n])) {
      return check.FailText(fmt::format("lag[{}]", n), "(not finite)", "must be finite");
    }
  }
  return true;
}

bool JonesRfaOptions::IsValid(std::string* why) const {
  const OptionCheck check("JonesRfaOptions", why);
  if (!(lift_curve_slope > 0.0) || !std::isfinite(lift_curve_slope)) {
    return check.Fail("lift_curve_slope", lift_curve_slope, "must be finite and > 0");
  }
  if (!(max_mach >= 0.0 && max_mach < 1.0))
    return check.Fail("max_mach", max_mach, "must be in [0, 1)");
  if (plain_flap && !(flap_hinge > -1.0 && flap_hinge <= 1.0)) {
    return check.Fail("flap_hinge", flap_hinge, "must be in (-1, 1] semichords");
  }
  return true;
}

RfaModel RfaModel::JonesTheodorsen(const JonesRfaOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  constexpr double kPi = std::numbers::pi;
  RfaModel m;
  m.tabulated_ = false;
  m.has_flap_ = options.plain_flap;
  m.num_lags_ = 2;
  m.prandtl_glauert_ = options.prandtl_glauert;
  m.mach_scaled_lags_ = options.mach_scaled_lags;
  m.max_mach_ = options.max_mach;
  const bool jones = options.lag_set == RfaLagSet::kJones1940;
  // Beddoes–Leishman set (Leishman 1988, J. Aircraft 25(10)): A = 0.3, 0.7; b = 0.14, 0.53.
  m.poles_[0] = jones ? kJonesB1 : 0.14;
  m.poles_[1] = jones ? kJonesB2 : 0.53;

  // Noncirculatory (apparent-mass) terms of Theodorsen's pitch/plunge theory about the quarter
  // chord with W0, W1 as inputs (PHYSICS.md §2.5): CL·U = π(b/U)(Ẇ0 + Ẇ1/2),
  // CM·U = −(π/4)W1 − (b/U)[(π/4)Ẇ0 + (3π/16)Ẇ1].
  m.c1_nc_[0][0] = kPi;
  m.c1_nc_[0][1] = kPi / 2.0;
  m.c0_nc_[1][1] = -kPi / 4.0;
  m.c1_nc_[1][0] = -kPi / 4.0;
  m.c1_nc_[1][1] = -3.0 * kPi / 16.0;

  // Circulatory input Q = W0 + W1 + (T10/π)D0 + (T11/2π)D1 (the 3/4-chord downwash of Theodorsen
  // 1935 with a = −½) enters the lift with 2π C(k) and the hinge moment with −(T12/2) C(k).
  std::array<double, kRfaInputs> q_weights = {1.0, 1.0, 0.0, 0.0};
  std::array<double, kRfaOutputs> circ_gain = {2.0 * kPi, 0.0, 0.0};
  if (options.plain_flap) {
    const double c = options.flap_hinge;
    const TheodorsenFlapFunctions t = ComputeTheodorsenFlapFunctions(c, -0.5);
    q_weights[2] = t.t10 / kPi;
    q_weights[3] = t.t11 / (2.0 * kPi);
    circ_gain[2] = -t.t12 / 2.0;
    // Noncirculatory flap terms of Theodorsen 1935 (NACA Rep. 496) about the quarter chord
    // (a = −½), written in Roger form: the terms in δ̇ that come from ∂φ/∂t of the D0 potential
    // are apparent-mass terms of Ḋ0 (C1 column D0, as a DLM fit in reduced time would give them),
    // the remainder multiplies D1 in C0. With this split C0 equals the steady (k = 0) lattice
    // solution for each generalized motion (checked in tests/validation/aero).
    // Lift: L_nc ∋ ρb²(−U T4 δ̇ − T1 b δ̈).
    m.c1_nc_[0][2] = -t.t4;
    m.c1_nc_[0][3] = -t.t1;
    // Moment: Mα ∋ −ρb²[(T4 + T10)U²δ + (T1 − T8 − (c − a)T4 + T11/2)Ubδ̇ − (T7 + (c − a)T1)b²δ̈];
    // the Ḋ0 apparent-mass part is −T9 (a = −½).
    m.c0_nc_[1][2] = -(t.t4 + t.t10) / 2.0;
    m.c1_nc_[1][2] = -t.t9;
    m.c0_nc_[1][3] = -(t.t1 - t.t8 - (c + 0.5) * t.t4 + 0.5 * t.t11) / 2.0 + t.t9;
    m.c1_nc_[1][3] = (t.t7 + (c + 0.5) * t.t1) / 2.0;
    // Hinge moment: Mβ = −ρb²[−(2T9 + T1 − (a − ½)T4)Ubα̇ + 2T13 b²α̈ + (1/π)(T5 − T4T10)U²δ
    //          − (1/2π)T4T11 Ubδ̇ − (1/π)T3 b²δ̈ − T1 b ḧ] − ρUb² T12 C(k) Q,
    // with ḧ = Ẇ0 − (U/b)W1 (constant U), divided by 2ρUb²; the Ḋ0 apparent-mass part is T2/2π.
    m.c1_nc_[2][0] = t.t1 / 2.0;
    m.c0_nc_[2][1] = (2.0 * t.t9 + t.t4) / 2.0;
    m.c1_nc_[2][1] = -t.t13;
    m.c0_nc_[2][2] = -(t.t5 - t.t4 * t.t10) / (2.0 * kPi);
    m.c1_nc_[2][2] = t.t2 / (2.0 * kPi);
    m.c0_nc_[2][3] = t.t4 * t.t11 / (4.0 * kPi) - t.t2 / (2.0 * kPi);
    m.c1_nc_[2][3] = t.t3 / (2.0 * kPi);
  }
  const double slope_scale = options.lift_curve_slope / (2.0 * kPi);
  const double lag_amplitudes[2] = {jones ? kJonesA1 : 0.3, jones ? kJonesA2 : 0.7};
  for (int r = 0; r < kRfaOutputs; ++r) {
    for (int c = 0; c < kRfaInputs; ++c) {
      const double g = slope_scale * circ_gain[r] * q_weights[c];
      m.c0_circ_[r][c] = g;
      for (int n = 0; n < 2; ++n) m.lag_circ_[n][r][c] = -lag_amplitudes[n] * g;
    }
  }
  return m;
}

RfaModel RfaModel::Tabulated(std::vector<double> mach, std::vector<RfaCoefficients> sets,
                             bool has_flap) {
  if (mach.empty() || mach.size() != sets.size()) {
    throw InputError("RfaModel::Tabulated: need one coefficient set per Mach number (got " +
                     std::to_string(mach.size()) + " Mach numbers, " + std::to_string(sets.size()) +
                     " sets)");
  }
  for (std::size_t i = 0; i < mach.size(); ++i) {
    std::string why;
    if (!sets[i].IsValid(&why)) {
      throw InputError("RfaModel::Tabulated: set " + std::to_string(i) + ": " + why);
    }
    if (sets[i].num_lags != sets[0].num_lags) {
      throw InputError("RfaModel::Tabulated: set " + std::to_string(i) +
                       " has num_lags = " + std::to_string(sets[i].num_lags) + ", set 0 has " +
                       std::to_string(sets[0].num_lags));
    }
    if (!std::isfinite(mach[i]) || mach[i] < 0.0 || (i > 0 && !(mach[i] > mach[i - 1]))) {
      throw InputError(
          "RfaModel::Tabulated: Mach numbers must be finite, >= 0 and strictly "
          "increasing (entry " +
          std::to_string(i) + ")");
    }
  }
  RfaModel m;
  m.tabulated_ = true;
  m.has_flap_ = has_flap;
  m.num_lags_ = sets[0].num_lags;
  m.mach_ = std::move(mach);
  m.sets_ = std::move(sets);
  return m;
}

void RfaModel::CoefficientsAt(double mach, RfaCoefficients* out) const {
  mach = std::max(0.0, mach);
  if (!tabulated_) {
    out->num_lags = num_lags_;
    double scale = 1.0;
    double pole_scale = 1.0;
    if (prandtl_glauert_) {
      const double m = std::min(mach, max_mach_);
      const double beta2 = 1.0 - m * m;
      scale = 1.0 / std::sqrt(beta2);
      // Compressible indicial lift: circulatory build-up in β²s (Leishman 1988).
      if (mach_scaled_lags_) pole_scale = beta2;
    }
    out->c0 = c0_nc_;
    Axpy(scale, c0_circ_, &out->c0);
    out->c1 = c1_nc_;
    for (int n = 0; n < num_lags_; ++n) {
      out->poles[n] = poles_[n] * pole_scale;
      out->lag[n] = RfaMatrix{};
      Axpy(scale, lag_circ_[n], &out->lag[n]);
    }
    return;
  }
  if (mach <= mach_.front()) {
    *out = sets_.front();
    return;
  }
  if (mach >= mach_.back()) {
    *out = sets_.back();
    return;
  }
  const auto it = std::upper_bound(mach_.begin(), mach_.end(), mach);
  const std::size_t hi = static_cast<std::size_t>(it - mach_.begin());
  const std::size_t lo = hi - 1;
  const double w = (mach - mach_[lo]) / (mach_[hi] - mach_[lo]);
  const RfaCoefficients& a = sets_[lo];
  const RfaCoefficients& b = sets_[hi];
  out->num_lags = num_lags_;
  for (int r = 0; r < kRfaOutputs; ++r) {
    for (int c = 0; c < kRfaInputs; ++c) {
      out->c0[r][c] = (1.0 - w) * a.c0[r][c] + w * b.c0[r][c];
      out->c1[r][c] = (1.0 - w) * a.c1[r][c] + w * b.c1[r][c];
      for (int n = 0; n < num_lags_; ++n)
        out->lag[n][r][c] = (1.0 - w) * a.lag[n][r][c] + w * b.lag[n][r][c];
    }
  }
  for (int n = 0; n < num_lags_; ++n) out->poles[n] = (1.0 - w) * a.poles[n] + w * b.poles[n];
}

void RfaStateDerivative(const RfaCoefficients& c, int rows, double speed, double semichord,
                        const double* h_dot, const double* xa, double* xa_dot) {
  const double rate = speed / semichord;
  for (int n = 0; n < c.num_lags; ++n) {
    const double decay = -c.poles[n] * rate;
    for (int r = 0; r < rows; ++r) {
      const auto& e = c.lag[n][r];
      const int idx = n * rows + r;
      xa_dot[idx] =
          decay * xa[idx] + e[0] * h_dot[0] + e[1] * h_dot[1] + e[2] * h_dot[2] + e[3] * h_dot[3];
    }
  }
}

RfaOutputParts RfaOutput(const RfaCoefficients& c, int rows, bool use_lags, const double* h,
                         const double* h_dot, const double* xa) {
  RfaOutputParts p;
  for (int r = 0; r < rows; ++r) {
    const auto& a0 = c.c0[r];
    const auto& a1 = c.c1[r];
    double s = a0[0] * h[0] + a0[1] * h[1] + a0[2] * h[2] + a0[3] * h[3];
    if (use_lags) {
      for (int n = 0; n < c.num_lags; ++n) s += xa[n * rows + r];
    }
    p.static_and_lag[r] = s;
    p.rate[r] = a1[0] * h_dot[0] + a1[1] * h_dot[1] + a1[2] * h_dot[2] + a1[3] * h_dot[3];
  }
  return p;
}

}  // namespace rotorstudy::rotor
