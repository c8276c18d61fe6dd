// What the similarity groups Sim(2) and Sim(3) share. An element is (R, t, s): a rotation, a
// translation and a scale s > 0, its matrix [sR t; 0 1], and every operation that only uses that
// split is written here once:
//   (R, t, s)⁻¹ = (R⁻¹, −R⁻¹t/s, 1/s),   (R1, t1, s1)·(R2, t2, s2) = (R1 R2, t1 + s1 R1 t2, s1 s2),
//   X·p = s R p + t.
// The group adds its exp, log, algebra and Jacobians of Exp (groups/detail/similarity_kernels.hpp
// holds the coefficients they share).
//
// The group's traits give its Rotation (SO2 or SO3), a tangent (ρ, θ, σ) with σ = log s and a storage
// (t, rotation's storage, s) in that order (docs/conventions.md), checked at compile time below.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <string>

#include "kinema/core/errors.hpp"
#include "kinema/groups/lie_group_base.hpp"
#include "kinema/rotation/matrix.hpp"

namespace kinema {

template <class Derived>
class SimilarityBase : public LieGroupBase<Derived> {
  using LieBase = LieGroupBase<Derived>;
  using Traits = LieGroupTraits<Derived>;

 public:
  using Scalar = typename LieBase::Scalar;
  using Real = real_t<Scalar>;
  KINEMA_INHERIT_GROUP_API(LieBase);
  using Point = typename LieBase::Point;
  using Storage = typename LieBase::Storage;
  using ActJacobian = typename LieBase::ActJacobian;
  using PointJacobian = typename LieBase::PointJacobian;
  using StoragePlusJacobian = typename LieBase::StoragePlusJacobian;
  using StorageMinusJacobian = typename LieBase::StorageMinusJacobian;
  static constexpr int Dim = LieBase::Dim;
  static constexpr int DoF = LieBase::DoF;
  using Rotation = typename Traits::Rotation;
  static constexpr int RotationDoF = Rotation::DoF;
  using Translation = Eigen::Matrix<Scalar, Dim, 1>;
  using RotationMatrix = Eigen::Matrix<Scalar, Dim, Dim>;
  using HomogeneousMatrix = Eigen::Matrix<Scalar, Dim + 1, Dim + 1>;

  static_assert(Traits::tangent_layout.translation.offset == 0 && Traits::tangent_layout.translation.size == Dim &&
                    Traits::tangent_layout.rotation.offset == Dim &&
                    Traits::tangent_layout.rotation.size == RotationDoF &&
                    Traits::tangent_layout.scale.offset == Dim + RotationDoF && Traits::tangent_layout.scale.size == 1,
                "kinema: a SimilarityBase group's tangent is (ρ, θ, σ)");
  static_assert(LieBase::StorageSize == Dim + Rotation::StorageSize + 1 &&
                    Traits::storage_layout.unit_norm.offset == Dim + Rotation::storage_layout.unit_norm.offset &&
                    Traits::storage_layout.unit_norm.size == Rotation::storage_layout.unit_norm.size &&
                    Traits::storage_layout.positive.offset == Dim + Rotation::StorageSize &&
                    Traits::storage_layout.positive.size == 1,
                "kinema: a SimilarityBase group stores (t, rotation's storage, s)");

  SimilarityBase() : t_(Translation::Zero()), s_(1) {}
  // Checked: the scale must be finite and positive.
  SimilarityBase(const Rotation& R, const Translation& t, const Scalar& scale) : t_(t), R_(R), s_(scale) {
    if (!(value_of(scale) > Real(0)) || !std::isfinite(value_of(scale)))
      detail::fail(Traits::name, ": the scale must be finite and positive, got ", value_of(scale));
  }
  static Derived identity() { return Derived(); }

