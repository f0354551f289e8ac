#include "engine/rotor/wake/segment_velocity_batch.h"

#include <algorithm>
#include <numbers>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace rotorstudy::rotor {
namespace {

#if defined(__x86_64__)
// The core models whose closed form the packed loops evaluate; the others (and CPUs without AVX)
// take SegmentVelocity point by point.
bool HasPackedCoreFactor(const VortexCore& core) {
  return (core.model == VortexCoreModel::kVatistas && core.vatistas_n == 2.0) ||
         core.model == VortexCoreModel::kScully;
}

bool CpuHasAvx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}

// (x1·x2 + y1·y2) + z1·z2, four at a time, as SegmentVelocity sums a dot product.
__attribute__((target("avx"))) inline __m256d Dot(__m256d x1, __m256d y1, __m256d z1, __m256d x2,
                                                  __m256d y2, __m256d z2) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x1, x2), _mm256_mul_pd(y1, y2)),
                       _mm256_mul_pd(z1, z2));
}

// Four points per instruction. Compiled for AVX without FMA, so every product and sum is rounded
// as in SegmentVelocity, in its order; n is a multiple of 4.
__attribute__((target("avx"))) void AddPackedAvx(const double* px_in, const double* py_in,
                                                 const double* pz_in, std::size_t n,
                                                 const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                 const SegmentConstants& k, const VortexCore& core,
                                                 double rc, double* vx_out, double* vy_out,
                                                 double* vz_out) {
  const bool vatistas = core.model == VortexCoreModel::kVatistas;
  const __m256d ax = _mm256_set1_pd(a.x()), ay = _mm256_set1_pd(a.y()), az = _mm256_set1_pd(a.z());
  const __m256d bx = _mm256_set1_pd(b.x()), by = _mm256_set1_pd(b.y()), bz = _mm256_set1_pd(b.z());
  const __m256d r0x = _mm256_set1_pd(k.r0.x()), r0y = _mm256_set1_pd(k.r0.y()),
                r0z = _mm256_set1_pd(k.r0.z());
  const __m256d inv_l0 = _mm256_set1_pd(k.inv_l0sq);
  const __m256d gv = _mm256_set1_pd(k.gamma_over_l0sq);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d zero = _mm256_setzero_pd();
  // Vatistas n = 2: 1/√(r_c⁴ + h⁴) with r_c⁴ = ((r_c·r_c)·r_c)·r_c; Scully: 1/(r_c² + h²).
  const __m256d core_term = _mm256_set1_pd(vatistas ? rc * rc * rc * rc : rc * rc);
  for (std::size_t i = 0; i < n; i += 4) {
    const __m256d px = _mm256_loadu_pd(px_in + i), py = _mm256_loadu_pd(py_in + i),
                  pz = _mm256_loadu_pd(pz_in + i);
    const __m256d r1x = _mm256_sub_pd(px, ax), r1y = _mm256_sub_pd(py, ay),
                  r1z = _mm256_sub_pd(pz, az);
    const __m256d r2x = _mm256_sub_pd(px, bx), r2y = _mm256_sub_pd(py, by),
                  r2z = _mm256_sub_pd(pz, bz);
    const __m256d l1 = _mm256_sqrt_pd(Dot(r1x, r1y, r1z, r1x, r1y, r1z));
    const __m256d l2 = _mm256_sqrt_pd(Dot(r2x, r2y, r2z, r2x, r2y, r2z));
    const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(r1y, r2z), _mm256_mul_pd(r1z, r2y));
    const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(r1z, r2x), _mm256_mul_pd(r1x, r2z));
    const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(r1x, r2y), _mm256_mul_pd(r1y, r2x));
    const __m256d h2 = _mm256_mul_pd(Dot(cx, cy, cz, cx, cy, cz), inv_l0);
    const __m256d d1 = Dot(r0x, r0y, r0z, r1x, r1y, r1z);
    const __m256d d2 = Dot(r0x, r0y, r0z, r2x, r2y, r2z);
    const __m256d along = _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(d1, l2), _mm256_mul_pd(d2, l1)),
                                        _mm256_mul_pd(l1, l2));
    const __m256d cf =
        vatistas
            ? _mm256_div_pd(one, _mm256_sqrt_pd(_mm256_add_pd(core_term, _mm256_mul_pd(h2, h2))))
            : _mm256_div_pd(one, _mm256_add_pd(core_term, h2));
    const __m256d factor = _mm256_mul_pd(_mm256_mul_pd(gv, cf), along);
    // A point on an end of the segment gets +0 (SegmentVelocity's guard).
    const __m256d on_end =
        _mm256_or_pd(_mm256_cmp_pd(l1, zero, _CMP_EQ_OQ), _mm256_cmp_pd(l2, zero, _CMP_EQ_OQ));
    _mm256_storeu_pd(vx_out + i,
                     _mm256_add_pd(_mm256_loadu_pd(vx_out + i),
                                   _mm256_andnot_pd(on_end, _mm256_mul_pd(factor, cx))));
    _mm256_storeu_pd(vy_out + i,
                     _mm256_add_pd(_mm256_loadu_pd(vy_out + i),
                                   _mm256_andnot_pd(on_end, _mm256_mul_pd(factor, cy))));
    _mm256_storeu_pd(vz_out + i,
                     _mm256_add_pd(_mm256_loadu_pd(vz_out + i),
                                   _mm256_andnot_pd(on_end, _mm256_mul_pd(factor, cz))));
  }
}

