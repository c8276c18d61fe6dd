// Sim(3): similarity transformations of 3-space, p ↦ s R p + t with a rotation R, a translation t
// and a scale s > 0, stored as (t, unit quaternion, s). Matrix [sR t; 0 1].
//
// Tangent τ = (ρ, θ, σ): translation part, rotation vector, log-scale σ = log s (docs/conventions.md).
// Parameter vector (tx, ty, tz, qx, qy, qz, qw, s).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "kinema/core/errors.hpp"
#include "kinema/core/series.hpp"
#include "kinema/groups/detail/similarity_kernels.hpp"
#include "kinema/groups/detail/so3_kernels.hpp"
#include "kinema/groups/similarity_base.hpp"
#include "kinema/groups/so3.hpp"
#include "kinema/rotation/detail/quaternion_exp_log.hpp"
#include "kinema/rotation/skew.hpp"

namespace kinema {

template <class Scalar>
class Sim3;

template <class Scalar_>
struct LieGroupTraits<Sim3<Scalar_>> {
  using Scalar = Scalar_;
  static constexpr int DoF = 7;
  static constexpr int Dim = 3;
  static constexpr int MatrixDim = 4;
  using Storage = Eigen::Matrix<Scalar, 8, 1>;  // tx ty tz qx qy qz qw s
  using Rotation = SO3<Scalar>;
  template <class NewScalar>
  using Rebind = Sim3<NewScalar>;
  static constexpr const char* name = "Sim3";
  // Tangent (ρ, θ, σ), σ = log s; storage (t, unit quaternion, positive scale).
  static constexpr TangentLayout tangent_layout{/*rotation*/ {3, 3}, /*translation*/ {0, 3}, /*translations*/ 1,
                                                /*scale*/ {6, 1}};
  static constexpr StorageLayout storage_layout{/*unit_norm*/ {3, 4}, /*positive*/ {7, 1}};
};

template <class Scalar_>
class Sim3 : public SimilarityBase<Sim3<Scalar_>> {
  using Base = SimilarityBase<Sim3<Scalar_>>;
  friend Base;

 public:
  using Scalar = Scalar_;
  using Real = real_t<Scalar>;
  KINEMA_INHERIT_GROUP_API(Base);
  using Tangent = typename Base::Tangent;
  using Jacobian = typename Base::Jacobian;
  using AdjointMatrix = typename Base::AdjointMatrix;
  using Storage = typename Base::Storage;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  using typename Base::Rotation;
  using typename Base::Translation;

  using Base::Base;
  Sim3() = default;

  // (tx, ty, tz, qx, qy, qz, qw, s): quaternion norm checked like SO3::from_quaternion, s > 0.
  static Sim3 from_parameters(const Storage& p, const Real& tol = constants<Scalar>::quaternion_norm_tolerance) {
    if (!all_finite(p))
      detail::fail("Sim3::from_parameters: non-finite entry in ", p.transpose(), " (tx ty tz qx qy qz qw s)");
    return Sim3(Rotation::from_xyzw(p.template segment<4>(3), tol), p.template head<3>(), p(7));
  }
  Storage parameters() const { return this->storage(); }

  // ---- Lie algebra -------------------------------------------------------------------------
  // Exp(ρ, θ, σ) = (Exp(θ), W ρ, e^σ), W = a I + b θ× + c θ×² (groups/detail/similarity_kernels.hpp).
  static Sim3 exp(const Tangent& tau) {
    const Vector3 theta = tau.template segment<3>(3);
    const series::Angle<Scalar> ang(theta.squaredNorm());
    const detail::SimilarityCoefficients<Scalar> k = detail::similarity_coefficients(tau(6), ang);
    return from_parts_unchecked(Rotation::from_quaternion_unchecked(detail::quaternion_exp(theta, ang)),
                                detail::rodrigues_form_times(theta, k.a, k.b, k.c, Vector3(tau.template head<3>())),
                                k.scale);
  }
  // Log = (W⁻¹ t, Log R, log s), W⁻¹ = α I + β θ× + γ θ×² (similarity_kernels.hpp); the angle
  // data come from the quaternion's log, so no trigonometric function is evaluated beyond its atan2.
  Tangent log() const {
    using std::log;
    const auto r = detail::quaternion_log_with_angle(R_.quaternion());
    const Scalar sigma = log(s_);
    const auto k = detail::similarity_coefficients(sigma, r.angle);
    const auto inv = detail::similarity_inverse_coefficients(k, r.angle.theta_sq);
    Tangent tau;
    tau.template head<3>() = detail::rodrigues_form_times(r.tau, inv.alpha, inv.beta, inv.gamma, t_);
    tau.template segment<3>(3) = r.tau;
    tau(6) = sigma;
    return tau;
  }

