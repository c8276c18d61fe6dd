// quaternions_to_rotation_vectors (rotation/rotvec_batch.hpp) in AVX2 registers, four quaternions
// at a time, software-pipelined; used with glibc's vector math library on CPUs whose widest
// instruction set is AVX2 (core/vector_math.hpp, KINEMA_HAVE_LIBMVEC). Internal.
//
// Why a kernel of its own: per element, Log(q) = 2 atan2(n, w)/n · v (quaternion_exp_log.hpp) costs
// one atan2, one square root and one division. The square root and the division run on the
// divider, which the atan2's polynomial does not use; in the block loops of rotvec_batch.hpp the
// three run one after the other (a block's square roots, then its atan2s, then its divisions),
// and the element costs their sum. Here the square roots of group k + 2 and the divisions of
// group k are issued beside the atan2 of group k + 1, so the divider works while the atan2 does
// (AMD EPYC, AVX2, 10⁶ random unit quaternions: 4.6-4.8 ms against 6.1 ms for the block loops,
// their atan2 calls alone 2.5-3.0 ms). The operations per element are those of the block loops, in the
// same order and without fused multiply-add, so the results are the same bit for bit:
// ±1·x is written as a sign-bit flip (exact), and f·(±x) = (±f)·x exactly.
#pragma once

#include <cstddef>
#include <cstring>

#include "kinema/core/vector_math.hpp"

#ifdef KINEMA_HAVE_LIBMVEC
#include <immintrin.h>

// The functions below are compiled as the block loops' AVX2 target (KINEMA_TARGET_AVX2 of
// core/vector_math.hpp): AVX2 with no product fused into a sum, also where the translation unit
// is compiled for FMA (KINEMA_HAVE_LIBMVEC is GCC's only).

namespace kinema::detail {

// Four quaternions (x, y, z, w rows at p) up to the atan2: the rows, the sign bit that makes w ≥ 0
// (SciPy's canonical sign at w = 0 with kScipySignAtPi, as quaternion_log_block_steps), w, ‖v‖,
// and the lanes that take the series (‖v‖² < series2) as a bit mask.
struct QuaternionLogGroup4 {
  __m256d row[4], sign, w, n;
  int series;
};

KINEMA_TARGET_AVX2 inline __attribute__((always_inline)) __m256d negative4(__m256d a) {
  return _mm256_cmp_pd(a, _mm256_setzero_pd(), _CMP_LT_OQ);
}
KINEMA_TARGET_AVX2 inline __attribute__((always_inline)) __m256d zero4(__m256d a) {
  return _mm256_cmp_pd(a, _mm256_setzero_pd(), _CMP_EQ_OQ);
}

template <bool kScipySignAtPi>
KINEMA_TARGET_AVX2 inline __attribute__((always_inline)) QuaternionLogGroup4 quaternion_log_group4(const double* p,
                                                                                                   double series2) {
  QuaternionLogGroup4 g;
  for (int k = 0; k < 4; ++k) g.row[k] = _mm256_loadu_pd(p + 4 * k);
  // 4×4 transpose: X, Y, Z, W hold one component of the four quaternions.
  const __m256d t0 = _mm256_unpacklo_pd(g.row[0], g.row[1]), t1 = _mm256_unpackhi_pd(g.row[0], g.row[1]);
  const __m256d t2 = _mm256_unpacklo_pd(g.row[2], g.row[3]), t3 = _mm256_unpackhi_pd(g.row[2], g.row[3]);
  const __m256d X = _mm256_permute2f128_pd(t0, t2, 0x20), Z = _mm256_permute2f128_pd(t0, t2, 0x31);
  const __m256d Y = _mm256_permute2f128_pd(t1, t3, 0x20), W = _mm256_permute2f128_pd(t1, t3, 0x31);
  __m256d flip = negative4(W);
  // w = 0 exactly (θ = π) is rare: SciPy's rule (the first non-zero of x, y, z positive) is
  // evaluated only for a group that has one.
  if constexpr (kScipySignAtPi) {
    const __m256d w_zero = zero4(W);
    if (_mm256_movemask_pd(w_zero)) {
      const __m256d first_negative = _mm256_or_pd(
          negative4(X), _mm256_and_pd(zero4(X), _mm256_or_pd(negative4(Y), _mm256_and_pd(zero4(Y), negative4(Z)))));
      flip = _mm256_or_pd(flip, _mm256_and_pd(w_zero, first_negative));
    }
  }
  g.sign = _mm256_and_pd(flip, _mm256_set1_pd(-0.0));
  g.w = _mm256_xor_pd(W, g.sign);
  // ‖v‖² in Eigen's squaredNorm order; the sign does not change the squares.
  const __m256d n2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(X, X), _mm256_mul_pd(Y, Y)), _mm256_mul_pd(Z, Z));
  g.n = _mm256_sqrt_pd(n2);
  g.series = _mm256_movemask_pd(_mm256_cmp_pd(n2, _mm256_set1_pd(series2), _CMP_LT_OQ));
  return g;
}