  // ---- construction ------------------------------------------------------------------------
  // Checked: finite, last row (0 … 0 1) within tol, and a top-left block s R with s > 0 and R a
  // rotation within tol (s = det^{1/Dim}; the block divided by it must be orthonormal).
  static Derived from_matrix(const HomogeneousMatrix& M,
                             const Real& tol = constants<Scalar>::orthonormality_tolerance) {
    const char* name = Traits::name;
    if (!all_finite(M)) detail::fail(name, "::from_matrix: matrix has a non-finite entry (NaN or Inf)");
    Eigen::Matrix<Scalar, 1, Dim + 1> last = Eigen::Matrix<Scalar, 1, Dim + 1>::Zero();
    last(Dim) = Scalar(1);
    if (value_of((M.row(Dim) - last).cwiseAbs().maxCoeff()) > tol)
      detail::fail(name, "::from_matrix: last row is (", M.row(Dim), "), expected (", last, ")");
    const RotationMatrix A = M.template topLeftCorner<Dim, Dim>();
    const Real det = value_of(A.determinant());
    if (!(det > Real(0)))
      detail::fail(name, "::from_matrix: the top-left block sR has determinant ", det,
                   ", it must be positive (a positive scale times a rotation)");
    const std::string err = rotation_matrix_error(RotationMatrix(A / scale_of_block(A)), tol);
    if (!err.empty()) detail::fail(name, "::from_matrix: top-left block divided by its scale: ", err);
    return from_matrix_unchecked(M);
  }
  // No check: the top-left block must be s R; s = det^{1/Dim}, R from the block divided by s.
  static Derived from_matrix_unchecked(const HomogeneousMatrix& M) {
    const RotationMatrix A = M.template topLeftCorner<Dim, Dim>();
    const Scalar s = scale_of_block(A);
    return from_parts_unchecked(Rotation::from_matrix_unchecked(A / s), M.template topRightCorner<Dim, 1>(), s);
  }
  // The similarity nearest to a matrix whose top-left block is near s R: s = ‖block‖_F/√Dim and R the
  // rotation nearest to block/s (SVD, det fixed to +1; rotation/matrix.hpp). Throws for a
  // non-finite matrix or a zero block; the last row is not read.
  static Derived from_matrix_projected(const HomogeneousMatrix& M) {
    using std::sqrt;
    const char* name = Traits::name;
    if (!all_finite(M)) detail::fail(name, "::from_matrix_projected: matrix has a non-finite entry (NaN or Inf)");
    const RotationMatrix A = M.template topLeftCorner<Dim, Dim>();
    const Scalar s = A.norm() / sqrt(Scalar(Dim));
    if (!(value_of(s) > Real(0))) detail::fail(name, "::from_matrix_projected: the top-left block is zero");
    return Derived(Rotation::from_matrix_unchecked(project_to_rotation(RotationMatrix(A / s))),
                   M.template topRightCorner<Dim, 1>(), s);
  }
  // Rotation uniform; translation ~ N(0, σ_t² I); log-scale uniform in [−1, 1].
  template <class Generator>
  static Derived random(Generator& gen, const Real& translation_stddev = Real(1)) {
    using std::exp;
    std::normal_distribution<Real> normal(Real(0), translation_stddev);
    std::uniform_real_distribution<Real> log_scale(Real(-1), Real(1));
    const Rotation R = Rotation::random(gen);
    Eigen::Matrix<Real, Dim, 1> t;
    for (int i = 0; i < Dim; ++i) t(i) = normal(gen);
    return from_parts_unchecked(R, t.template cast<Scalar>(), Scalar(exp(log_scale(gen))));
  }

  // ---- access ------------------------------------------------------------------------------
  const Rotation& rotation() const { return R_; }
  const Translation& translation() const { return t_; }
  const Scalar& scale() const { return s_; }
  RotationMatrix rotation_matrix() const { return R_.matrix(); }
  HomogeneousMatrix matrix() const {
    HomogeneousMatrix M = HomogeneousMatrix::Identity();
    M.template topLeftCorner<Dim, Dim>() = s_ * R_.matrix();
    M.template topRightCorner<Dim, 1>() = t_;
    return M;
  }

