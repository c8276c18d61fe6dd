// Euler angles for all 12 sequences, with SciPy's notation and ranges.
//
// A sequence is three axis letters. Upper case ("ZYX") is intrinsic: rotations about the axes of
// the rotating frame, R = R_a1(α) R_a2(β) R_a3(γ). Lower case ("zyx") is extrinsic: rotations
// about the fixed axes, applied first to last, R = R_a3(γ) R_a2(β) R_a1(α). Consecutive axes
// differ; "XYX"-type sequences are proper Euler angles, "XYZ"-type are Tait-Bryan angles.
//
// Decomposition returns the first and third angle in [−π, π], the second in [−π/2, π/2]
// (Tait-Bryan) or [0, π] (proper Euler). Within gimbal_lock_tolerance of the singular middle
// angle the decomposition is not unique: the third angle is set to 0 and the lock is reported.
//
// The decomposition works on the quaternion, after Bernardes & Viollet 2022, "Quaternion to Euler
// angles conversion: A direct, general and computationally efficient method", PLoS ONE 17(11):
// every angle comes from an atan2 of two well-scaled numbers, so it keeps full precision near the
// singular configurations where the matrix formulas (asin of an entry) lose half the digits.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>

#include "kinema/core/errors.hpp"
#include "kinema/core/scalar.hpp"

namespace kinema {

class EulerSequence {
 public:
  // Parses "XYZ", "zyx", "ZXZ", ...; throws std::invalid_argument naming the string otherwise.
  // Implicit on purpose, so that every function taking a sequence accepts the string itself:
  // to_euler("ZYX"), from_euler("xyz", ...).
  EulerSequence(std::string_view seq) { parse(seq); }
  EulerSequence(const char* seq) : EulerSequence(std::string_view(seq)) {}
  EulerSequence(const std::string& seq) : EulerSequence(std::string_view(seq)) {}

  bool intrinsic() const { return intrinsic_; }
  bool extrinsic() const { return !intrinsic_; }
  // Axis indices (0 = x, 1 = y, 2 = z) in the order written.
  const std::array<int, 3>& axes() const { return axes_; }
  // Proper Euler (first axis = last axis) rather than Tait-Bryan.
  bool proper() const { return axes_[0] == axes_[2]; }
  std::string str() const {
    std::string s(3, ' ');
    for (int i = 0; i < 3; ++i) s[i] = static_cast<char>((intrinsic_ ? 'X' : 'x') + axes_[i]);
    return s;
  }