// The four rotation vectors from the half angles atan2(n, w): (2·half/n · ±v) · scale. Each row is
// stored whole (x, y, z and a fourth value) at o + 3k, in order, so the fourth value lands on the
// next element's x and is overwritten by it: o must have room for 13 values.
KINEMA_TARGET_AVX2 inline __attribute__((always_inline)) void quaternion_log_finish4(const QuaternionLogGroup4& g,
                                                                                     __m256d half, __m256d scale,
                                                                                     double* o) {
  const __m256d f = _mm256_div_pd(_mm256_mul_pd(_mm256_set1_pd(2.0), half), g.n);
  const __m256d signed_f = _mm256_xor_pd(f, g.sign);
  _mm256_storeu_pd(o, _mm256_mul_pd(_mm256_mul_pd(g.row[0], _mm256_permute4x64_pd(signed_f, 0x00)), scale));
  _mm256_storeu_pd(o + 3, _mm256_mul_pd(_mm256_mul_pd(g.row[1], _mm256_permute4x64_pd(signed_f, 0x55)), scale));
  _mm256_storeu_pd(o + 6, _mm256_mul_pd(_mm256_mul_pd(g.row[2], _mm256_permute4x64_pd(signed_f, 0xaa)), scale));
  _mm256_storeu_pd(o + 9, _mm256_mul_pd(_mm256_mul_pd(g.row[3], _mm256_permute4x64_pd(signed_f, 0xff)), scale));
}

// Log(q_i) · scale for n quaternions. series_element(i) is called for each element whose ‖v‖ is
// below the series threshold, after its group is written (it overwrites that element).
template <bool kScipySignAtPi, class SeriesElement>
KINEMA_TARGET_AVX2 void quaternions_to_rotation_vectors_avx2(const double* xyzw, double scale, double* v, std::size_t n,
                                                             double series2, const SeriesElement& series_element) {
  const __m256d s = _mm256_set1_pd(scale);
  const auto fix_series = [&](int mask, std::size_t first) {
    for (int l = 0; l < 4; ++l)
      if (mask & (1 << l)) series_element(first + std::size_t(l));
  };
  std::size_t i = 0;  // the first element not yet written
  // Groups g0 (atan2 done), g1 (square roots done) in flight; each round prepares the group after
  // g1, takes g1's atan2 and writes g0. A group's last store reaches one value past the group,
  // so a group is written here only while another element follows it. The groups with series
  // elements are noted and redone in batches: a call in the loop itself slows every round.
  if (n >= 13) {
    constexpr int kPending = 64;
    std::size_t pending_first[kPending];
    int pending_mask[kPending], pending = 0;
    const auto flush = [&] {
      for (int k = 0; k < pending; ++k) fix_series(pending_mask[k], pending_first[k]);
      pending = 0;
    };
    QuaternionLogGroup4 g0 = quaternion_log_group4<kScipySignAtPi>(xyzw, series2);
    __m256d h0 = _ZGVdN4vv_atan2(g0.n, g0.w);
    QuaternionLogGroup4 g1 = quaternion_log_group4<kScipySignAtPi>(xyzw + 16, series2);
    for (; i + 12 < n; i += 4) {
      const QuaternionLogGroup4 g2 = quaternion_log_group4<kScipySignAtPi>(xyzw + 4 * (i + 8), series2);
      const __m256d h1 = _ZGVdN4vv_atan2(g1.n, g1.w);
      quaternion_log_finish4(g0, h0, s, v + 3 * i);
      if (g0.series) {
        pending_first[pending] = i;
        pending_mask[pending] = g0.series;
        if (++pending == kPending) flush();
      }
      g0 = g1;
      h0 = h1;
      g1 = g2;
    }
    quaternion_log_finish4(g0, h0, s, v + 3 * i);
    flush();
    if (g0.series) fix_series(g0.series, i);
    i += 4;
  }
  // The last 1 to 12 elements: groups padded with copies of the last quaternion, written to a
  // buffer (the same operations per element, so the same results as in the loop).
  while (i < n) {
    const std::size_t m = n - i < 4 ? n - i : 4;
    double pad[16], out[13];
    for (std::size_t k = 0; k < 4; ++k)
      std::memcpy(pad + 4 * k, xyzw + 4 * (i + (k < m ? k : m - 1)), sizeof(double) * 4);
    const QuaternionLogGroup4 g = quaternion_log_group4<kScipySignAtPi>(pad, series2);
    quaternion_log_finish4(g, _ZGVdN4vv_atan2(g.n, g.w), s, out);
    std::memcpy(v + 3 * i, out, sizeof(double) * 3 * m);
    if (g.series) fix_series(g.series & ((1 << m) - 1), i);
    i += m;
  }
}

}  // namespace kinema::detail

#endif
