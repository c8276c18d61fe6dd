// Exp and Log between rotation vectors and unit quaternions, as kernels on plain Eigen types: the
// one formula that SO(3) (groups/so3.hpp), the poses built on it and the batched conversions
// (rotation/rotvec_batch.hpp, which evaluates the trigonometry of a whole block at once) share.
// Internal: the public spellings are SO3::exp, SO3::log and rotation_vectors_to_quaternions /
// quaternions_to_rotation_vectors.
//
// Exp(θ) = (cos(θ/2), sin(θ/2) θ/‖θ‖) and Log(q) = 2 atan2(‖v‖, w) v/‖v‖ with the sign of q chosen
// so that w ≥ 0 (Solà et al. 2018, App. B: the quaternion form of Rodrigues' formula and its
// inverse). The atan2 form keeps full precision near π, where the matrix formula θ/(2 sin θ)(R − Rᵀ)
// divides 0 by 0. Below Constants::small_angle both use their series in θ² (no square root, so
// automatic differentiation stays exact at 0):
//   cos(θ/2) = 1 − θ²/8 + θ⁴/384,  sin(θ/2)/θ = 1/2 − θ²/48 + θ⁴/3840,
//   2 atan(n/w)/n = (2/w)(1 − x/3 + x²/5),  x = n²/w².
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <type_traits>

#include "kinema/core/scalar.hpp"
#include "kinema/core/series.hpp"

namespace kinema::detail {

// Exp(θ) = (real, k θ): real = cos(θ/2), k = sin(θ/2)/θ, or their series when θ is tiny.
template <class S>
inline void quaternion_exp_coefficients(const series::Angle<S>& a, S& real, S& k) {
  if (a.tiny) {
    const S& t2 = a.theta_sq;
    real = S(1) - t2 / S(8) + t2 * t2 / S(384);
    k = S(0.5) - t2 / S(48) + t2 * t2 / S(3840);
  } else {
    real = a.half_cos;
    k = a.half_sin / a.theta;
  }
}

// Exp(θ) from the angle data of θ (computed once by the caller and shared with the Jacobians).
template <class S>
inline Eigen::Quaternion<S> quaternion_exp(const Eigen::Matrix<S, 3, 1>& theta, const series::Angle<S>& a) {
  S real, k;
  quaternion_exp_coefficients(a, real, k);
  return Eigen::Quaternion<S>(real, k * theta.x(), k * theta.y(), k * theta.z());
}

// Log in steps: quaternion_log_steps chooses the sign of q (w ≥ 0) and the branch; below
// small_angle the series series_factor()·v applies, otherwise from_half_angle(atan2(n, w)) with
// n = ‖v‖. The batched conversions evaluate the atan2s of a block between the two steps.
template <class S>
struct QuaternionLogSteps {
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  S w;
  Vector3 v;
  S n2, n;  // ‖v‖², and ‖v‖ when !series
  bool series;
  S series_factor() const {
    const S x = n2 / (w * w);
    return S(2) / w * (S(1) - x / S(3) + x * x / S(5));
  }
  S half_angle_factor(const S& half) const { return S(2) * half / n; }
  Vector3 from_half_angle(const S& half) const { return half_angle_factor(half) * v; }
};

// The series threshold of Log on ‖v‖² (‖v‖ = sin(θ/2) ≈ θ/2 below small_angle), for the real type R.
template <class R>
inline R quaternion_log_series_limit() {
  const R small = constants<R>::small_angle;
  return R(0.25) * small * small;
}

template <class S>
inline QuaternionLogSteps<S> quaternion_log_steps(const Eigen::Quaternion<S>& q) {
  using std::sqrt;
  QuaternionLogSteps<S> p{q.w(), q.vec(), S(0), S(0), false};
  if (value_of(p.w) < real_t<S>(0)) {
    p.w = -p.w;
    p.v = -p.v;
  }
  p.n2 = p.v.squaredNorm();
  p.series = value_of(p.n2) < quaternion_log_series_limit<real_t<S>>();
  if (!p.series) p.n = sqrt(p.n2);
  return p;
}

// The log and its angle data: sin(θ/2) = ‖v‖/‖q‖ and cos(θ/2) = |w|/‖q‖ are read off the
// quaternion, so the coefficients of Jr⁻¹ (and of SE(3)'s V⁻¹) need no trigonometric call.
template <class S>
struct QuaternionLog {
  Eigen::Matrix<S, 3, 1> tau;
  series::Angle<S> angle;
};

template <bool kWithAngle, class S>
inline std::conditional_t<kWithAngle, QuaternionLog<S>, Eigen::Matrix<S, 3, 1>> quaternion_log_impl(
    const Eigen::Quaternion<S>& q) {
  using std::atan2;
  using std::sqrt;
  const QuaternionLogSteps<S> p = quaternion_log_steps(q);
  if (p.series) {
    const S factor = p.series_factor();
    if constexpr (kWithAngle)
      return {factor * p.v, series::Angle<S>(factor * factor * p.n2)};
    else
      return factor * p.v;
  }
  const S half = atan2(p.n, p.w);
  if constexpr (kWithAngle) {
    const S norm = sqrt(p.n2 + p.w * p.w);
    return {p.from_half_angle(half), series::Angle<S>(S(2) * half, p.n / norm, p.w / norm)};
  } else {
    return p.from_half_angle(half);
  }
}

// Log(q), the rotation vector with angle in [0, π].
template <class S>
inline Eigen::Matrix<S, 3, 1> quaternion_log(const Eigen::Quaternion<S>& q) {
  return quaternion_log_impl<false>(q);
}
// Log(q) and the angle data of the result (the same vector as quaternion_log, bit for bit).
template <class S>
inline QuaternionLog<S> quaternion_log_with_angle(const Eigen::Quaternion<S>& q) {
  return quaternion_log_impl<true>(q);
}

}  // namespace kinema::detail
