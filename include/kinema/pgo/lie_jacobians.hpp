// Inverse right Jacobians of SO(3), SE(3) and SE(2), needed by the analytic pose-graph residuals
// r = Log(Z⁻¹ · T_i⁻¹ · T_j), whose Jacobians are Jr⁻¹(r) (w.r.t. T_j) and −Jr⁻¹(r)·Ad(T_j⁻¹T_i)
// (w.r.t. T_i), for right perturbations T ⊕ δ = T·Exp(δ) (Solà et al. 2018, eqs. 143-146, 179-180).
//
// NOTE: these are written here because the core's Jacobians (right_jacobian_inverse on each
// group) had not landed when the pose-graph code was written. They are tested against automatic
// differentiation of Log in tests/cpp/test_ceres_residuals.cpp; once the core provides them, the
// residuals should call the core and this file should go.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "kinema/core/series.hpp"
#include "kinema/rotation/skew.hpp"

namespace kinema::pgo {

// SO(3): Jr⁻¹(θ) = I + ½ θ× + D θ×²,  D = 1/θ² − (1 + cos θ)/(2 θ sin θ)   (Solà et al. eq. 146)
//                                        = (1 − (θ/2) cot(θ/2))/θ²  (series::cot_defect).
inline Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& theta) {
  const series::Angle<double> a(theta.squaredNorm());
  const Eigen::Matrix3d W = hat(theta);
  return Eigen::Matrix3d::Identity() + 0.5 * W + series::cot_defect(a) * W * W;
}

// SO(3): Jr(θ) = I − B θ× + C θ×²,  B = (1 − cos θ)/θ², C = (θ − sin θ)/θ³   (Solà et al. eq. 143).
inline Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& theta) {
  const series::Angle<double> a(theta.squaredNorm());
  const Eigen::Matrix3d W = hat(theta);
  return Eigen::Matrix3d::Identity() - series::versine_coeff(a) * W + series::sine_defect(a) * W * W;
}

namespace detail {
// The three coefficients of the SE(3) Q block (Barfoot 2017, eq. 7.86; Solà et al. eq. 180):
//   a = (φ − sin φ)/φ³
//   b = (φ² + 2 cos φ − 2)/(2φ⁴) = (φ² − 4 sin²(φ/2))/(2φ⁴)
//   c = (2φ − 3 sin φ + φ cos φ)/(2φ⁵)
// Each multiplies a product with as many factors of φ as its denominator has minus one (a: φ¹,
// b: φ², c: φ³), so the closed forms' cancellation error (ε/φ², ε/φ², ε/φ⁴ relative) costs at
// most ~ε|ρ|/φ absolute in Q; below φ = 0.05 the Taylor series (first omitted term < 1e-19) take
// over. The series are those of sin and cos, collected:
//   a = 1/6 − φ²/120 + φ⁴/5040 − φ⁶/362880
//   b = 1/24 − φ²/720 + φ⁴/40320 − φ⁶/3628800
//   c = 1/120 − φ²/2520 + φ⁴/120960 − φ⁶/9979200
struct QCoefficients {
  double a, b, c;
};
inline constexpr double kQSeriesAngle = 0.05;
inline QCoefficients q_coefficients(double phi_sq, bool force_series = false, bool force_closed = false) {
  QCoefficients k{};
  if ((phi_sq < kQSeriesAngle * kQSeriesAngle || force_series) && !force_closed) {
    const double x = phi_sq;
    k.a = 1.0 / 6 + x * (-1.0 / 120 + x * (1.0 / 5040 - x / 362880));
    k.b = 1.0 / 24 + x * (-1.0 / 720 + x * (1.0 / 40320 - x / 3628800));
    k.c = 1.0 / 120 + x * (-1.0 / 2520 + x * (1.0 / 120960 - x / 9979200));
  } else {
    const double phi = std::sqrt(phi_sq), s = std::sin(phi), c = std::cos(phi);
    const double sh = std::sin(0.5 * phi);
    k.a = (phi - s) / (phi * phi_sq);
    k.b = (phi_sq - 4 * sh * sh) / (2 * phi_sq * phi_sq);
    k.c = (2 * phi - 3 * s + phi * c) / (2 * phi * phi_sq * phi_sq);
  }
  return k;
}
}  // namespace detail

