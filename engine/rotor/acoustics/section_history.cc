// Section states from poses; see section_history.h.
#include "engine/rotor/acoustics/section_history.h"

#include <fmt/format.h>

#include <numbers>

#include "engine/core/errors.h"

namespace rotorstudy::rotor::acoustics {

std::vector<SectionState> SectionStatesFromPoses(double rotor_speed, int num_azimuths,
                                                 const std::vector<StripGeometry>& strips,
                                                 const std::vector<SectionPose>& poses) {
  const int n = num_azimuths;
  const int ns = static_cast<int>(strips.size());
  if (n < 8 || ns < 1 || poses.size() != static_cast<std::size_t>(n) * ns || !(rotor_speed > 0.0)) {
    throw InputError(fmt::format(
        "SectionStatesFromPoses: {} azimuths, {} strips, {} poses, rotor speed {} rad/s", n, ns,
        poses.size(), rotor_speed));
  }
  const double dtau = 2.0 * std::numbers::pi / (rotor_speed * n);
  std::vector<SectionState> out(poses.size());
  std::vector<Eigen::Vector3d> x(n), f(n), col[3];
  for (auto& c : col) c.resize(n);
  for (int i = 0; i < ns; ++i) {
    auto at = [&](int k) -> SectionState& { return out[static_cast<std::size_t>(k) * ns + i]; };
    for (int k = 0; k < n; ++k) {
      const SectionPose& p = poses[static_cast<std::size_t>(k) * ns + i];
      x[k] = p.position;
      f[k] = p.force_per_span;
      for (int c = 0; c < 3; ++c) col[c][k] = p.axes.col(c);
      SectionState& s = at(k);
      s.position = p.position;
      s.axes = p.axes;
      s.force_per_span = p.force_per_span;
      s.chord = strips[i].chord;
      s.span = strips[i].span;
      s.thickness_ratio = strips[i].thickness_ratio;
    }
    const std::vector<Eigen::Vector3d> v = PeriodicDerivative(x, dtau);
    const std::vector<Eigen::Vector3d> a = PeriodicDerivative(v, dtau);
    const std::vector<Eigen::Vector3d> j = PeriodicDerivative(a, dtau);
    const std::vector<Eigen::Vector3d> df = PeriodicDerivative(f, dtau);
    std::vector<Eigen::Vector3d> col_rate[3];
    for (int c = 0; c < 3; ++c) col_rate[c] = PeriodicDerivative(col[c], dtau);
    std::vector<Eigen::Vector3d> omega(n);
    for (int k = 0; k < n; ++k) {
      // ω× = Ȧ Aᵀ = Σ_c ȧ_c a_cᵀ; ω = vee of its skew part (holds for either handedness of A).
      Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
      for (int c = 0; c < 3; ++c) w += col_rate[c][k] * col[c][k].transpose();
      const Eigen::Matrix3d skew = 0.5 * (w - w.transpose());
      omega[k] = Eigen::Vector3d(skew(2, 1), skew(0, 2), skew(1, 0));
    }
    const std::vector<Eigen::Vector3d> alpha = PeriodicDerivative(omega, dtau);
    for (int k = 0; k < n; ++k) {
      SectionState& s = at(k);
      s.velocity = v[k];
      s.acceleration = a[k];
      s.jerk = j[k];
      s.force_per_span_rate = df[k];
      s.angular_velocity = omega[k];
      s.angular_acceleration = alpha[k];
    }
  }
  return out;
}

}  // namespace rotorstudy::rotor::acoustics