bool CpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

// GCC 12's _mm512_sqrt_pd starts from _mm512_undefined_pd(), which -Wmaybe-uninitialized reports
// under the optimize attribute (a false positive: every lane is written).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// (x1·x2 + y1·y2) + z1·z2, eight at a time.
__attribute__((target("avx512f"), optimize("fp-contract=off"))) inline __m512d Dot8(
    __m512d x1, __m512d y1, __m512d z1, __m512d x2, __m512d y2, __m512d z2) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(x1, x2), _mm512_mul_pd(y1, y2)),
                       _mm512_mul_pd(z1, z2));
}

// AddPackedAvx eight points per instruction: AVX-512F has fused multiply-add, so contraction is
// switched off for these functions (fp-contract=off) to keep SegmentVelocity's roundings; n is a
// multiple of 8. Written out beside the AVX loop rather than shared: GCC compiles a template
// body for one target only, and one loop in GCC's vector extension inlined into both targets
// ran the standard evaluation 12 % slower than the AVX intrinsics (3.11 against 2.77 s);
// validation_vortex_kernels holds every loop to SegmentVelocity bit for bit.
__attribute__((target("avx512f"), optimize("fp-contract=off"))) void AddPackedAvx512(
    const double* px_in, const double* py_in, const double* pz_in, std::size_t n,
    const Eigen::Vector3d& a, const Eigen::Vector3d& b, const SegmentConstants& k,
    const VortexCore& core, double rc, double* vx_out, double* vy_out, double* vz_out) {
  const bool vatistas = core.model == VortexCoreModel::kVatistas;
  const __m512d ax = _mm512_set1_pd(a.x()), ay = _mm512_set1_pd(a.y()), az = _mm512_set1_pd(a.z());
  const __m512d bx = _mm512_set1_pd(b.x()), by = _mm512_set1_pd(b.y()), bz = _mm512_set1_pd(b.z());
  const __m512d r0x = _mm512_set1_pd(k.r0.x()), r0y = _mm512_set1_pd(k.r0.y()),
                r0z = _mm512_set1_pd(k.r0.z());
  const __m512d inv_l0 = _mm512_set1_pd(k.inv_l0sq);
  const __m512d gv = _mm512_set1_pd(k.gamma_over_l0sq);
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d core_term = _mm512_set1_pd(vatistas ? rc * rc * rc * rc : rc * rc);
  for (std::size_t i = 0; i < n; i += 8) {
    const __m512d px = _mm512_loadu_pd(px_in + i), py = _mm512_loadu_pd(py_in + i),
                  pz = _mm512_loadu_pd(pz_in + i);
    const __m512d r1x = _mm512_sub_pd(px, ax), r1y = _mm512_sub_pd(py, ay),
                  r1z = _mm512_sub_pd(pz, az);
    const __m512d r2x = _mm512_sub_pd(px, bx), r2y = _mm512_sub_pd(py, by),
                  r2z = _mm512_sub_pd(pz, bz);
    const __m512d l1 = _mm512_sqrt_pd(Dot8(r1x, r1y, r1z, r1x, r1y, r1z));
    const __m512d l2 = _mm512_sqrt_pd(Dot8(r2x, r2y, r2z, r2x, r2y, r2z));
    const __m512d cx = _mm512_sub_pd(_mm512_mul_pd(r1y, r2z), _mm512_mul_pd(r1z, r2y));
    const __m512d cy = _mm512_sub_pd(_mm512_mul_pd(r1z, r2x), _mm512_mul_pd(r1x, r2z));
    const __m512d cz = _mm512_sub_pd(_mm512_mul_pd(r1x, r2y), _mm512_mul_pd(r1y, r2x));
    const __m512d h2 = _mm512_mul_pd(Dot8(cx, cy, cz, cx, cy, cz), inv_l0);
    const __m512d d1 = Dot8(r0x, r0y, r0z, r1x, r1y, r1z);
    const __m512d d2 = Dot8(r0x, r0y, r0z, r2x, r2y, r2z);
    const __m512d along = _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(d1, l2), _mm512_mul_pd(d2, l1)),
                                        _mm512_mul_pd(l1, l2));
    const __m512d cf =
        vatistas
            ? _mm512_div_pd(one, _mm512_sqrt_pd(_mm512_add_pd(core_term, _mm512_mul_pd(h2, h2))))
            : _mm512_div_pd(one, _mm512_add_pd(core_term, h2));
    const __m512d factor = _mm512_mul_pd(_mm512_mul_pd(gv, cf), along);
    // A point on an end of the segment gets +0 (SegmentVelocity's guard): add only where
    // neither distance is zero.
    const __mmask8 off_ends =
        _mm512_cmp_pd_mask(l1, zero, _CMP_NEQ_UQ) & _mm512_cmp_pd_mask(l2, zero, _CMP_NEQ_UQ);
    const __m512d ux = _mm512_maskz_mov_pd(off_ends, _mm512_mul_pd(factor, cx));
    const __m512d uy = _mm512_maskz_mov_pd(off_ends, _mm512_mul_pd(factor, cy));
    const __m512d uz = _mm512_maskz_mov_pd(off_ends, _mm512_mul_pd(factor, cz));
    _mm512_storeu_pd(vx_out + i, _mm512_add_pd(_mm512_loadu_pd(vx_out + i), ux));
    _mm512_storeu_pd(vy_out + i, _mm512_add_pd(_mm512_loadu_pd(vy_out + i), uy));
    _mm512_storeu_pd(vz_out + i, _mm512_add_pd(_mm512_loadu_pd(vz_out + i), uz));
  }
}
#pragma GCC diagnostic pop
#endif

}  // namespace

