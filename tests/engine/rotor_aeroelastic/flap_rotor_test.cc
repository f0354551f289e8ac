// Trailing-edge flaps on the trimmed rotor (issue 17, item 1) at the fast level (quasi-steady
// RFA, no stall, Drees inflow), BVI condition, Table 9.1 baseline: a small prescribed 4/rev flap
// input changes the 4/rev hub loads linearly (the finite-difference T of PHYSICS.md §2.16 at
// 0.5° and at 1° agree within 5 %); an undeflected plain flap without mass reproduces the
// flapless rotor (same strips) to round-off; the flap mass adds its centrifugal force
// m_f L_c Ω² r_c cos β_p to the root; a flap of zero chord and mass leaves only the flap drag of
// Eq. 4.56.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/problem/rotor/design_configurations.h"
#include "engine/problem/rotor/rotor_fidelity.h"
#include "engine/rotor/response/forward_flight.h"

namespace rotorstudy::rotor {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kM0 = 5.57;  // reference mass per span [kg/m] (PHYSICS.md §1.1)

const BladeAnalysis& Baseline() {
  static const BladeAnalysis a = [] {
    const problem::DesignConfiguration config(1, BaselineVariant::kTable9_1);
    auto sections = std::make_shared<const BladeSectionModel>(config.rotor().section_layout);
    return AnalyzeBlade(config.Blade(config.Baseline(), sections));
  }();
  return a;
}

ForwardFlightResult Solve(const std::vector<TrailingEdgeFlap>& flaps,
                          const std::vector<double>& breaks = {}) {
  const problem::RotorFidelity fid = problem::ResolveRotorFidelity(Fidelity{"fast", {}});
  AeroelasticOptions o = fid.model;
  o.flaps = flaps;
  o.strip_breaks = breaks;
  const BladeAeroelasticModel m(Baseline(), ReferenceRotor(BaselineVariant::kTable9_1).chord_m, o);
  ForwardFlightResult r =
      SolveForwardFlight(m, 4, kM0, {0.15, 6.5 * kDeg}, AircraftParameters{}, fid.flight);
  EXPECT_TRUE(r.converged()) << r.message;
  return r;
}

// The 12 cos/sin components of the 4/rev hub loads (nondimensional), the z of Eq. 7.66.
Eigen::VectorXd Vibration(const ForwardFlightResult& r) {
  Eigen::VectorXd z(12);
  for (int c = 0; c < 3; ++c) {
    z[2 * c] = r.vibratory_nd.force[c].cos;
    z[2 * c + 1] = r.vibratory_nd.force[c].sin;
    z[6 + 2 * c] = r.vibratory_nd.moment[c].cos;
    z[6 + 2 * c + 1] = r.vibratory_nd.moment[c].sin;
  }
  return z;
}

std::vector<TrailingEdgeFlap> DualServo(double outboard_4c_deg) {
  std::vector<TrailingEdgeFlap> f = DualServoFlaps(kM0);
  f[1].input.amplitude_rad[4] = outboard_4c_deg * kDeg;  // δ_4c of the outboard flap
  return f;
}

TEST(FlapRotor, SmallFourPerRevInputChangesTheFourPerRevHubLoadsLinearly) {
  constexpr double kLinearityTol = 0.05;  // issue 17: T at 0.5° and at 1° agree within 5 %
  const Eigen::VectorXd z0 = Vibration(Solve(DualServo(0.0)));
  const ForwardFlightResult half = Solve(DualServo(0.5));
  const ForwardFlightResult one = Solve(DualServo(1.0));
  const Eigen::VectorXd t_half = (Vibration(half) - z0) / 0.5;
  const Eigen::VectorXd t_one = (Vibration(one) - z0) / 1.0;
  RecordProperty("linearity", std::to_string((t_half - t_one).norm() / t_one.norm()));
  RecordProperty("sensitivity", std::to_string(t_one.norm() / z0.norm()));
  EXPECT_LT((t_half - t_one).norm(), kLinearityTol * t_one.norm())
      << "T(0.5) = " << t_half.transpose() << "\nT(1) = " << t_one.transpose();
  // The flap matters: 1° of 4/rev moves the 4/rev loads by more than 5 % of their size.
  EXPECT_GT(t_one.norm(), 0.05 * z0.norm());
  // The peak deflection seen by the blade is the input's.
  ASSERT_EQ(one.flaps.size(), one.psi.size());
  double peak = 0.0;
  for (const auto& step : one.flaps) peak = std::max(peak, std::abs(step[1].deflection_rad));
  EXPECT_NEAR(peak / kDeg, 1.0, 1e-3);
}

TEST(FlapRotor, UndeflectedMasslessPlainFlapReproducesTheFlaplessRotor) {
  constexpr double kRoundOff = 1e-9;
  std::vector<TrailingEdgeFlap> plain = SinglePlainFlap(kM0);
  plain[0].mass_kg_m = 0.0;
  const ForwardFlightResult flapless = Solve({}, {plain[0].inner(), plain[0].outer()});
  const ForwardFlightResult flapped = Solve(plain);
  const Eigen::VectorXd z = Vibration(flapless);
  EXPECT_LT((Vibration(flapped) - z).norm(), kRoundOff * z.norm());
  EXPECT_NEAR(flapped.power_w, flapless.power_w, kRoundOff * flapless.power_w);
  EXPECT_NEAR(flapped.trim.collective, flapless.trim.collective, 1e-9);
}

TEST(FlapRotor, FlapMassAddsItsCentrifugalForceAtTheRoot) {
  constexpr double kRelTol = 0.02;  // blade elongation, lag and flap motion of the c.g.
  std::vector<TrailingEdgeFlap> massive = DualServoFlaps(kM0);
  std::vector<double> breaks;
  double expected = 0.0;
  const double omega = Baseline().fe->blade().rotor_speed_rad_s;
  const double radius = Baseline().fe->blade().root_offset_m + Baseline().fe->blade().length_m;
  const double precone = Baseline().fe->blade().precone_rad;
  for (TrailingEdgeFlap& f : massive) {
    f.chord_fraction = 0.0;  // no aerodynamic change
    breaks.push_back(f.inner());
    breaks.push_back(f.outer());
    // In-plane radial (rotating hub x) force of the mass at f.centre·R along the preconed blade.
    expected +=
        f.mass_kg_m * f.span * radius * omega * omega * f.centre * radius * std::cos(precone);
  }
  const ForwardFlightResult without = Solve({}, breaks);
  const ForwardFlightResult with = Solve(massive);
  double mean_without = 0.0, mean_with = 0.0;
  for (const auto& l : without.root_loads) mean_without += l.force.x() / without.root_loads.size();
  for (const auto& l : with.root_loads) mean_with += l.force.x() / with.root_loads.size();
  RecordProperty("mass_ratio", std::to_string((mean_with - mean_without) / expected));
  EXPECT_NEAR((mean_with - mean_without) / expected, 1.0, kRelTol)
      << "root radial force " << mean_without << " N -> " << mean_with << " N";
}

TEST(FlapRotor, ZeroChordFlapLeavesOnlyTheFlapDrag) {
  std::vector<TrailingEdgeFlap> none = DualServo(1.0);
  std::vector<double> breaks;
  for (TrailingEdgeFlap& f : none) {
    f.chord_fraction = 0.0;
    f.mass_kg_m = 0.0;
    breaks.push_back(f.inner());
    breaks.push_back(f.outer());
  }
  const Eigen::VectorXd z0 = Vibration(Solve({}, breaks));
  const Eigen::VectorXd z_none = Vibration(Solve(none));
  const Eigen::VectorXd z_real = Vibration(Solve(DualServo(1.0)));
  const Eigen::VectorXd z_real0 = Vibration(Solve(DualServo(0.0)));
  // The drag 0.001|δ°| of Eq. 4.56 is all that is left: under 2 % of the real flap's effect.
  RecordProperty("drag_share", std::to_string((z_none - z0).norm() / (z_real - z_real0).norm()));
  EXPECT_LT((z_none - z0).norm(), 0.02 * (z_real - z_real0).norm());
  EXPECT_GT((z_none - z0).norm(), 0.0);  // the drag term is there
}

// A rigid (every mode frozen), untwisted, unconed Table 8.1 blade in vacuum (ρ = 1e-12) at zero
// pitch: the actuator holds the flap against its inertia about the hinge and the centrifugal
// "propeller" moment of its c.g. below the disk plane. With the c.g. x_g aft of the hinge, the
// hinge X_H aft of the elastic axis and I_h = I_cg + m x_g²: M_act = I_h δ̈ + m x_g sin δ Ω²
// (X_H + x_g cos δ) per unit span (rigid body rotating about the shaft; Coriolis acts along the
// span only), over the flap's span L_c R.
TEST(FlapRotor, ActuatorMomentInVacuumIsTheFlapsInertiaAndPropellerMoment) {
  constexpr double kTol = 1e-9;
  const problem::DesignConfiguration config(1, BaselineVariant::kTable8_1);
  auto sections = std::make_shared<const BladeSectionModel>(config.rotor().section_layout);
  const BladeAnalysis blade = AnalyzeBlade(config.Blade(config.Baseline(), sections));
  AeroelasticOptions o;
  o.air_density = 1e-12;
  o.dynamic_stall = false;
  o.frozen_modes = {"f1", "f2", "f3", "l1", "l2", "t1", "t2", "a1"};
  o.flaps = SinglePlainFlap(kM0);
  o.flaps[0].input.amplitude_rad[4] = 2.0 * kDeg;  // δ_4c
  const double chord = config.rotor().chord_m;
  const BladeAeroelasticModel m(blade, chord, o);
  std::vector<double> state(m.StateSize(), 0.0), dstate(m.StateSize());
  BladeSnapshot snap = m.MakeSnapshot();
  const double psi = 0.3, omega = m.omega();
  m.Evaluate(psi, state.data(), BladeControls{}, FlightInputs{}, nullptr, dstate.data(), &snap);
  const TrailingEdgeFlap& f = o.flaps[0];
  const double delta = f.input.Deflection(psi), delta_ddot = omega * omega * f.input.Accel(psi);
  const double cf = f.chord_fraction * chord;
  const double xg = f.cg_fraction * cf, xh = (1.0 - f.chord_fraction) * chord - 0.25 * chord;
  const double ih = f.mass_kg_m * (cf * cf / 12.0 + xg * xg);
  const double expected = f.span * m.radius() *
                          (ih * delta_ddot + f.mass_kg_m * xg * std::sin(delta) * omega * omega *
                                                 (xh + xg * std::cos(delta)));
  ASSERT_EQ(snap.flaps.size(), 1u);
  EXPECT_NEAR(snap.flaps[0].deflection_rad, delta, 1e-15);
  EXPECT_NEAR(snap.flaps[0].actuator_moment_nm, expected, kTol * std::abs(expected));
  EXPECT_NEAR(snap.flaps[0].actuator_power_w, expected * omega * f.input.Rate(psi),
              kTol * std::abs(expected * omega * f.input.Rate(psi)));
}

}  // namespace
}  // namespace rotorstudy::rotor
