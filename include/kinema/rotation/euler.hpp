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
  EulerSequence(std::string_view seq) { parse(seq); }  // NOLINT: implicit from a string on purpose
  EulerSequence(const char* seq) : EulerSequence(std::string_view(seq)) {}  // NOLINT
  EulerSequence(const std::string& seq) : EulerSequence(std::string_view(seq)) {}  // NOLINT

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
    if (seq.size() != 3)
      detail::fail("unknown Euler sequence \"", seq, "\": expected 3 axes, e.g. \"ZYX\" or \"xyz\"");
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

// Unit quaternion of the rotation by `angle` about coordinate axis `axis` (0, 1, 2).
template <class S>
Eigen::Quaternion<S> elementary_quaternion(int axis, const S& angle) {
  using std::cos;
  using std::sin;
  const S h = angle / S(2);
  Eigen::Quaternion<S> q(cos(h), S(0), S(0), S(0));
  q.vec()(axis) = sin(h);
  return q;
}

// R from Euler angles (radians), composed from elementary rotations as defined above.
template <class S>
Eigen::Quaternion<S> euler_to_quaternion(const EulerSequence& seq, const Eigen::Matrix<S, 3, 1>& angles) {
  Eigen::Quaternion<S> q = elementary_quaternion(seq.axes()[0], angles(0));
  for (int i = 1; i < 3; ++i) {
    const Eigen::Quaternion<S> e = elementary_quaternion(seq.axes()[i], angles(i));
    q = seq.intrinsic() ? q * e : e * q;
  }
  return q;
}

// Euler angles of the rotation q (need not be normalised). Sets *gimbal_lock when the middle
// angle is within Constants::gimbal_lock_tolerance of its singular value.
template <class S>
Eigen::Matrix<S, 3, 1> quaternion_to_euler(const EulerSequence& seq, const Eigen::Quaternion<S>& q,
                                           bool* gimbal_lock = nullptr) {
  using std::atan2;
  using std::hypot;
  using Real = real_t<S>;
  const Real pi = pi_v<Real>;
  // An intrinsic sequence equals the reversed extrinsic one with the angles reversed:
  // R_a1(α) R_a2(β) R_a3(γ) is extrinsic (a3, a2, a1) with angles (γ, β, α).
  const bool intrinsic = seq.intrinsic();
  const int i = intrinsic ? seq.axes()[2] : seq.axes()[0];
  const int j = seq.axes()[1];
  const bool proper = seq.proper();
  const int k = proper ? 3 - i - j : (intrinsic ? seq.axes()[0] : seq.axes()[2]);
  // Levi-Civita sign of (i, j, k): +1 for cyclic order.
  const S sign = S(((j - i + 3) % 3 == 1) ? 1 : -1);

  // Extrinsic proper (i, j, i) with angles (a, b, c) gives, with σ = (a+c)/2, δ = (c−a)/2:
  //   w = cos(b/2) cos σ,  q_i = cos(b/2) sin σ,  q_j = sin(b/2) cos δ,  ε q_k = sin(b/2) sin δ.
  // Extrinsic Tait-Bryan (i, j, k) maps to the same form with β = ε b + π/2 in place of b and
  //   (w − ε q_j, q_i + q_k, w + ε q_j, q_k − q_i)   (common factor √2 dropped),
  // derived by expanding q_k(c) q_j(b) q_i(a) and using cos x ± sin x = √2 sin/cos(x ± π/4).
  const S qw = q.w(), qi = q.vec()(i), qj = q.vec()(j), qk = q.vec()(k);
  S a, b, c, d;
  if (proper) {
    a = qw;
    b = qi;
    c = qj;
    d = sign * qk;
  } else {
    a = qw - sign * qj;
    b = qi + qk;
    c = qw + sign * qj;
    d = qk - qi;
  }
  Eigen::Matrix<S, 3, 1> angles;
  S middle = S(2) * atan2(hypot(c, d), hypot(a, b));  // in [0, π]
  const S half_sum = atan2(b, a);
  const S half_diff = atan2(d, c);
  const Real tol = constants<S>::gimbal_lock_tolerance;
  const bool lock_zero = value_of(middle) <= tol;
  const bool lock_pi = value_of(middle) >= pi - tol;
  S first, third;
  if (!lock_zero && !lock_pi) {
    first = half_sum - half_diff;
    third = half_sum + half_diff;
  } else {
    // Only the sum (lock at 0) or the difference (lock at π) is determined; the caller's third
    // angle is set to 0. For intrinsic sequences the caller's third angle is `first` here.
    if (lock_zero) {
      first = intrinsic ? S(0) : S(2) * half_sum;
      third = intrinsic ? S(2) * half_sum : S(0);
    } else {
      first = intrinsic ? S(0) : S(-2) * half_diff;
      third = intrinsic ? S(2) * half_diff : S(0);
    }
  }
  if (!proper) middle = sign * (middle - S(pi / 2));  // b = ε (β − π/2)
  auto wrap = [pi](S x) {
    if (value_of(x) < -pi) return x + S(2 * pi);
    if (value_of(x) > pi) return x - S(2 * pi);
    return x;
  };
  first = wrap(first);
  third = wrap(third);
  if (intrinsic)
    angles << third, middle, first;
  else
    angles << first, middle, third;
  if (gimbal_lock) *gimbal_lock = lock_zero || lock_pi;
  return angles;
}

}  // namespace kinema
