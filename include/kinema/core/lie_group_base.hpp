// The CRTP base that carries everything the groups SO(2), SE(2), SO(3), SE(3) share.
//
// A group G derives from LieGroupBase<G> and provides, through LieGroupTraits<G>, its Scalar,
// its degrees of freedom DoF, the dimension Dim of the space it acts on and the size MatrixDim
// of its matrix representation. The group itself implements the few operations that depend on
// its storage (identity, exp, log, inverse, compose, act on one point, matrix, Adjoint, hat, vee,
// adjoint); the base derives the rest from them, so each formula exists once:
//   between(b)        = this⁻¹ · b
//   plus(τ)  = X ⊕ τ  = X · Exp(τ)                right ("local") perturbation, Solà et al. 2018 eq. 25
//   minus(Y) = X ⊖ Y  = Log(Y⁻¹ · X)              eq. 26
//   lplus(τ)          = Exp(τ) · X                left ("global") perturbation, eq. 27
//   lminus(Y)         = Log(X · Y⁻¹)              eq. 28
//   interpolate(b, t) = X · Exp(t · Log(X⁻¹ · b))
//   lie_bracket(a, b) = vee(hat(a) hat(b) − hat(b) hat(a))
//   generator(i)      = hat(e_i)
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "kinema/core/scalar.hpp"

namespace kinema {

template <class Group>
struct LieGroupTraits;

template <class Derived>
class LieGroupBase {
 public:
  using Traits = LieGroupTraits<Derived>;
  using Scalar = typename Traits::Scalar;
  static constexpr int DoF = Traits::DoF;              // dimension of the tangent space
  static constexpr int Dim = Traits::Dim;              // dimension of the space acted on
  static constexpr int MatrixDim = Traits::MatrixDim;  // size of the matrix representation
  using Tangent = Eigen::Matrix<Scalar, DoF, 1>;
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  using AdjointMatrix = Eigen::Matrix<Scalar, DoF, DoF>;
  using Jacobian = AdjointMatrix;
  using MatrixType = Eigen::Matrix<Scalar, MatrixDim, MatrixDim>;  // group and algebra matrices

  const Derived& derived() const { return static_cast<const Derived&>(*this); }
  Derived& derived() { return static_cast<Derived&>(*this); }

  // ---- group -------------------------------------------------------------------------------
  Derived operator*(const Derived& other) const { return derived().compose(other); }
  Derived& operator*=(const Derived& other) { return derived() = derived().compose(other); }

  // Acts on one point: X * p.
  template <class P>
  Point operator*(const Eigen::MatrixBase<P>& p) const {
    static_assert(P::RowsAtCompileTime == Dim && P::ColsAtCompileTime == 1,
                  "kinema: a group acts on a point of its dimension; use act() for many points");
    return derived().act(Point(p));
  }

  // Acts on every column of a Dim×N matrix of points.
  template <class P, std::enable_if_t<P::ColsAtCompileTime != 1, int> = 0>
  Eigen::Matrix<Scalar, Dim, P::ColsAtCompileTime> act(const Eigen::MatrixBase<P>& points) const {
    static_assert(P::RowsAtCompileTime == Dim || P::RowsAtCompileTime == Eigen::Dynamic,
                  "kinema: act() takes a matrix with one point per column");
    Eigen::Matrix<Scalar, Dim, P::ColsAtCompileTime> out;
    if constexpr (Traits::has_translation) {
      out.noalias() = derived().rotation_matrix() * points;
      out.colwise() += derived().translation();
    } else {
      out.noalias() = derived().rotation_matrix() * points;
    }
    return out;
  }

  // a.between(b) = a⁻¹ · b: b expressed in the frame of a (T_ij = T_i⁻¹ · T_j).
  Derived between(const Derived& other) const { return derived().inverse().compose(other); }

  // ---- manifold ----------------------------------------------------------------------------
  Derived plus(const Tangent& tau) const { return derived().compose(Derived::exp(tau)); }
  Tangent minus(const Derived& other) const { return other.inverse().compose(derived()).log(); }
  Derived lplus(const Tangent& tau) const { return Derived::exp(tau).compose(derived()); }
  Tangent lminus(const Derived& other) const { return derived().compose(other.inverse()).log(); }

  // Geodesic interpolation; t outside [0, 1] extrapolates.
  Derived interpolate(const Derived& other, const Scalar& t) const {
    return derived().compose(Derived::exp(t * between(other).log()));
  }

  // Same element within tol, measured as the norm of the tangent X ⊖ other (for rotations the
  // angle between them; q and −q are the same rotation).
  bool is_approx(const Derived& other,
                 const Scalar& tol = Scalar(constants<Scalar>::approx_tolerance)) const {
    return minus(other).norm() <= tol;
  }

  // ---- Lie algebra -------------------------------------------------------------------------
  static MatrixType generator(int i) { return Derived::hat(Tangent::Unit(i)); }

  static Tangent lie_bracket(const Tangent& a, const Tangent& b) {
    const MatrixType A = Derived::hat(a), B = Derived::hat(b);
    return Derived::vee(A * B - B * A);
  }

  template <class NewScalar>
  typename Traits::template Rebind<NewScalar> cast() const {
    return Traits::template Rebind<NewScalar>::from_storage_unchecked(
        derived().storage().template cast<NewScalar>());
  }
};

// Free-function spellings: between(a, b) = a⁻¹ · b.
template <class G>
G between(const LieGroupBase<G>& a, const LieGroupBase<G>& b) {
  return a.between(b.derived());
}

}  // namespace kinema
