// The straight-segment Biot–Savart kernel of vortex_kernels.h evaluated at many field points at
// once (structure of arrays, eight points per AVX-512 instruction or four per AVX instruction,
// whichever the CPU has, chosen at run time). Each point
// gets exactly the IEEE operations of SegmentVelocity, in the same order (no reassociation, no
// reciprocals, no fused multiply-add), so accumulating segments here is bit-identical to summing
// SegmentVelocity point by point; only the loop order changes (segments outer, points inner).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/rotor/wake/vortex_kernels.h"

namespace rotorstudy::rotor {

// The instruction sets of the packed loop, narrowest first.
enum class PackedKernel : int { kScalar = 0, kAvx = 1, kAvx512 = 2 };

class SegmentVelocityBatch {
 public:
  // The widest packed loop this CPU runs (kScalar off x86-64).
  static PackedKernel Widest();
  // Uses the widest packed loop up to `limit` that the CPU runs (a narrower one for tests).
  explicit SegmentVelocityBatch(PackedKernel limit = PackedKernel::kAvx512);

  // Sets the field points [m] (the segments' frame) and zeroes their velocities.
  void SetPoints(const std::vector<Eigen::Vector3d>& points);
  int size() const { return size_; }
  // Zeroes the velocities (the points stay).
  void ZeroVelocities();

  // Adds the velocity [m/s] induced by the segment a→b [m] of circulation gamma [m²/s] and core
  // radius rc [m] at every point (SegmentVelocity, Bhagwat & Leishman 2002, Eq. 12).
  void AddSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double gamma,
                  const VortexCore& core, double rc);

  // Sum of the segments added since SetPoints at point i [m/s].
  Eigen::Vector3d Velocity(int i) const { return {vx_[i], vy_[i], vz_[i]}; }

 private:
  PackedKernel kernel_;
  int size_ = 0;
  // Padded to a multiple of 8 (the last point repeated); the padding's velocities are not read.
  std::vector<double> px_, py_, pz_, vx_, vy_, vz_;
};

}  // namespace rotorstudy::rotor
