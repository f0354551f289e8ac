// Section states from poses alone (section_history.h): a blade strip that rotates, flaps at
// 2/rev and pitches at 1/rev, with a 3/rev load, has velocity, acceleration, jerk, angular velocity
// and acceleration and force rate in closed form; the periodic differences must reproduce them
// with fourth-order convergence in the azimuth step.
#include "engine/rotor/acoustics/section_history.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/errors.h"

namespace rotorstudy::rotor::acoustics {
namespace {

constexpr double kOmega = 40.0;   // Ω [rad/s]
constexpr double kRadius = 3.5;   // strip radius [m]
constexpr double kFlap = 0.05;    // 2/rev out-of-plane amplitude [m]
constexpr double kPitch0 = 0.12;  // θ0 [rad]
constexpr double kPitch1 = 0.04;  // 1/rev pitch amplitude [rad]
constexpr double kLoad0 = 900.0;  // mean normal force per span [N/m]
constexpr double kLoad3 = 150.0;  // its 3/rev amplitude [N/m]

// Closed-form state of the strip at ψ = Ωt (hub frame, ψ = 0 over the tail).
SectionState Exact(double psi) {
  const double w = kOmega;
  const Eigen::Vector3d er(std::cos(psi), std::sin(psi), 0.0);
  const Eigen::Vector3d et(-std::sin(psi), std::cos(psi), 0.0);
  const Eigen::Vector3d k = Eigen::Vector3d::UnitZ();
  SectionState s;
  s.position = kRadius * er + kFlap * std::sin(2 * psi) * k;
  s.velocity = kRadius * w * et + 2 * kFlap * w * std::cos(2 * psi) * k;
  s.acceleration = -kRadius * w * w * er - 4 * kFlap * w * w * std::sin(2 * psi) * k;
  s.jerk = -kRadius * w * w * w * et - 8 * kFlap * w * w * w * std::cos(2 * psi) * k;
  // Pitch θ about the radial line: chord (LE → TE) −cosθ e_t − sinθ k, normal −sinθ e_t + cosθ k.
  const double th = kPitch0 + kPitch1 * std::sin(psi);
  const double th_dot = kPitch1 * w * std::cos(psi);
  const double th_ddot = -kPitch1 * w * w * std::sin(psi);
  s.axes.col(0) = -std::cos(th) * et - std::sin(th) * k;
  s.axes.col(1) = -std::sin(th) * et + std::cos(th) * k;
  s.axes.col(2) = er;
  s.angular_velocity = w * k + th_dot * er;
  s.angular_acceleration = th_ddot * er + th_dot * w * et;
  s.force_per_span = (kLoad0 + kLoad3 * std::cos(3 * psi)) * k;
  s.force_per_span_rate = -3 * kLoad3 * w * std::sin(3 * psi) * k;
  return s;
}

struct Errors {
  double velocity = 0, acceleration = 0, jerk = 0, omega = 0, alpha = 0, force_rate = 0;
};

Errors Measure(int n) {
  std::vector<SectionPose> poses;
  for (int k = 0; k < n; ++k) {
    const SectionState e = Exact(2 * std::numbers::pi * k / n);
    poses.push_back({e.position, e.axes, e.force_per_span});
  }
  const std::vector<SectionState> got =
      SectionStatesFromPoses(kOmega, n, {{0.3, 0.2, 0.12}}, poses);
  Errors err;
  auto rel = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double scale) {
    return (a - b).norm() / scale;
  };
  for (int k = 0; k < n; ++k) {
    const SectionState e = Exact(2 * std::numbers::pi * k / n);
    const SectionState& g = got[k];
    EXPECT_EQ(g.chord, 0.3);
    EXPECT_EQ(g.span, 0.2);
    EXPECT_EQ(g.thickness_ratio, 0.12);
    const double w = kOmega;
    err.velocity = std::max(err.velocity, rel(g.velocity, e.velocity, kRadius * w));
    err.acceleration =
        std::max(err.acceleration, rel(g.acceleration, e.acceleration, kRadius * w * w));
    err.jerk = std::max(err.jerk, rel(g.jerk, e.jerk, kRadius * w * w * w));
    err.omega = std::max(err.omega, rel(g.angular_velocity, e.angular_velocity, w));
    err.alpha =
        std::max(err.alpha, rel(g.angular_acceleration, e.angular_acceleration, kPitch1 * w * w));
    err.force_rate =
        std::max(err.force_rate, rel(g.force_per_span_rate, e.force_per_span_rate, kLoad3 * w));
  }
  return err;
}

TEST(SectionHistory, MatchesTheClosedFormMotionAtOneDegree) {
  const Errors e = Measure(360);
  // 4th-order differences at Δψ = 1°: (nΔψ)^4/30 ≈ 1e-7 for the 3/rev content.
  EXPECT_LT(e.velocity, 1e-7);
  EXPECT_LT(e.acceleration, 1e-7);
  EXPECT_LT(e.jerk, 1e-6);
  EXPECT_LT(e.omega, 1e-7);
  EXPECT_LT(e.alpha, 1e-6);
  EXPECT_LT(e.force_rate, 1e-6);
}

TEST(SectionHistory, ConvergesAtFourthOrder) {
  const Errors coarse = Measure(90);
  const Errors fine = Measure(180);
  for (auto [c, f] :
       {std::pair{coarse.velocity, fine.velocity}, std::pair{coarse.jerk, fine.jerk},
        std::pair{coarse.alpha, fine.alpha}, std::pair{coarse.force_rate, fine.force_rate}}) {
    EXPECT_GT(c / f, 14.0) << c << " -> " << f;
    EXPECT_LT(c / f, 18.0) << c << " -> " << f;
  }
}

TEST(SectionHistory, RejectsMismatchedSizes) {
  std::vector<SectionPose> poses(10);
  EXPECT_THROW(SectionStatesFromPoses(kOmega, 10, {{0.3, 0.2, 0.12}, {0.3, 0.2, 0.12}}, poses),
               InputError);
  EXPECT_THROW(SectionStatesFromPoses(0.0, 10, {{0.3, 0.2, 0.12}}, poses), InputError);
}

}  // namespace
}  // namespace rotorstudy::rotor::acoustics