// The Q block of the SE(3) left Jacobian, Jl(ρ, θ) = [Jl(θ) Q(ρ, θ); 0 Jl(θ)] (translation first):
//   Q = ½ ρ× + a (θ×ρ× + ρ×θ× + θ×ρ×θ×) + b (θ×²ρ× + ρ×θ×² − 3 θ×ρ×θ×)
//         + c (θ×ρ×θ×² + θ×²ρ×θ×)                          (Barfoot 2017, eq. 7.86)
inline Eigen::Matrix3d se3_left_jacobian_q(const Eigen::Vector3d& rho, const Eigen::Vector3d& theta) {
  const detail::QCoefficients k = detail::q_coefficients(theta.squaredNorm());
  const Eigen::Matrix3d P = hat(rho), W = hat(theta);
  const Eigen::Matrix3d WP = W * P, PW = P * W, WPW = WP * W;
  return 0.5 * P + k.a * (WP + PW + WPW) + k.b * (W * WP + PW * W - 3.0 * WPW) +
         k.c * (WPW * W + W * WPW);
}

// SE(3), τ = (ρ, θ): Jr(τ) = Jl(−τ) = [Jr(θ) Q(−ρ, −θ); 0 Jr(θ)]   (Solà et al. eqs. 179-180), so
//   Jr⁻¹(τ) = [Jr⁻¹(θ)  −Jr⁻¹(θ) Q(−ρ, −θ) Jr⁻¹(θ);  0  Jr⁻¹(θ)].
inline Eigen::Matrix<double, 6, 6> se3_right_jacobian_inverse(const Eigen::Matrix<double, 6, 1>& tau) {
  const Eigen::Vector3d rho = tau.head<3>(), theta = tau.tail<3>();
  const Eigen::Matrix3d Ji = so3_right_jacobian_inverse(theta);
  const Eigen::Matrix3d Q = se3_left_jacobian_q(-rho, -theta);
  Eigen::Matrix<double, 6, 6> J;
  J.topLeftCorner<3, 3>() = Ji;
  J.topRightCorner<3, 3>() = -Ji * Q * Ji;
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = Ji;
  return J;
}

// SE(2), τ = (ρx, ρy, θ): Jr(τ) = [A  θB  j1; −θB  A  j2; 0 0 1] with A = sin θ/θ,
// B = (1 − cos θ)/θ², C = (θ − sin θ)/θ³ and
//   j1 = (θρx − ρy + ρy cos θ − ρx sin θ)/θ² = θC ρx − B ρy,
//   j2 = (ρx + θρy − ρx cos θ − ρy sin θ)/θ² = B ρx + θC ρy          (Solà et al. eq. 163).
// Its 2×2 block M is a scaled rotation, so M⁻¹ = Mᵀ/det M and Jr⁻¹ = [M⁻¹  −M⁻¹ j; 0 1].
inline Eigen::Matrix3d se2_right_jacobian_inverse(const Eigen::Vector3d& tau) {
  const double th = tau(2);
  const series::Angle<double> a(th * th);
  const double A = series::sinc(a), B = series::versine_coeff(a), C = series::sine_defect(a);
  const double m01 = th * B;
  const double j1 = th * C * tau(0) - B * tau(1), j2 = B * tau(0) + th * C * tau(1);
  const double det = A * A + m01 * m01;
  Eigen::Matrix2d Minv;
  Minv << A, -m01, m01, A;
  Minv /= det;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() = Minv;
  J.topRightCorner<2, 1>() = -Minv * Eigen::Vector2d(j1, j2);
  return J;
}

}  // namespace kinema::pgo
