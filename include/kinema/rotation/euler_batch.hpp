// Euler-angle conversions over arrays: the formulas of rotation/euler.hpp, with the sines,
// cosines, atan2s and hypots of a block of elements evaluated together by core/vector_math.hpp
// (glibc's vector math library when KINEMA_USE_LIBMVEC is defined, else std:: per element, which
// gives exactly SO3::from_euler / SO3::to_euler). The Python package's from_euler and as_euler
// run these.
//
// Arrays are contiguous: angles n×3, quaternions n×4 in (x, y, z, w) order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "kinema/core/vector_math.hpp"
#include "kinema/rotation/euler.hpp"

namespace kinema {

namespace detail {
template <int A0, int A1, int A2, bool Intrinsic>
struct FixedAxes {
  static constexpr EulerAxisOrder order{A0, A1, A2, Intrinsic};
};
// code = 9 a0 + 3 a1 + a2 (+ 27 if intrinsic); only the 24 valid sequences instantiate f.
template <int C, class F>
bool visit_code(int code, const F& f) {
  constexpr int a0 = (C % 27) / 9, a1 = (C % 9) / 3, a2 = C % 3;
  if constexpr (a0 != a1 && a1 != a2) {
    if (code == C) {
      f(FixedAxes<a0, a1, a2, (C >= 27)>{});
      return true;
    }
  }
  return false;
}
template <class F, int... C>
void visit_codes(int code, const F& f, std::integer_sequence<int, C...>) {
  (visit_code<C>(code, f) || ...);
}
// Calls f(FixedAxes<a0, a1, a2, intrinsic>{}) for seq: the loops below are compiled once per
// sequence, with every axis index a constant (measured on 10⁶ "xyz" elements with libmvec:
// from_euler 15 ms against 19-22 ms with the axes at run time, as_euler 17-19 against 18-20).
template <class F>
void visit_axes(const EulerSequence& seq, const F& f) {
  const auto& a = seq.axes();
  visit_codes(9 * a[0] + 3 * a[1] + a[2] + (seq.intrinsic() ? 27 : 0), f, std::make_integer_sequence<int, 54>{});
}
}  // namespace detail

// Quaternions of the rotations with Euler angles angles[3i..3i+2] · scale (radians). Returns the
// index of the first element with a non-finite angle, or −1; the quaternions of elements before it
// are written, later ones are not.
template <class S>
std::int64_t euler_to_quaternions(const EulerSequence& seq, const S* angles, S scale, S* xyzw, std::size_t n) {
  constexpr std::size_t B = vector_math::kBlock;
  std::int64_t bad = -1;
  detail::visit_axes(seq, [&](auto fixed) {
    constexpr EulerAxisOrder order = decltype(fixed)::order;
    S half[3][B], c[3][B], s[3][B];
    for (std::size_t b = 0; b < n && bad < 0; b += B) {
      std::size_t m = std::min(B, n - b);
      const S* ab = angles + 3 * b;
      // A branch-free loop (vectorised): x · 0 is 0 for finite x and NaN for ±∞ and NaN, so one
      // sum flags a block with a bad element, which a scan then finds.
      S finite = S(0);
      for (std::size_t e = 0; e < m; ++e) {
        for (int k = 0; k < 3; ++k) {
          const S x = ab[3 * e + k] * scale;
          finite += x * S(0);
          half[k][e] = x / S(2);
        }
      }
      if (!(finite == S(0))) {
        for (std::size_t e = 0; e < m && bad < 0; ++e)
          for (int k = 0; k < 3; ++k)
            if (!std::isfinite(ab[3 * e + k] * scale)) {
              bad = static_cast<std::int64_t>(b + e);
              m = e;  // the block ends before the bad element
              break;
            }
      }
      for (int k = 0; k < 3; ++k) vector_math::sincos(half[k], s[k], c[k], m);
      for (std::size_t e = 0; e < m; ++e) {
        const S ce[3] = {c[0][e], c[1][e], c[2][e]}, se[3] = {s[0][e], s[1][e], s[2][e]};
        euler_to_quaternion_half_sincos(order, ce, se, xyzw + 4 * (b + e));
      }
    }
  });
  return bad;
}

// Euler angles · scale of the quaternions xyzw[4i..4i+3] (need not be normalised), as
// quaternion_to_euler. Returns the number of elements in gimbal lock and sets *first_lock to the
// first such index (−1 if none).
template <class S>
std::int64_t quaternions_to_euler(const EulerSequence& seq, const S* xyzw, S scale, S* angles, std::size_t n,
                                  std::int64_t* first_lock = nullptr) {
  std::int64_t locks = 0, first = -1;
  detail::visit_axes(seq, [&](auto fixed) {
    constexpr EulerAxes ax{decltype(fixed)::order};
    // The last loop is branch-free, hence vectorised (through with_widest_target, as
    // rotation/rotvec_batch.hpp), for the elements not in gimbal lock, which it counts; the
    // elements in gimbal lock (rare) are then redone one by one by euler_from_half_angles.
    vector_math::with_widest_target([&]() KINEMA_LOOP_BODY {
      KINEMA_FP_CONTRACT_OFF
      constexpr std::size_t B = vector_math::kBlock;
      S abcd[4][B], r[2][B], half[3][B];
      for (std::size_t b = 0; b < n; b += B) {
        const std::size_t m = std::min(B, n - b);
        for (std::size_t e = 0; e < m; ++e) {
          const S* p = xyzw + 4 * (b + e);
          const auto v = euler_abcd(ax, Eigen::Quaternion<S>(p[3], p[0], p[1], p[2]));
          for (int k = 0; k < 4; ++k) abcd[k][e] = v[k];
        }
        vector_math::hypot(abcd[2], abcd[3], r[0], m);     // hypot(c, d)
        vector_math::hypot(abcd[0], abcd[1], r[1], m);     // hypot(a, b)
        vector_math::atan2(r[0], r[1], half[0], m);        // middle / 2
        vector_math::atan2(abcd[1], abcd[0], half[1], m);  // (first + third) / 2
        vector_math::atan2(abcd[3], abcd[2], half[2], m);  // (third − first) / 2
        S* out = angles + 3 * b;
        std::size_t block_locks = 0;
        for (std::size_t e = 0; e < m; ++e) {
          const S middle = S(2) * half[0][e];
          block_locks += static_cast<std::size_t>(euler_middle_in_gimbal_lock(middle));
          euler_angles_in_order(ax, middle, half[1][e] - half[2][e], half[1][e] + half[2][e], scale, out + 3 * e);
        }
        for (std::size_t e = 0; block_locks > 0 && e < m; ++e) {
          bool lock = false;
          const Eigen::Matrix<S, 3, 1> a = euler_from_half_angles(ax, half[0][e], half[1][e], half[2][e], &lock);
          if (!lock) continue;
          for (int k = 0; k < 3; ++k) out[3 * e + k] = a(k) * scale;
          if (locks++ == 0) first = static_cast<std::int64_t>(b + e);
        }
      }
    });
  });
  if (first_lock) *first_lock = first;
  return locks;
}

}  // namespace kinema