 private:
  void parse(std::string_view seq) {
    if (seq.size() != 3) detail::fail("unknown Euler sequence \"", seq, "\": expected 3 axes, e.g. \"ZYX\" or \"xyz\"");
    int upper = 0;
    for (int i = 0; i < 3; ++i) {
      const char c = seq[i];
      if (c >= 'X' && c <= 'Z') {
        axes_[i] = c - 'X';
        ++upper;
      } else if (c >= 'x' && c <= 'z') {
        axes_[i] = c - 'x';
      } else {
        detail::fail("unknown Euler sequence \"", seq,
                     "\": axes must be from {x, y, z} (extrinsic) or {X, Y, Z} (intrinsic)");
      }
    }
    if (upper != 0 && upper != 3)
      detail::fail("unknown Euler sequence \"", seq,
                   "\": mixes intrinsic (upper case) and extrinsic (lower case) axes");
    if (axes_[0] == axes_[1] || axes_[1] == axes_[2])
      detail::fail("unknown Euler sequence \"", seq, "\": consecutive axes must differ");
    intrinsic_ = upper == 3;
  }
  std::array<int, 3> axes_{};
  bool intrinsic_ = false;
};

// The axes of a sequence as plain values: rotation/euler_batch.hpp passes compile-time constants
// (one instantiation per sequence), so that the formulas below compile without runtime indices.
struct EulerAxisOrder {
  int a0, a1, a2;
  bool intrinsic;
  constexpr EulerAxisOrder(int x, int y, int z, bool in) : a0(x), a1(y), a2(z), intrinsic(in) {}
  // Implicit on purpose: the kernels below take an EulerAxisOrder, built from compile-time
  // constants by the batched code and from a parsed EulerSequence by the scalar code.
  EulerAxisOrder(const EulerSequence& seq)
      : a0(seq.axes()[0]), a1(seq.axes()[1]), a2(seq.axes()[2]), intrinsic(seq.intrinsic()) {}
  constexpr bool proper() const { return a0 == a2; }
};

namespace detail {
// q ← q ⊗ e (right = true) or e ⊗ q, for the elementary quaternion e = (c, s·e_k):
//   q ⊗ e = (c w − s v_k,  c v + s w e_k + s v × e_k),  e ⊗ q: the same with − s v × e_k,
// where v × e_k has components (k+1: v_{k+2}, k+2: −v_{k+1}, k: 0), indices mod 3.
template <class S>
KINEMA_ALWAYS_INLINE void multiply_elementary(S& w, S (&v)[3], int k, const S& c, const S& s, bool right) {
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  const S ss = right ? s : S(-s);
  const S w_new = c * w - s * v[k];
  const S vk = c * v[k] + s * w;
  const S vk1 = c * v[k1] + ss * v[k2];
  const S vk2 = c * v[k2] - ss * v[k1];
  w = w_new;
  v[k] = vk;
  v[k1] = vk1;
  v[k2] = vk2;
}
}  // namespace detail

// R from Euler angles given the cosines c[i] and sines s[i] of the half angles (angle i / 2):
// the product of the three elementary quaternions (cos h, sin h · e_axis), composed as defined
// above. rotation/euler_batch.hpp calls it with sines and cosines computed over whole batches.
// (Writes x, y, z, w to xyzw one scalar at a time: batch loops store straight to their output.)
template <class S>
KINEMA_ALWAYS_INLINE void euler_to_quaternion_half_sincos(const EulerAxisOrder& seq, const S (&c)[3], const S (&s)[3],
                                                          S* xyzw) {
  S w = c[0], v[3] = {S(0), S(0), S(0)};
  v[seq.a0] = s[0];
  detail::multiply_elementary(w, v, seq.a1, c[1], s[1], seq.intrinsic);
  detail::multiply_elementary(w, v, seq.a2, c[2], s[2], seq.intrinsic);
  xyzw[0] = v[0];
  xyzw[1] = v[1];
  xyzw[2] = v[2];
  xyzw[3] = w;
}

// R from Euler angles (radians), composed from elementary rotations as defined above.
template <class S>
Eigen::Quaternion<S> euler_to_quaternion(const EulerSequence& seq, const Eigen::Matrix<S, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  S c[3], s[3];
  for (int i = 0; i < 3; ++i) {
    const S h = angles(i) / S(2);
    c[i] = cos(h);
    s[i] = sin(h);
  }
  Eigen::Quaternion<S> q;
  euler_to_quaternion_half_sincos(EulerAxisOrder(seq), c, s, q.coeffs().data());
  return q;
}

// quaternion_to_euler in its three steps (rotation/euler_batch.hpp runs the middle one, the
// transcendental functions, over whole batches):
//  1. euler_abcd: four linear combinations (a, b, c, d) of the quaternion's coefficients;
//  2. middle_half = atan2(hypot(c, d), hypot(a, b)), half_sum = atan2(b, a), half_diff = atan2(d, c);
//  3. euler_from_half_angles: the angles, with the gimbal-lock cases and the ranges.
//
// Extrinsic proper (i, j, i) with angles (a, b, c) gives, with σ = (a+c)/2, δ = (c−a)/2:
//   w = cos(b/2) cos σ,  q_i = cos(b/2) sin σ,  q_j = sin(b/2) cos δ,  ε q_k = sin(b/2) sin δ.
// Extrinsic Tait-Bryan (i, j, k) maps to the same form with β = ε b + π/2 in place of b and
//   (w − ε q_j, q_i + q_k, w + ε q_j, q_k − q_i)   (common factor √2 dropped),
// derived by expanding q_k(c) q_j(b) q_i(a) and using cos x ± sin x = √2 sin/cos(x ± π/4)
// (after Bernardes & Viollet 2022). An intrinsic sequence equals the reversed extrinsic one with
// the angles reversed: R_a1(α) R_a2(β) R_a3(γ) is extrinsic (a3, a2, a1) with angles (γ, β, α).
struct EulerAxes {
  int i, j, k;
  bool proper, intrinsic;
  int sign;  // Levi-Civita sign of (i, j, k): +1 for cyclic order
  constexpr explicit EulerAxes(const EulerAxisOrder& seq)
      : i(seq.intrinsic ? seq.a2 : seq.a0),
        j(seq.a1),
        k(seq.proper() ? 3 - i - j : (seq.intrinsic ? seq.a0 : seq.a2)),
        proper(seq.proper()),
        intrinsic(seq.intrinsic),
        sign(((j - i + 3) % 3 == 1) ? 1 : -1) {}
};

template <class S>
KINEMA_ALWAYS_INLINE std::array<S, 4> euler_abcd(const EulerAxes& ax, const Eigen::Quaternion<S>& q) {
  const S qw = q.w(), qi = q.vec()(ax.i), qj = q.vec()(ax.j), qk = q.vec()(ax.k);
  const S sign = S(ax.sign);
  if (ax.proper) return {qw, qi, qj, sign * qk};
  return {qw - sign * qj, qi + qk, qw + sign * qj, qk - qi};
}

// Whether the middle angle (in [0, π], before the Tait-Bryan shift) is within
// Constants::gimbal_lock_tolerance of a singular value, 0 or π.
template <class S>
KINEMA_ALWAYS_INLINE bool euler_middle_in_gimbal_lock(const S& middle) {
  const real_t<S> tol = constants<S>::gimbal_lock_tolerance;
  const bool at_zero = value_of(middle) <= tol, at_pi = value_of(middle) >= pi_v<real_t<S>> - tol;
  return at_zero | at_pi;  // not ||: no branch in a loop over elements
}

// The last step of euler_from_half_angles: the middle angle moved to the sequence's range, the
// first and third wrapped into [−π, π], written in the sequence's order to angles[0..2] (each
// times scale). The wrap has no branch, so that a loop over elements vectorises
// (rotation/euler_batch.hpp; a branch there is taken at random on random rotations): x − k·2π
// with k ∈ {−1, 0, 1} is x + 2π, x − 2π or x − (+0) = x (a zero keeps its sign), exactly.
template <class S>
KINEMA_ALWAYS_INLINE void euler_angles_in_order(const EulerAxes& ax, S middle, S first, S third, const S& scale,
                                                S* angles) {
  using Real = real_t<S>;
  const Real pi = pi_v<Real>;
  if (!ax.proper) middle = S(ax.sign) * (middle - S(pi / 2));  // b = ε (β − π/2)
  const auto wrap = [pi](const S& x) {
    const Real turns = Real(value_of(x) > pi) - Real(value_of(x) < -pi);
    return S(x - S(turns * Real(2 * pi)));
  };
  first = wrap(first);
  third = wrap(third);
  angles[0] = (ax.intrinsic ? third : first) * scale;
  angles[1] = middle * scale;
  angles[2] = (ax.intrinsic ? first : third) * scale;
}

// Sets *gimbal_lock when the middle angle is within Constants::gimbal_lock_tolerance of its
// singular value.
template <class S>
KINEMA_ALWAYS_INLINE Eigen::Matrix<S, 3, 1> euler_from_half_angles(const EulerAxes& ax, const S& middle_half,
                                                                   const S& half_sum, const S& half_diff,
                                                                   bool* gimbal_lock = nullptr) {
  const S middle = S(2) * middle_half;  // in [0, π]
  const bool lock = euler_middle_in_gimbal_lock(middle);
  S first = half_sum - half_diff, third = half_sum + half_diff;
  if (lock) {
    // Only the sum (lock at 0) or the difference (lock at π) is determined; the caller's third
    // angle is set to 0. For intrinsic sequences the caller's third angle is `first` here.
    if (value_of(middle) <= constants<S>::gimbal_lock_tolerance) {
      first = ax.intrinsic ? S(0) : S(2) * half_sum;
      third = ax.intrinsic ? S(2) * half_sum : S(0);
    } else {
      first = ax.intrinsic ? S(0) : S(-2) * half_diff;
      third = ax.intrinsic ? S(2) * half_diff : S(0);
    }
  }
  Eigen::Matrix<S, 3, 1> angles;
  euler_angles_in_order(ax, middle, first, third, S(1), angles.data());
  if (gimbal_lock) *gimbal_lock = lock;
  return angles;
}

// Euler angles of the rotation q (need not be normalised). Sets *gimbal_lock when the middle
// angle is within Constants::gimbal_lock_tolerance of its singular value.
template <class S>
Eigen::Matrix<S, 3, 1> quaternion_to_euler(const EulerSequence& seq, const Eigen::Quaternion<S>& q,
                                           bool* gimbal_lock = nullptr) {
  using std::atan2;
  using std::hypot;
  const EulerAxes ax{EulerAxisOrder(seq)};
  const auto [a, b, c, d] = euler_abcd(ax, q);
  return euler_from_half_angles(ax, S(atan2(hypot(c, d), hypot(a, b))), S(atan2(b, a)), S(atan2(d, c)), gimbal_lock);
}

}  // namespace kinema
