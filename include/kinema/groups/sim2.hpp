// Sim(2): similarity transformations of the plane, p ↦ s R p + t, stored as (t, unit complex
// number, s). Matrix [sR t; 0 1].
//
// Tangent τ = (ρx, ρy, θ, σ), σ = log s (docs/conventions.md). Parameter vector (tx, ty, cos, sin, s).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "kinema/core/errors.hpp"
#include "kinema/core/series.hpp"
#include "kinema/groups/detail/similarity_kernels.hpp"
#include "kinema/groups/similarity_base.hpp"
#include "kinema/groups/so2.hpp"

namespace kinema {

template <class Scalar>
class Sim2;

template <class Scalar_>
struct LieGroupTraits<Sim2<Scalar_>> {
  using Scalar = Scalar_;
  static constexpr int DoF = 4;
  static constexpr int Dim = 2;
  static constexpr int MatrixDim = 3;
  using Storage = Eigen::Matrix<Scalar, 5, 1>;  // tx ty cos sin s
  using Rotation = SO2<Scalar>;
  template <class NewScalar>
  using Rebind = Sim2<NewScalar>;
  static constexpr const char* name = "Sim2";
  // Tangent (ρx, ρy, θ, σ), σ = log s; storage (t, unit complex number, positive scale).
  static constexpr TangentLayout tangent_layout{/*rotation*/ {2, 1}, /*translation*/ {0, 2}, /*translations*/ 1,
                                                /*scale*/ {3, 1}};
  static constexpr StorageLayout storage_layout{/*unit_norm*/ {2, 2}, /*positive*/ {4, 1}};
};

template <class Scalar_>
class Sim2 : public SimilarityBase<Sim2<Scalar_>> {
  using Base = SimilarityBase<Sim2<Scalar_>>;
  friend Base;

 public:
  using Scalar = Scalar_;
  using Real = real_t<Scalar>;
  KINEMA_INHERIT_GROUP_API(Base);
  using Tangent = typename Base::Tangent;
  using Jacobian = typename Base::Jacobian;
  using AdjointMatrix = typename Base::AdjointMatrix;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using typename Base::Rotation;
  using typename Base::Translation;

  using Base::Base;
  Sim2() = default;

  Scalar angle() const { return R_.angle(); }

  // ---- Lie algebra -------------------------------------------------------------------------
  // Exp(ρ, θ, σ) = (Exp(θ), W ρ, e^σ), W = p I + q J with p = a − θ²c, q = θb, the coefficients
  // Sim(3) uses (groups/detail/similarity_kernels.hpp): W = ∫₀¹ e^{σu} R(uθ) du.
  static Sim2 exp(const Tangent& tau) {
    const Scalar th = tau(2);
    const series::Angle<Scalar> ang(th * th);
    const auto k = detail::similarity_coefficients(tau(3), ang);
    const Scalar p = k.p(ang.theta_sq), q = th * k.b;
    const Vector2 t(p * tau(0) - q * tau(1), q * tau(0) + p * tau(1));
    return from_parts_unchecked(Rotation::from_angle(th), t, k.scale);
  }
  // Log = (W⁻¹ t, angle, log s), W⁻¹ = (p I − q J)/(p² + q²).
  Tangent log() const {
    using std::log;
    const Scalar th = R_.angle(), sigma = log(s_);
    const series::Angle<Scalar> ang(th * th);
    const auto k = detail::similarity_coefficients(sigma, ang);
    const Scalar p = k.p(ang.theta_sq), q = th * k.b, n = p * p + q * q;
    return Tangent((p * t_.x() + q * t_.y()) / n, (p * t_.y() - q * t_.x()) / n, th, sigma);
  }

  // hat(ρ, θ, σ) = [σ −θ ρx; θ σ ρy; 0 0 0].
  static Matrix3 hat(const Tangent& tau) {
    Matrix3 M;
    M << tau(3), -tau(2), tau(0), tau(2), tau(3), tau(1), Scalar(0), Scalar(0), Scalar(0);
    return M;
  }
  static Tangent vee(const Matrix3& M) {
    return Tangent(M(0, 2), M(1, 2), Scalar(0.5) * (M(1, 0) - M(0, 1)), Scalar(0.5) * (M(0, 0) + M(1, 1)));
  }
  // Ad_X = [sR  (t_y, −t_x)ᵀ  −t; 0 0 1 0; 0 0 0 1]: X hat(ρ, θ, σ) X⁻¹ = hat(sRρ − θJt − σt, θ, σ).
  AdjointMatrix Adjoint() const {
    AdjointMatrix A = AdjointMatrix::Identity();
    A.template topLeftCorner<2, 2>() = s_ * R_.matrix();
    A(0, 2) = t_.y();
    A(1, 2) = -t_.x();
    A(0, 3) = -t_.x();
    A(1, 3) = -t_.y();
    return A;
  }
  // ad_(ρ, θ, σ) = [σ −θ ρy −ρx; θ σ −ρx −ρy; 0 0 0 0; 0 0 0 0].
  static AdjointMatrix adjoint(const Tangent& tau) {
    AdjointMatrix A = AdjointMatrix::Zero();
    A(0, 0) = A(1, 1) = tau(3);
    A(0, 1) = -tau(2);
    A(1, 0) = tau(2);
    A(0, 2) = tau(1);
    A(1, 2) = -tau(0);
    A(0, 3) = -tau(0);
    A(1, 3) = -tau(1);
    return A;
  }

  // Jr(τ) = ∫₀¹ Ad_{Exp(−uτ)} du by quadrature (similarity_kernels.hpp); its inverse by blocks,
  // Jr = [W(−τ) Z; 0 I] with W(−τ) = p' I − q' J the W of (−θ, −σ).
  static Jacobian right_jacobian(const Tangent& tau) { return detail::right_jacobian_by_quadrature<Sim2>(tau); }
  static Jacobian right_jacobian_inverse(const Tangent& tau) {
    const Jacobian J = right_jacobian(tau);
    const Scalar th = tau(2);
    const series::Angle<Scalar> ang(th * th);
    const auto k = detail::similarity_coefficients(Scalar(-tau(3)), ang);
    const Scalar p = k.p(ang.theta_sq), q = -th * k.b, n = p * p + q * q;
    Matrix2 W_inv;
    W_inv << p / n, q / n, -q / n, p / n;
    return detail::block_triangular_inverse<Scalar, 4, 2>(J, W_inv, Matrix2::Identity());
  }

 private:
  using Base::from_parts_unchecked;
  using Base::R_;
  using Base::s_;
  using Base::t_;
};

using Sim2d = Sim2<double>;
using Sim2f = Sim2<float>;

}  // namespace kinema