PackedKernel SegmentVelocityBatch::Widest() {
#if defined(__x86_64__)
  if (CpuHasAvx512()) return PackedKernel::kAvx512;
  if (CpuHasAvx()) return PackedKernel::kAvx;
#endif
  return PackedKernel::kScalar;
}

SegmentVelocityBatch::SegmentVelocityBatch(PackedKernel limit)
    : kernel_(static_cast<PackedKernel>(
          std::min(static_cast<int>(limit), static_cast<int>(Widest())))) {}

void SegmentVelocityBatch::SetPoints(const std::vector<Eigen::Vector3d>& points) {
  size_ = static_cast<int>(points.size());
  const std::size_t padded = (points.size() + 7) / 8 * 8;
  for (std::vector<double>* v : {&px_, &py_, &pz_}) v->resize(padded);
  for (std::vector<double>* v : {&vx_, &vy_, &vz_}) v->assign(padded, 0.0);
  for (std::size_t i = 0; i < padded; ++i) {
    const Eigen::Vector3d& p = points[std::min(i, points.size() - 1)];
    px_[i] = p.x();
    py_[i] = p.y();
    pz_[i] = p.z();
  }
}

void SegmentVelocityBatch::ZeroVelocities() {
  for (std::vector<double>* v : {&vx_, &vy_, &vz_}) std::fill(v->begin(), v->end(), 0.0);
}

void SegmentVelocityBatch::AddSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      double gamma, const VortexCore& core, double rc) {
  const std::size_t n = px_.size();
  const SegmentConstants k = MakeSegmentConstants(a, b, gamma);
#if defined(__x86_64__)
  // A zero-length segment (SegmentVelocity's zero) goes the scalar way.
  const bool packed = k.l0sq > 0.0 && HasPackedCoreFactor(core);
  if (packed && kernel_ == PackedKernel::kAvx512) {
    AddPackedAvx512(px_.data(), py_.data(), pz_.data(), n, a, b, k, core, rc, vx_.data(),
                    vy_.data(), vz_.data());
    return;
  }
  if (packed && kernel_ == PackedKernel::kAvx) {
    AddPackedAvx(px_.data(), py_.data(), pz_.data(), n, a, b, k, core, rc, vx_.data(), vy_.data(),
                 vz_.data());
    return;
  }
#endif
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v =
        SegmentVelocity(Eigen::Vector3d(px_[i], py_[i], pz_[i]), a, b, k, core, rc);
    vx_[i] += v.x();
    vy_[i] += v.y();
    vz_[i] += v.z();
  }
}

}  // namespace rotorstudy::rotor