  // hat(ρ, θ, σ) = [θ× + σI  ρ; 0 0]; vee reads ρ, the skew part and the trace / 3.
  static Matrix4 hat(const Tangent& tau) {
    Matrix4 M = Matrix4::Zero();
    M.template topLeftCorner<3, 3>() = kinema::hat(Vector3(tau.template segment<3>(3))) + tau(6) * Matrix3::Identity();
    M.template topRightCorner<3, 1>() = tau.template head<3>();
    return M;
  }
  static Tangent vee(const Matrix4& M) {
    Tangent tau;
    const Matrix3 A = M.template topLeftCorner<3, 3>();
    tau << M.template topRightCorner<3, 1>(), kinema::vee(A), A.trace() / Scalar(3);
    return tau;
  }
  // Ad_X = [sR  t×R  −t; 0  R  0; 0  0  1]: X hat(ρ, θ, σ) X⁻¹ = hat(sRρ + t×Rθ − σt, Rθ, σ).
  AdjointMatrix Adjoint() const {
    const Matrix3 R = R_.matrix();
    AdjointMatrix A = AdjointMatrix::Zero();
    A.template block<3, 3>(0, 0) = s_ * R;
    A.template block<3, 3>(0, 3) = kinema::hat(t_) * R;
    A.template block<3, 1>(0, 6) = -t_;
    A.template block<3, 3>(3, 3) = R;
    A(6, 6) = Scalar(1);
    return A;
  }
  // ad_τ = [θ× + σI  ρ×  −ρ; 0  θ×  0; 0  0  0]: [hat(a), hat(b)] = hat(ad_a b).
  static AdjointMatrix adjoint(const Tangent& tau) {
    const Vector3 rho = tau.template head<3>(), theta = tau.template segment<3>(3);
    AdjointMatrix A = AdjointMatrix::Zero();
    A.template block<3, 3>(0, 0) = kinema::hat(theta) + tau(6) * Matrix3::Identity();
    A.template block<3, 3>(0, 3) = kinema::hat(rho);
    A.template block<3, 1>(0, 6) = -rho;
    A.template block<3, 3>(3, 3) = kinema::hat(theta);
    return A;
  }

  // Jr(τ) = ∫₀¹ Ad_{Exp(−uτ)} du by quadrature (similarity_kernels.hpp, exact to rounding for
  // |σ + iθ| ≤ 8); its inverse by blocks, Jr = [W(−τ) Z; 0 D] with W(−τ) = ∫ e^{−σu} Exp(−uθ) du
  // (inverted in closed form) and D = diag(Jr of SO(3), 1).
  static Jacobian right_jacobian(const Tangent& tau) { return detail::right_jacobian_by_quadrature<Sim3>(tau); }
  static Jacobian right_jacobian_inverse(const Tangent& tau) {
    const Jacobian J = right_jacobian(tau);
    const Vector3 theta = tau.template segment<3>(3);
    const series::Angle<Scalar> ang(theta.squaredNorm());
    const auto inv =
        detail::similarity_inverse_coefficients(detail::similarity_coefficients(Scalar(-tau(6)), ang), ang.theta_sq);
    // W(−σ, −θ)⁻¹ = α I − β θ× + γ θ×²
    const Matrix3 Wx = kinema::hat(theta), W2 = theta * theta.transpose() - ang.theta_sq * Matrix3::Identity();
    const Matrix3 W_inv = inv.alpha * Matrix3::Identity() - inv.beta * Wx + inv.gamma * W2;
    Eigen::Matrix<Scalar, 4, 4> D_inv = Eigen::Matrix<Scalar, 4, 4>::Identity();
    D_inv.template topLeftCorner<3, 3>() = detail::so3_right_jacobian_inverse(theta, ang);
    return detail::block_triangular_inverse<Scalar, 7, 3>(J, W_inv, D_inv);
  }

 private:
  using Base::from_parts_unchecked;
  using Base::R_;
  using Base::s_;
  using Base::t_;
};

using Sim3d = Sim3<double>;
using Sim3f = Sim3<float>;

}  // namespace kinema
