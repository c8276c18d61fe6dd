// Unit quaternions → rotation matrices over arrays: unit_quaternion_matrix_rows
// (rotation/quaternion.hpp, the formula of SO3::matrix) per element. The Python package's
// SO3.as_matrix runs this.
//
// Arrays are contiguous: quaternions n×4 in (x, y, z, w) order, matrices n×9 row by row.
//
// In double on a CPU with AVX2 (core/vector_math.hpp's choice of instruction set), four
// quaternions at a time in AVX2 registers: the four are transposed into x, y, z, w registers, the
// nine entries computed with the scalar formula's operations in its order (no fused multiply-add;
// +, −, × are correctly rounded in every width, so the results are the scalar formula's bit for
// bit), and transposed back as two 4×4 blocks (entries 0-3 and 4-7 of four matrices) plus the four
// last entries. The scalar loop has 80 instructions per element, one load or store in three; it
// made as_matrix 1.09x the time of Eigen's 1 − 2(y² + z²) form over a fresh NumPy output in one
// process, and this loop 0.95x (10⁶ elements, AMD EPYC).
#pragma once

#include <cstddef>
#include <type_traits>

#include "kinema/core/vector_math.hpp"
#include "kinema/rotation/quaternion.hpp"

#ifdef KINEMA_HAVE_TARGET_DISPATCH
#include <immintrin.h>
#endif

namespace kinema {

#ifdef KINEMA_HAVE_TARGET_DISPATCH
namespace detail {

// Rows r0..r3 of a 4×4 block of doubles → its columns c0..c3.
KINEMA_TARGET_AVX2 inline __attribute__((always_inline)) void transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3,
                                                                         __m256d* c) {
  const __m256d a = _mm256_unpacklo_pd(r0, r1), b = _mm256_unpackhi_pd(r0, r1);
  const __m256d e = _mm256_unpacklo_pd(r2, r3), f = _mm256_unpackhi_pd(r2, r3);
  c[0] = _mm256_permute2f128_pd(a, e, 0x20);
  c[1] = _mm256_permute2f128_pd(b, f, 0x20);
  c[2] = _mm256_permute2f128_pd(a, e, 0x31);
  c[3] = _mm256_permute2f128_pd(b, f, 0x31);
}

// The first n − n % 4 matrices; returns how many it wrote.
KINEMA_TARGET_AVX2 inline std::size_t quaternions_to_matrices_avx2(const double* p, double* m, std::size_t n) {
  const __m256d two = _mm256_set1_pd(2.0);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4, p += 16, m += 36) {
    __m256d q[4];  // x, y, z, w of the four
    transpose4(_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8), _mm256_loadu_pd(p + 12), q);
    const __m256d x = q[0], y = q[1], z = q[2], w = q[3];
    const __m256d ww = _mm256_mul_pd(w, w), xx = _mm256_mul_pd(x, x), yy = _mm256_mul_pd(y, y),
                  zz = _mm256_mul_pd(z, z);
    const __m256d ww_xx = _mm256_add_pd(ww, xx), yy_zz = _mm256_add_pd(yy, zz);
    const __m256d h = _mm256_sub_pd(two, _mm256_add_pd(ww_xx, yy_zz)), k = _mm256_mul_pd(two, h);
    const __m256d xy = _mm256_mul_pd(x, y), wz = _mm256_mul_pd(w, z), xz = _mm256_mul_pd(x, z),
                  wy = _mm256_mul_pd(w, y), yz = _mm256_mul_pd(y, z), wx = _mm256_mul_pd(w, x);
    const __m256d e0 = _mm256_mul_pd(h, _mm256_sub_pd(ww_xx, yy_zz));
    const __m256d e1 = _mm256_mul_pd(k, _mm256_sub_pd(xy, wz));
    const __m256d e2 = _mm256_mul_pd(k, _mm256_add_pd(xz, wy));
    const __m256d e3 = _mm256_mul_pd(k, _mm256_add_pd(xy, wz));
    const __m256d e4 = _mm256_mul_pd(h, _mm256_sub_pd(_mm256_add_pd(ww, yy), _mm256_add_pd(xx, zz)));
    const __m256d e5 = _mm256_mul_pd(k, _mm256_sub_pd(yz, wx));
    const __m256d e6 = _mm256_mul_pd(k, _mm256_sub_pd(xz, wy));
    const __m256d e7 = _mm256_mul_pd(k, _mm256_add_pd(yz, wx));
    const __m256d e8 = _mm256_mul_pd(h, _mm256_sub_pd(_mm256_add_pd(ww, zz), _mm256_add_pd(xx, yy)));
    __m256d first[4], second[4];  // entries 0-3 and 4-7 of each matrix
    transpose4(e0, e1, e2, e3, first);
    transpose4(e4, e5, e6, e7, second);
    alignas(32) double last[4];
    _mm256_store_pd(last, e8);
    for (int j = 0; j < 4; ++j) {
      _mm256_storeu_pd(m + 9 * j, first[j]);
      _mm256_storeu_pd(m + 9 * j + 4, second[j]);
      m[9 * j + 8] = last[j];
    }
  }
  return i;
}

}  // namespace detail
#endif

// R(q_i) row by row into m + 9i, i < n.
template <class S>
void quaternions_to_matrices(const S* xyzw, S* m, std::size_t n) {
  std::size_t i = 0;
#ifdef KINEMA_HAVE_TARGET_DISPATCH
  if constexpr (std::is_same_v<S, double>)
    if (vector_math::detail::isa() != vector_math::detail::Isa::scalar)
      i = detail::quaternions_to_matrices_avx2(xyzw, m, n);
#endif
  for (; i < n; ++i) {
    const S* p = xyzw + 4 * i;
    unit_quaternion_matrix_rows(p[0], p[1], p[2], p[3], m + 9 * i);
  }
}

}  // namespace kinema
