// Vortex-filament kernels for the wake: viscous core models (Vatistas n, Scully, Lamb–Oseen) and
// the straight-segment Biot–Savart law desingularized by a core factor (Bhagwat & Leishman 2002).
// Inline and allocation-free: these are the inner loops of the wake influence and relaxation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

namespace rotorstudy::rotor {

// Core-radius convention, used by every model here: r_c is the radius of MAXIMUM SWIRL VELOCITY.
// Swirl v_θ(r) = Γ/(2πr)·K(r) with
//   Vatistas (Vatistas, Kozel & Mih 1991), order n: K = r²/(r_c^{2n} + r^{2n})^{1/n}
//     (n = 2 is the default, K(r_c) = 1/√2; n = 1 is Scully's core, K(r_c) = 1/2);
//   Lamb–Oseen: K = 1 − exp(−α r²/r_c²), α = 1.25643 (root of e^α = 1 + 2α), K(r_c) = 0.71533;
//   kPotential: K = 1 (no core; only for tests of the singular kernel).
enum class VortexCoreModel : int { kVatistas = 0, kScully = 1, kLambOseen = 2, kPotential = 3 };

inline constexpr double kLambOseenAlpha = 1.2564312086261696;

struct VortexCore {
  VortexCoreModel model = VortexCoreModel::kVatistas;
  double vatistas_n = 2.0;  // only for kVatistas, >= 1
  bool IsValid(std::string* why) const;
};

// K(h)/h² for perpendicular distance squared h2 = h² [m²] and core radius r_c [m]: finite at h = 0
// for every viscous model, so that segment velocities never divide by zero on the filament axis.
inline double CoreFactorOverH2(const VortexCore& core, double h2, double rc) {
  switch (core.model) {
    case VortexCoreModel::kVatistas: {
      if (core.vatistas_n == 2.0) return 1.0 / std::sqrt(rc * rc * rc * rc + h2 * h2);
      const double n = core.vatistas_n;
      return 1.0 / std::pow(std::pow(rc * rc, n) + std::pow(h2, n), 1.0 / n);
    }
    case VortexCoreModel::kScully:
      return 1.0 / (rc * rc + h2);
    case VortexCoreModel::kLambOseen: {
      const double x = kLambOseenAlpha * h2 / (rc * rc);
      return x > 1e-12 ? -std::expm1(-x) / h2 : kLambOseenAlpha / (rc * rc);
    }
    case VortexCoreModel::kPotential:
      return h2 > 0.0 ? 1.0 / h2 : 0.0;
  }
  return 0.0;
}

// Swirl factor K(r) = v_θ·2πr/Γ at radius r [m] (see VortexCoreModel).
inline double CoreSwirlFactor(const VortexCore& core, double r, double rc) {
  return r * r * CoreFactorOverH2(core, r * r, rc);
}

// Velocity [m/s] induced at p by the straight segment a→b [m] of circulation gamma [m²/s]
// (positive by the right-hand rule about a→b): v = Γ/(4π)·(r1×r2)/|r0|²·K(h)/h²·r0·(r1/|r1| −
// r2/|r2|), r1 = p − a, r2 = p − b, r0 = b − a, h = |r1×r2|/|r0| (Bhagwat & Leishman 2002, Eq. 12).
// Evaluated with two divisions per point (rotor model 5): r0·(r1/|r1| − r2/|r2|) =
// ((r0·r1)|r2| − (r0·r2)|r1|) / (|r1||r2|), and 1/|r0|² once per segment (SegmentConstants);
// SegmentVelocityBatch repeats these operations in this order, bit for bit.
// Returns zero for a degenerate segment or when p coincides with an end point.
struct SegmentConstants {
  Eigen::Vector3d r0;
  double l0sq = 0.0;
  double inv_l0sq = 0.0;         // 1/|r0|² [1/m²]
  double gamma_over_l0sq = 0.0;  // Γ/(4π)/|r0|² [1/s]
};

inline SegmentConstants MakeSegmentConstants(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                             double gamma) {
  SegmentConstants k;
  k.r0 = b - a;
  k.l0sq = k.r0.squaredNorm();
  if (k.l0sq > 0.0) {
    k.inv_l0sq = 1.0 / k.l0sq;
    k.gamma_over_l0sq = gamma / (4.0 * std::numbers::pi) * k.inv_l0sq;
  }
  return k;
}

inline Eigen::Vector3d SegmentVelocity(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const SegmentConstants& k,
                                       const VortexCore& core, double rc) {
  const Eigen::Vector3d r1 = p - a;
  const Eigen::Vector3d r2 = p - b;
  const double l1 = std::sqrt(r1.x() * r1.x() + r1.y() * r1.y() + r1.z() * r1.z());
  const double l2 = std::sqrt(r2.x() * r2.x() + r2.y() * r2.y() + r2.z() * r2.z());
  if (l1 == 0.0 || l2 == 0.0 || k.l0sq == 0.0) return Eigen::Vector3d::Zero();
  const double cx = r1.y() * r2.z() - r1.z() * r2.y();
  const double cy = r1.z() * r2.x() - r1.x() * r2.z();
  const double cz = r1.x() * r2.y() - r1.y() * r2.x();
  const double h2 = (cx * cx + cy * cy + cz * cz) * k.inv_l0sq;
  const double d1 = k.r0.x() * r1.x() + k.r0.y() * r1.y() + k.r0.z() * r1.z();
  const double d2 = k.r0.x() * r2.x() + k.r0.y() * r2.y() + k.r0.z() * r2.z();
  const double along = (d1 * l2 - d2 * l1) / (l1 * l2);
  const double factor = k.gamma_over_l0sq * CoreFactorOverH2(core, h2, rc) * along;
  return Eigen::Vector3d(factor * cx, factor * cy, factor * cz);
}

inline Eigen::Vector3d SegmentVelocity(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double gamma,
                                       const VortexCore& core, double rc) {
  return SegmentVelocity(p, a, b, MakeSegmentConstants(a, b, gamma), core, rc);
}

}  // namespace rotorstudy::rotor