  // ---- group -------------------------------------------------------------------------------
  // The rotation's product keeps its unit norm (SO2/SO3 compose), and a product of positive
  // scales is positive.
  Derived inverse() const {
    const Rotation Ri = R_.inverse();
    const Scalar si = Scalar(1) / s_;
    return from_parts_unchecked(Ri, Translation(-si * Ri.act(t_)), si);
  }
  Derived compose(const Derived& o) const {
    return from_parts_unchecked(R_.compose(o.R_), Translation(t_ + s_ * R_.act(o.t_)), s_ * o.s_);
  }
  Point act(const Point& p) const { return s_ * R_.act(p) + t_; }
  // X·p = s R p + t with J_X = [sR  s J_R  sRp] (X·Exp(δ)·p ≈ X·(p + ρ + θ-part + σp), J_R the
  // rotation's own act Jacobian: R·[1]×p in the plane, −R·p× in space; Solà et al. 2018, App. C
  // and D) and J_p = sR.
  Point act(const Point& p, ActJacobian* J_X, PointJacobian* J_p = nullptr) const {
    if (!J_X && !J_p) return act(p);
    Eigen::Matrix<Scalar, Dim, RotationDoF> J_R;
    RotationMatrix R;
    const Point Rp = R_.act(p, J_X ? &J_R : nullptr, &R);
    if (J_X) {
      J_X->template leftCols<Dim>() = s_ * R;
      J_X->template middleCols<RotationDoF>(Dim) = s_ * J_R;
      J_X->template rightCols<1>() = s_ * Rp;
    }
    if (J_p) *J_p = s_ * R;
    return s_ * Rp + t_;
  }

  // ---- storage (t, rotation's storage, s) --------------------------------------------------
  Storage storage() const {
    Storage p;
    p << t_, R_.storage(), s_;
    return p;
  }
  static Derived from_storage_unchecked(const Storage& p) {
    return from_parts_unchecked(Rotation::from_storage_unchecked(p.template segment<Rotation::StorageSize>(Dim)),
                                p.template head<Dim>(), p(Dim + Rotation::StorageSize));
  }
  // d storage(X·Exp(δ))/dδ at δ = 0: t moves by sRρ, the rotation's storage as the rotation's own,
  // s by sσ.
  StoragePlusJacobian storage_plus_jacobian() const {
    StoragePlusJacobian J = StoragePlusJacobian::Zero();
    J.template block<Dim, Dim>(0, 0) = s_ * R_.matrix();
    J.template block<Rotation::StorageSize, RotationDoF>(Dim, Dim) = R_.storage_plus_jacobian();
    J(Dim + Rotation::StorageSize, Dim + RotationDoF) = s_;
    return J;
  }
  // Its left inverse, the derivative of Log(X⁻¹·Y) in the stored parameters of Y at Y = X:
  // Rᵀ/s for t, the rotation's own, 1/s for s.
  StorageMinusJacobian storage_minus_jacobian() const {
    StorageMinusJacobian J = StorageMinusJacobian::Zero();
    J.template block<Dim, Dim>(0, 0) = R_.matrix().transpose() / s_;
    J.template block<RotationDoF, Rotation::StorageSize>(Dim, Dim) = R_.storage_minus_jacobian();
    J(Dim + RotationDoF, Dim + Rotation::StorageSize) = Scalar(1) / s_;
    return J;
  }

 protected:
  // No check (the operations keep s > 0 and the rotation's unit norm).
  static Derived from_parts_unchecked(const Rotation& R, const Translation& t, const Scalar& s) {
    Derived X;
    X.R_ = R;
    X.t_ = t;
    X.s_ = s;
    return X;
  }
  // s of a block s R: det^{1/Dim} (in space cbrt keeps the sign, so a negative determinant stays
  // negative and the caller's check sees it).
  static Scalar scale_of_block(const RotationMatrix& A) {
    using std::cbrt;
    using std::sqrt;
    if constexpr (Dim == 2)
      return sqrt(A.determinant());
    else
      return cbrt(A.determinant());
  }

  Translation t_;
  Rotation R_;
  Scalar s_;
};

}  // namespace kinema
