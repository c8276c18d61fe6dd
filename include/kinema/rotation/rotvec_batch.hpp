// Rotation vectors ↔ quaternions over arrays: SO3::exp and SO3::log in the steps of their kernels
// (rotation/detail/quaternion_exp_log.hpp), with
// the half-angle sines and cosines (exp) and the atan2s (log) of a block of elements evaluated
// together by core/vector_math.hpp (glibc's vector math library when KINEMA_USE_LIBMVEC is
// defined, else std:: per element, which gives exactly SO3::from_rotation_vector and SO3::log).
// The Python package's from_rotvec and as_rotvec run these.
//
// Arrays are contiguous: rotation vectors n×3, quaternions n×4 in (x, y, z, w) order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinema/core/scalar.hpp"
#include "kinema/core/series.hpp"
#include "kinema/core/vector_math.hpp"
#include "kinema/rotation/detail/quaternion_exp_log.hpp"
#include "kinema/rotation/detail/quaternion_log_avx2.hpp"

namespace kinema {

// The loops below run a block of elements structure-of-arrays: each is a branch-free loop over
// plain arrays, so the compiler vectorises it (in the widest instruction set the CPU has, through
// vector_math::with_widest_target; the sines, cosines and atan2s go through core/vector_math.hpp),
// with the same operations in the same order per element as the scalar kernels, hence the same
// results. The series branch (tiny angles), rare, is redone per element afterwards where a block
// has such elements. The rare elements are counted in an integer: a sum in S would be a serial
// chain of additions (the compiler may not reorder them), one per element. The last loop of a
// block writes the interleaved output directly (10⁶ elements, AVX2, blocks of 64: from_rotvec
// 5.7-6.5 ms and as_rotvec 6.4-6.5 ms, against 10.2-10.5 and 9.7 ms for a block of 256 written
// to a buffer in L1 and copied out, whose copy waited on the output's cache misses).

// Quaternions of Exp(v_i · scale). Returns the index of the first element with a non-finite
// component, or −1; the quaternions of elements before it are written, later ones are not.
template <class S>
std::int64_t rotation_vectors_to_quaternions(const S* v, S scale, S* xyzw, std::size_t n) {
  return vector_math::with_widest_target([&]() KINEMA_LOOP_BODY -> std::int64_t {
    KINEMA_FP_CONTRACT_OFF
    constexpr std::size_t B = vector_math::kBlock;
    const S tiny2 = S(constants<S>::small_angle) * S(constants<S>::small_angle);
    const S huge = std::numeric_limits<S>::max();
    S x0[B], x1[B], x2[B], t2[B], t[B], half[B], sh[B], ch[B];
    for (std::size_t b = 0; b < n; b += B) {
      std::size_t m = std::min(B, n - b);
      const S* vb = v + 3 * b;
      // Rare elements: θ² below the series threshold, or not finite (a non-finite component makes
      // θ² NaN or ∞; so does a finite one whose square overflows, which the scan below tells apart).
      std::size_t rare = 0;
      for (std::size_t e = 0; e < m; ++e) {
        x0[e] = vb[3 * e] * scale;
        x1[e] = vb[3 * e + 1] * scale;
        x2[e] = vb[3 * e + 2] * scale;
        // θ² summed in the order of Eigen's squaredNorm of a 3-vector (SO3::exp).
        t2[e] = (x0[e] * x0[e] + x1[e] * x1[e]) + x2[e] * x2[e];
        t[e] = std::sqrt(t2[e]);
        half[e] = t[e] / S(2);
        rare += static_cast<std::size_t>(!(t2[e] >= tiny2) | !(t2[e] <= huge));
      }
      std::int64_t bad = -1;
      if (rare > 0) {
        for (std::size_t e = 0; e < m; ++e)
          if (!(std::isfinite(x0[e]) && std::isfinite(x1[e]) && std::isfinite(x2[e]))) {
            bad = static_cast<std::int64_t>(b + e);
            m = e;  // the block ends before the bad element
            break;
          }
      }
      vector_math::sincos(half, sh, ch, m);
      S* o = xyzw + 4 * b;
      // Exp = (cos(θ/2), sin(θ/2)/θ · x), quaternion_exp_coefficients' closed form.
      for (std::size_t e = 0; e < m; ++e) {
        const S k = sh[e] / t[e];
        o[4 * e] = k * x0[e];
        o[4 * e + 1] = k * x1[e];
        o[4 * e + 2] = k * x2[e];
        o[4 * e + 3] = ch[e];
      }
      // Tiny angles take the series in θ² and ignore the sincos (rare).
      for (std::size_t e = 0; rare > 0 && e < m; ++e) {
        if (t2[e] < tiny2) {
          S real, k;
          detail::quaternion_exp_coefficients(series::Angle<S>(t2[e], t[e], sh[e], ch[e]), real, k);
          o[4 * e] = k * x0[e];
          o[4 * e + 1] = k * x1[e];
          o[4 * e + 2] = k * x2[e];
          o[4 * e + 3] = real;
        }
      }
      if (bad >= 0) return bad;
    }
    return -1;
  });
}

namespace detail {
// The first step of quaternions_to_rotation_vectors over a block: w ≥ 0 (quaternion_log_steps'
// sign, after SciPy's canonical sign at w = 0 when kScipySignAtPi), ‖v‖² and ‖v‖. Returns the
// number of elements that take the series.
template <bool kScipySignAtPi, class S>
KINEMA_LOOP_BODY inline std::size_t quaternion_log_block_steps(const S* p, std::size_t m, S series2, S* w, S* x0, S* x1,
                                                               S* x2, S* n2, S* n) {
  KINEMA_FP_CONTRACT_OFF
  std::size_t series = 0;
  for (std::size_t e = 0; e < m; ++e) {
    const S qx = p[4 * e], qy = p[4 * e + 1], qz = p[4 * e + 2], qw = p[4 * e + 3];
    bool flip = qw < S(0);
    if constexpr (kScipySignAtPi) {  // & and | rather than && and ||: no branches in the loop
      const bool negative = (qx < S(0)) | ((qx == S(0)) & ((qy < S(0)) | ((qy == S(0)) & (qz < S(0)))));
      flip = flip | ((qw == S(0)) & negative);
    }
    const S sign = flip ? S(-1) : S(1);  // a product by ±1 is exact: the same as negating
    w[e] = sign * qw;
    x0[e] = sign * qx;
    x1[e] = sign * qy;
    x2[e] = sign * qz;
    n2[e] = (x0[e] * x0[e] + x1[e] * x1[e]) + x2[e] * x2[e];  // Eigen's squaredNorm order
    n[e] = std::sqrt(n2[e]);                                  // also for the series elements, whose atan2 is unused
    series += static_cast<std::size_t>(n2[e] < series2);
  }
  return series;
}

// quaternions_to_rotation_vectors in the block loops (every instruction set and scalar type).
template <class S>
void quaternions_to_rotation_vectors_blocks(const S* xyzw, S scale, S* v, std::size_t n, bool scipy_sign_at_pi) {
  vector_math::with_widest_target([&]() KINEMA_LOOP_BODY {
    KINEMA_FP_CONTRACT_OFF
    constexpr std::size_t B = vector_math::kBlock;
    const S series2 = detail::quaternion_log_series_limit<S>();  // quaternion_log_steps' threshold on ‖v‖²
    S w[B], x0[B], x1[B], x2[B], n2[B], norm[B], half[B];
    for (std::size_t b = 0; b < n; b += B) {
      const std::size_t m = std::min(B, n - b);
      const S* p = xyzw + 4 * b;
      const std::size_t series =
          scipy_sign_at_pi ? detail::quaternion_log_block_steps<true>(p, m, series2, w, x0, x1, x2, n2, norm)
                           : detail::quaternion_log_block_steps<false>(p, m, series2, w, x0, x1, x2, n2, norm);
      vector_math::atan2(norm, w, half, m);
      S* o = v + 3 * b;
      for (std::size_t e = 0; e < m; ++e) {
        const S f = S(2) * half[e] / norm[e];  // QuaternionLogSteps::half_angle_factor
        o[3 * e] = (f * x0[e]) * scale;
        o[3 * e + 1] = (f * x1[e]) * scale;
        o[3 * e + 2] = (f * x2[e]) * scale;
      }
      for (std::size_t e = 0; series > 0 && e < m; ++e) {  // the series elements (rare)
        if (n2[e] < series2) {
          detail::QuaternionLogSteps<S> steps{w[e], {x0[e], x1[e], x2[e]}, n2[e], S(0), true};
          const S f = steps.series_factor();
          for (int k = 0; k < 3; ++k) o[3 * e + k] = (f * steps.v(k)) * scale;
        }
      }
    }
  });
}
}  // namespace detail

// Log(q_i) · scale of the quaternions (unit, as SO3 stores them). With scipy_sign_at_pi, a
// quaternion with w = 0 exactly (θ = π, where ±v give the same rotation) is first made canonical
// as SciPy's as_rotvec does: the first non-zero of (x, y, z) positive. In double with glibc's
// vector math on a CPU whose widest instruction set is AVX2, the kernel of
// rotation/detail/quaternion_log_avx2.hpp runs (the same results); elsewhere the block loops.
template <class S>
void quaternions_to_rotation_vectors(const S* xyzw, S scale, S* v, std::size_t n, bool scipy_sign_at_pi = false) {
#ifdef KINEMA_HAVE_LIBMVEC
  if constexpr (std::is_same_v<S, double>) {
    if (vector_math::detail::isa() == vector_math::detail::Isa::avx2) {
      const S series2 = detail::quaternion_log_series_limit<S>();
      // An element below the threshold takes the block loops' series, alone.
      const auto series_element = [&](std::size_t i) {
        detail::quaternions_to_rotation_vectors_blocks(xyzw + 4 * i, scale, v + 3 * i, 1, scipy_sign_at_pi);
      };
      if (scipy_sign_at_pi)
        detail::quaternions_to_rotation_vectors_avx2<true>(xyzw, scale, v, n, series2, series_element);
      else
        detail::quaternions_to_rotation_vectors_avx2<false>(xyzw, scale, v, n, series2, series_element);
      return;
    }
  }
#endif
  detail::quaternions_to_rotation_vectors_blocks(xyzw, scale, v, n, scipy_sign_at_pi);
}

}  // namespace kinema
