// Validation of the vortex-filament kernels (PHYSICS.md §7 "Vortex kernels"): straight-segment
// Biot–Savart against the closed form, the polygonal ring, and the viscous core models with the
// core-radius convention (r_c = radius of maximum swirl) tested explicitly.
#include "engine/rotor/wake/vortex_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "engine/rotor/wake/segment_velocity_batch.h"

namespace rotorstudy::rotor {
namespace {

constexpr double kPi = std::numbers::pi;
const VortexCore kPotential{VortexCoreModel::kPotential, 2.0};
const VortexCore kVatistas2{VortexCoreModel::kVatistas, 2.0};
const VortexCore kScully{VortexCoreModel::kScully, 2.0};
const VortexCore kLambOseen{VortexCoreModel::kLambOseen, 2.0};

// Segment from (−L, 0, 0) to (L, 0, 0), Γ = 1, point (0, 1, 0) on the bisector at h = 1:
// v = Γ/(4πh)·2L/sqrt(L² + h²) along +z (right-hand rule).
TEST(VortexKernels, StraightSegmentMatchesClosedFormOnItsBisector) {
  constexpr double kTol = 5e-11;  // the reference values are given to 10 decimals
  auto v = [](double half_length) {
    return SegmentVelocity({0, 1, 0}, {-half_length, 0, 0}, {half_length, 0, 0}, 1.0, kPotential,
                           0.0);
  };
  EXPECT_NEAR(v(1.0).z(), 0.1125395395, kTol);
  EXPECT_NEAR(v(10.0).z(), 0.1583650874, kTol);
  EXPECT_NEAR(v(1e7).z(), 1.0 / (2.0 * kPi), 1e-12);
  EXPECT_NEAR(v(1.0).x(), 0.0, 1e-17);
  EXPECT_NEAR(v(1.0).y(), 0.0, 1e-17);
  // Reversing the segment reverses the velocity; points on the axis get none.
  EXPECT_NEAR(SegmentVelocity({0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, 1.0, kPotential, 0.0).z(),
              -0.1125395395, kTol);
  EXPECT_EQ(SegmentVelocity({3, 0, 0}, {-1, 0, 0}, {1, 0, 0}, 1.0, kVatistas2, 0.1).norm(), 0.0);
  EXPECT_EQ(SegmentVelocity({1, 0, 0}, {-1, 0, 0}, {1, 0, 0}, 1.0, kVatistas2, 0.1).norm(), 0.0);
}

// A ring of radius R with Γ induces Γ/(2R) at its centre; an inscribed N-gon gives
// (Γ/(2R))·(N/π)·tan(π/N), i.e. second-order convergence in 1/N.
TEST(VortexKernels, PolygonalRingConvergesAtSecondOrderToGammaOverTwoR) {
  const double radius = 2.0;
  auto centre = [&](int n) {
    double w = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * kPi * i / n;
      const double a1 = 2 * kPi * (i + 1) / n;
      w += SegmentVelocity({0, 0, 0}, {radius * std::cos(a0), radius * std::sin(a0), 0},
                           {radius * std::cos(a1), radius * std::sin(a1), 0}, 1.0, kPotential, 0.0)
               .z();
    }
    return w;
  };
  const double exact = 1.0 / (2.0 * radius);
  const double e36 = centre(36) - exact;
  const double e72 = centre(72) - exact;
  EXPECT_NEAR(centre(36), exact * 36 / kPi * std::tan(kPi / 36), 1e-12);
  EXPECT_NEAR(e36 / e72, 4.0, 0.01);
  EXPECT_LT(std::abs(centre(4096) - exact), 1e-6 * exact);
}

TEST(VortexKernels, CoreModelsAtTheCoreRadius) {
  constexpr double kTol = 5e-9;  // references given to 8 decimals
  const double rc = 0.027;
  EXPECT_NEAR(CoreSwirlFactor(kVatistas2, rc, rc), 0.70710678, kTol);
  EXPECT_NEAR(CoreSwirlFactor(kScully, rc, rc), 0.5, 1e-15);
  EXPECT_NEAR(CoreSwirlFactor(kLambOseen, rc, rc), 0.71533186, kTol);
  EXPECT_NEAR(std::exp(kLambOseenAlpha), 1.0 + 2.0 * kLambOseenAlpha, 1e-14);
  // A long straight filament at distance r_c carries the same factor: v = K·Γ/(2πr_c).
  const double v = SegmentVelocity({0, rc, 0}, {-1e4, 0, 0}, {1e4, 0, 0}, 1.0, kVatistas2, rc).z();
  EXPECT_NEAR(v / (1.0 / (2 * kPi * rc)), 0.70710678, kTol);
  // Far from the core every model returns the potential kernel.
  for (const VortexCore& c : {kVatistas2, kScully, kLambOseen}) {
    EXPECT_NEAR(CoreSwirlFactor(c, 100 * rc, rc), 1.0, 1e-3);
  }
}

// The convention: r_c is where the swirl v_θ = Γ K(r)/(2πr) peaks, for every model (Vatistas of
// any order n, Scully, Lamb–Oseen with α = 1.25643).
TEST(VortexKernels, CoreRadiusIsTheRadiusOfMaximumSwirlForEveryModel) {
  const double rc = 0.05;
  for (const VortexCore& c :
       {kVatistas2, kScully, kLambOseen, VortexCore{VortexCoreModel::kVatistas, 3.0}}) {
    double best_r = 0.0;
    double best_v = 0.0;
    for (int i = 1; i <= 200000; ++i) {
      const double r = 4.0 * rc * i / 200000;
      const double v = CoreSwirlFactor(c, r, rc) / r;
      if (v > best_v) {
        best_v = v;
        best_r = r;
      }
    }
    EXPECT_NEAR(best_r / rc, 1.0, 1e-4) << "model " << static_cast<int>(c.model);
  }
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The batched kernel (SIMD over the field points) must give the scalar kernel's sums bit for bit,
// for every core model, including the degenerate cases: a point on an end of a segment, a point on
// the filament axis, a zero-length segment, and −0 sums. A regression guard of the batching (the
// physics of the kernel is tested above).
// Every packed loop this CPU runs is checked (the AVX-512 one where the CPU has it, AVX, and
// the scalar fallback).
class SegmentVelocityBatchKernels : public ::testing::TestWithParam<PackedKernel> {};

TEST_P(SegmentVelocityBatchKernels, SumsAreBitIdenticalToSummingSegmentVelocity) {
  if (static_cast<int>(GetParam()) > static_cast<int>(SegmentVelocityBatch::Widest())) {
    GTEST_SKIP() << "this CPU does not run the packed loop " << static_cast<int>(GetParam());
  }
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  auto random_point = [&] { return Eigen::Vector3d(coord(rng), coord(rng), coord(rng)); };
  for (const VortexCore& core :
       {kVatistas2, kScully, kLambOseen, kPotential, VortexCore{VortexCoreModel::kVatistas, 3.0}}) {
    std::vector<Eigen::Vector3d> points(37);
    for (Eigen::Vector3d& p : points) p = random_point();
    struct Seg {
      Eigen::Vector3d a, b;
      double gamma, rc;
    };
    std::vector<Seg> segments;
    for (int s = 0; s < 200; ++s) {
      segments.push_back(
          {random_point(), random_point(), coord(rng), 0.01 + 0.05 * std::abs(coord(rng))});
    }
    segments.push_back({points[3], random_point(), 1.3, 0.02});   // point 3 on an end
    segments.push_back({random_point(), points[5], -0.7, 0.02});  // point 5 on an end
    segments.push_back({points[8], points[8], 2.0, 0.02});        // zero length
    const Eigen::Vector3d mid = 0.5 * (segments[0].a + segments[0].b);
    points[10] = mid;  // on the axis of segment 0
    SegmentVelocityBatch batch(GetParam());
    batch.SetPoints(points);
    std::vector<Eigen::Vector3d> scalar(points.size(), Eigen::Vector3d::Zero());
    for (const Seg& s : segments) {
      batch.AddSegment(s.a, s.b, s.gamma, core, s.rc);
      for (std::size_t i = 0; i < points.size(); ++i) {
        scalar[i] += SegmentVelocity(points[i], s.a, s.b, s.gamma, core, s.rc);
      }
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d v = batch.Velocity(static_cast<int>(i));
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(SameBits(v[c], scalar[i][c]))
            << "model " << static_cast<int>(core.model) << " point " << i << " component " << c
            << ": " << v[c] << " vs " << scalar[i][c];
      }
    }
  }
  // A sum of −0 stays −0 only if nothing is added: the zero-length segment adds +0 in both.
  SegmentVelocityBatch batch(GetParam());
  batch.SetPoints({Eigen::Vector3d(1, 0, 0)});
  batch.AddSegment({0, 0, 0}, {0, 0, 0}, 1.0, kVatistas2, 0.1);
  EXPECT_TRUE(SameBits(batch.Velocity(0).x(), 0.0));
}

INSTANTIATE_TEST_SUITE_P(PackedLoops, SegmentVelocityBatchKernels,
                         ::testing::Values(PackedKernel::kScalar, PackedKernel::kAvx,
                                           PackedKernel::kAvx512));

}  // namespace
}  // namespace rotorstudy::rotor
