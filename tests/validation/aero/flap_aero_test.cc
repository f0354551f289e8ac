// Validation of the flap aerodynamics as the blade's finite-state strips use it (issue 17):
// the steady flap effectiveness of the blade model's plain and servo flap strips against
// Glauert's thin-airfoil closed form, and the unsteady flap lift of the strip's state equation,
// integrated in time, against Theodorsen's flap functions (T1, T4, T10, T11; NACA Rep. 496).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "engine/rotor/aero/strip_aero.h"
#include "engine/rotor/aero/theodorsen.h"

namespace rotorstudy::rotor {
namespace {

constexpr double kPi = std::numbers::pi;
using Complex = std::complex<double>;

// Glauert (Abbott & von Doenhoff, Theory of Wing Sections, §8.2; Glauert 1926, Ch. X): a flap of
// chord fraction E deflects the camber line; with x = (c/2)(1 − cos θ) the hinge x_h = (1 − E)c
// sits at cos θ_h = 2E − 1, and the Fourier solution gives A0 = δ(π − θ_h)/π, A1 = 2δ sin θ_h/π,
// so dC_l/dδ = 2π(A0 + A1/2)/δ = 2(π − θ_h + sin θ_h) per rad.
double GlauertFlapEffectiveness(double e) {
  const double th = std::acos(2.0 * e - 1.0);
  return 2.0 * (kPi - th + std::sin(th));
}

// A strip as the blade model builds it (aeroelastic_model.cc): a plain flap of chord fraction E
// on the blade chord c_b, hinge c = 1 − 2E semichords; a servo flap as a plain flap of chord
// fraction E/(1 + E) on the extended chord (1 + E)c_b (PHYSICS.md §2.5 [REC]).
StripAerodynamics FlapStrip(double e, bool servo, double chord, AttachedFlowModel flow) {
  const double strip_chord = servo ? (1.0 + e) * chord : chord;
  JonesRfaOptions rfa;
  rfa.plain_flap = true;
  rfa.prandtl_glauert = false;
  rfa.flap_hinge = 1.0 - 2.0 * e * chord / strip_chord;
  StripAeroOptions o;
  o.attached_flow = flow;
  o.dynamic_stall = false;
  o.air_density = 1.0;
  StripSection s;
  s.semichord = 0.5 * strip_chord;
  s.flapped = true;
  return StripAerodynamics(s, RfaModel::JonesTheodorsen(rfa), o);
}

// Steady lift per radian of flap, as a coefficient on the blade chord c_b: Glauert for the plain
// flap, (1 + E) × Glauert(E/(1 + E)) for the servo flap (more chord carries the same section
// coefficient). Quasi-steady and RFA strips agree in steady state (the lag states vanish).
TEST(FlapAerodynamics, SteadyEffectivenessIsGlauertsThinAirfoilResult) {
  constexpr double kTol = 1e-12;  // closed form against closed form (Theodorsen T10 = Glauert)
  const double chord = 0.27;
  for (bool servo : {false, true}) {
    for (double e : {0.1, 0.2, 0.25, 0.3}) {
      const StripAerodynamics strip = FlapStrip(e, servo, chord, AttachedFlowModel::kQuasiSteady);
      StripMotion m;
      m.u_t = 150.0;
      m.flap = 0.01;
      StripLoads l;
      strip.Evaluate(m, StallSwitch{}, nullptr, nullptr, &l);
      const double cl_per_rad_on_blade_chord = l.lift / (0.5 * m.u_t * m.u_t * chord) / m.flap;
      const double expected =
          servo ? (1.0 + e) * GlauertFlapEffectiveness(e / (1.0 + e)) : GlauertFlapEffectiveness(e);
      EXPECT_NEAR(cl_per_rad_on_blade_chord, expected, kTol * expected)
          << (servo ? "servo" : "plain") << " E = " << e;
    }
  }
  // The seed's flaps: plain 0.20 c_b → 3.455/rad; servo 0.25 c_b → 1.25 × 3.455/rad.
  EXPECT_NEAR(GlauertFlapEffectiveness(0.2), 3.4546, 1e-4);
}

// Theodorsen's lift for a harmonic flap motion δ = δ0 e^{iks} (b = U = ρ = 1; NACA Rep. 496):
// L = −T4 δ̇ − T1 δ̈ + 2πC(k)[T10 δ/π + T11 δ̇/2π], so C_L/δ = −ikT4 + k²T1 + C(k)(2T10 + ikT11).
Complex TheodorsenFlapLift(double k, double hinge, Complex c_of_k) {
  const TheodorsenFlapFunctions t = ComputeTheodorsenFlapFunctions(hinge, -0.5);
  const Complex ik(0.0, k);
  return -ik * t.t4 + k * k * t.t1 + c_of_k * (2.0 * t.t10 + ik * t.t11);
}

// First harmonic of C_L of the strip's finite-state model, integrated by RK4 from rest through
// the transient (lags with time constant 1/0.0455 = 22 semichords) with δ = δ0 cos kt.
Complex IntegratedFlapLift(const StripAerodynamics& strip, double k, double hinge_unused) {
  (void)hinge_unused;
  const double delta0 = 0.01;
  const int n = strip.StateSize();
  std::vector<double> x(n, 0.0), k1(n), k2(n), k3(n), k4(n), tmp(n);
  auto motion = [&](double t) {
    StripMotion m;
    m.u_t = 1.0;
    m.flap = delta0 * std::cos(k * t);
    m.flap_rate = -delta0 * k * std::sin(k * t);
    m.flap_accel = -delta0 * k * k * std::cos(k * t);
    return m;
  };
  StripLoads l;
  auto rhs = [&](double t, const std::vector<double>& y, std::vector<double>& dy) {
    strip.Evaluate(motion(t), StallSwitch{}, y.data(), dy.data(), &l);
  };
  const double period = 2.0 * kPi / k;
  const int per_period = 400;
  const double dt = period / per_period;
  const int transient = static_cast<int>(std::ceil(600.0 / period));
  Complex sum = 0.0;
  double t = 0.0;
  for (int p = 0; p < transient + 2; ++p) {
    for (int s = 0; s < per_period; ++s) {
      if (p >= transient) {
        strip.Evaluate(motion(t), StallSwitch{}, x.data(), nullptr, &l);
        sum += l.cl * std::exp(Complex(0.0, -k * t));
      }
      rhs(t, x, k1);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
      rhs(t + 0.5 * dt, tmp, k2);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
      rhs(t + 0.5 * dt, tmp, k3);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + dt * k3[i];
      rhs(t + dt, tmp, k4);
      for (int i = 0; i < n; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      t += dt;
    }
  }
  return 2.0 * sum / (2.0 * per_period) / delta0;
}

// The RFA strip in time reproduces Theodorsen's flap lift with Jones' C(k) (to integrator and
// transient tolerance, 1e-5 of the amplitude) and with the exact C(k) within Jones' own
// approximation error (|C_J − C| ≤ 0.01453, PHYSICS.md §7) times |2T10 + ikT11|.
TEST(FlapAerodynamics, UnsteadyFlapLiftMatchesTheodorsensFlapFunctions) {
  constexpr double kIntegrationTol = 1e-5;
  constexpr double kJonesBound = 0.01453;
  const double hinge = 0.6;  // the seed's flaps: hinge at 0.8 of the (extended) chord
  StripAerodynamics strip = FlapStrip(0.2, false, 2.0, AttachedFlowModel::kUnsteadyRfa);
  ASSERT_EQ(strip.section().semichord, 1.0);
  const TheodorsenFlapFunctions t = ComputeTheodorsenFlapFunctions(hinge, -0.5);
  for (double k : {0.05, 0.2, 0.5, 1.0}) {
    const Complex model = IntegratedFlapLift(strip, k, hinge);
    const Complex jones = TheodorsenFlapLift(k, hinge, JonesTheodorsenApproximation(k));
    const Complex exact = TheodorsenFlapLift(k, hinge, TheodorsenFunction(k));
    EXPECT_LT(std::abs(model - jones), kIntegrationTol * std::abs(jones)) << "k = " << k;
    const double bound = kJonesBound * std::abs(2.0 * t.t10 + Complex(0.0, k) * t.t11);
    EXPECT_LT(std::abs(model - exact), bound + kIntegrationTol * std::abs(exact)) << "k = " << k;
    // Not a trivial agreement: the unsteady lift departs from the steady 2T10 by much more than
    // the tolerance at these k.
    EXPECT_GT(std::abs(exact - 2.0 * t.t10), 3.0 * bound) << "k = " << k;
  }
}

}  // namespace
}  // namespace rotorstudy::rotor
