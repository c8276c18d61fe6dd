// SO(3): rotations of 3-space, stored as a unit Hamilton quaternion (Eigen memory order x,y,z,w).
//
// Conventions (docs/conventions.md): active rotations, p_A = R_AB * p_B, right perturbation
// R ⊕ θ = R·Exp(θ), tangent θ = angle · unit axis with angle in [0, π] from log.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

#include "kinema/core/errors.hpp"
#include "kinema/core/scalar.hpp"
#include "kinema/core/series.hpp"
#include "kinema/core/unit_norm.hpp"
#include "kinema/groups/detail/so3_kernels.hpp"
#include "kinema/groups/lie_group_base.hpp"
#include "kinema/rotation/davenport.hpp"
#include "kinema/rotation/detail/quaternion_exp_log.hpp"
#include "kinema/rotation/euler.hpp"
#include "kinema/rotation/euler_rates.hpp"
#include "kinema/rotation/matrix.hpp"
#include "kinema/rotation/quaternion.hpp"
#include "kinema/rotation/skew.hpp"

namespace kinema {

template <class Scalar>
class SO3;

template <class Scalar_>
struct LieGroupTraits<SO3<Scalar_>> {
  using Scalar = Scalar_;
  static constexpr int DoF = 3;
  static constexpr int Dim = 3;
  static constexpr int MatrixDim = 3;
  using Storage = Eigen::Matrix<Scalar, 4, 1>;  // quaternion coefficients x, y, z, w
  template <class NewScalar>
  using Rebind = SO3<NewScalar>;
  static constexpr const char* name = "SO3";
  // Tangent θ (the rotation vector); storage a unit quaternion.
  static constexpr TangentLayout tangent_layout{/*rotation*/ {0, 3}, /*translation*/ {}, /*translations*/ 0,
                                                /*scale*/ {}};
  static constexpr StorageLayout storage_layout{/*unit_norm*/ {0, 4}, /*positive*/ {}};
  // Kept for code written before tangent_layout (generic code reads tangent_layout.translations).
  static constexpr bool has_translation = false;
};

// Axis and angle of a rotation; angle in [0, π], axis a unit vector (x-axis for the identity).
template <class Scalar>
struct AxisAngle {
  Eigen::Matrix<Scalar, 3, 1> axis;
  Scalar angle;
};

template <class Scalar_>
class SO3 : public LieGroupBase<SO3<Scalar_>> {
  using Base = LieGroupBase<SO3<Scalar_>>;

 public:
  using Scalar = Scalar_;
  using Real = real_t<Scalar>;
  KINEMA_INHERIT_GROUP_API(Base);
  using Tangent = typename Base::Tangent;
  using Point = typename Base::Point;
  using Jacobian = typename Base::Jacobian;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using QuaternionType = Eigen::Quaternion<Scalar>;
  using Storage = typename Base::Storage;
  using StoragePlusJacobian = typename Base::StoragePlusJacobian;
  using StorageMinusJacobian = typename Base::StorageMinusJacobian;

  // The identity.
  SO3() : q_(Scalar(1), Scalar(0), Scalar(0), Scalar(0)) {}
  static SO3 identity() { return SO3(); }

  // ---- construction from every representation ---------------------------------------------
  // Checked: throws std::invalid_argument for a non-finite entry or |‖q‖ − 1| > tol; the accepted
  // quaternion is then normalised, so that the element is a unit quaternion to rounding.
  static SO3 from_quaternion(const QuaternionType& q, const Real& tol = constants<Scalar>::quaternion_norm_tolerance) {
    if (!all_finite(q.coeffs()))
      detail::fail("from_quaternion: quaternion has a non-finite entry: ", q.coeffs().transpose(), " (x y z w)");
    const Real n = value_of(q.coeffs().norm());
    using std::abs;
    if (abs(n - Real(1)) > tol)
      detail::fail("from_quaternion: quaternion norm is ", n, ", off from 1 by ", abs(n - Real(1)), " (tolerance ", tol,
                   "); use from_quaternion_normalized to normalise");
    return SO3(QuaternionType(q.coeffs() / q.coeffs().norm()));
  }
  // Normalises; throws for a non-finite or (near-)zero quaternion.
  static SO3 from_quaternion_normalized(const QuaternionType& q) {
    if (!all_finite(q.coeffs()))
      detail::fail("from_quaternion_normalized: quaternion has a non-finite entry: ", q.coeffs().transpose(),
                   " (x y z w)");
    // Scale by the largest |coefficient| first, so that neither huge (1e200) nor tiny (1e-300)
    // quaternions overflow or underflow in the norm.
    const Scalar m = q.coeffs().cwiseAbs().maxCoeff();
    if (!(value_of(m) > Real(0)))
      detail::fail("from_quaternion_normalized: quaternion has zero norm, it is not a rotation");
    const Vector4 scaled = q.coeffs() / m;
    return SO3(QuaternionType(scaled / scaled.norm()));
  }
  // No check: q must be a unit quaternion.
  static SO3 from_quaternion_unchecked(const QuaternionType& q) { return SO3(q); }

  // Quaternion coefficient vectors in an explicit order (checked like from_quaternion).
  static SO3 from_wxyz(const Vector4& v, const Real& tol = constants<Scalar>::quaternion_norm_tolerance) {
    return from_quaternion(QuaternionType(v(0), v(1), v(2), v(3)), tol);
  }
  static SO3 from_xyzw(const Vector4& v, const Real& tol = constants<Scalar>::quaternion_norm_tolerance) {
    return from_quaternion(QuaternionType(v(3), v(0), v(1), v(2)), tol);
  }

  // Checked: throws std::invalid_argument saying whether orthonormality or det = +1 failed,
  // and by how much.
  static SO3 from_matrix(const Matrix3& R, const Real& tol = constants<Scalar>::orthonormality_tolerance) {
    const std::string err = rotation_matrix_error(R, tol);
    if (!err.empty()) detail::fail("from_matrix: ", err, "; use project() to repair");
    return SO3(matrix_to_quaternion(R));
  }
  // No check: R must be a rotation matrix (a nearly orthonormal one is absorbed by the
  // normalisation of the quaternion).
  static SO3 from_matrix_unchecked(const Matrix3& R) { return SO3(matrix_to_quaternion(R)); }
  // The rotation nearest to M in the Frobenius norm (SVD, det fixed to +1).
  static SO3 project(const Matrix3& M) { return SO3(matrix_to_quaternion(project_to_rotation(M))); }

  // Rotation by `angle` (radians) about the unit vector `axis`; the axis is checked (unit within
  // tol), then normalised.
  static SO3 from_axis_angle(const Vector3& axis, const Scalar& angle,
                             const Real& tol = constants<Scalar>::quaternion_norm_tolerance) {
    using std::abs;
    if (!all_finite(axis) || !std::isfinite(value_of(angle)))
      detail::fail("from_axis_angle: non-finite axis ", axis.transpose(), " or angle ", value_of(angle));
    const Real n = value_of(axis.norm());
    if (abs(n - Real(1)) > tol)
      detail::fail("from_axis_angle: axis must be a unit vector, its norm is ", n,
                   (n == Real(0) ? " (a zero axis has no direction)" : ""));
    return from_axis_angle_unchecked(axis / axis.norm(), angle);
  }
  static SO3 from_axis_angle_unchecked(const Vector3& axis, const Scalar& angle) {
    using std::cos;
    using std::sin;
    const Scalar h = angle / Scalar(2);
    const Vector3 v = sin(h) * axis;
    return SO3(QuaternionType(cos(h), v.x(), v.y(), v.z()));
  }
  // Rotation vector θ = angle · axis (any norm; 2π-periodic). Checked for finiteness.
  static SO3 from_rotation_vector(const Vector3& theta) {
    if (!all_finite(theta)) detail::fail("from_rotation_vector: non-finite rotation vector ", theta.transpose());
    return exp(theta);
  }

  // Euler angles, SciPy notation (rotation/euler.hpp): "ZYX" intrinsic, "zyx" extrinsic.
  static SO3 from_euler(const EulerSequence& seq, const Vector3& angles) {
    if (!all_finite(angles)) detail::fail("from_euler: non-finite angles ", angles.transpose());
    return SO3(euler_to_quaternion(seq, angles));
  }
  // Aerospace 3-2-1: R_WB = Rz(yaw) · Ry(pitch) · Rx(roll) = intrinsic "ZYX" (yaw, pitch, roll).
  static SO3 from_rpy(const Scalar& roll, const Scalar& pitch, const Scalar& yaw) {
    return from_euler(EulerSequence("ZYX"), Vector3(yaw, pitch, roll));
  }

  // Davenport angles (rotation/davenport.hpp): rotations about axes.size() (1 to 3) given axes,
  // angles in radians; angles.size() must equal axes.size().
  template <class V>
  static SO3 from_davenport(const DavenportAxes<Scalar>& axes, const Eigen::MatrixBase<V>& angles) {
    if (angles.size() != axes.size())
      detail::fail("from_davenport: expected ", axes.size(), " angles for ", axes.size(), " axes, got ", angles.size());
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> a = angles;
    if (!all_finite(a)) detail::fail("from_davenport: non-finite angles ", a.transpose());
    return SO3(axes.to_quaternion(a.data()));
  }

  // Uniform on SO(3): a normalised 4-D standard normal is uniform on S³ (Muller 1959), and S³
  // covers SO(3) twice with equal measure.
  template <class Generator>
  static SO3 random(Generator& gen) {
    std::normal_distribution<Real> normal(Real(0), Real(1));
    Eigen::Matrix<Real, 4, 1> v;
    do {
      for (int i = 0; i < 4; ++i) v(i) = normal(gen);
    } while (v.norm() < Real(1e-6));
    v.normalize();
    return SO3(QuaternionType(Scalar(v(3)), Scalar(v(0)), Scalar(v(1)), Scalar(v(2))));
  }

  // ---- conversions -------------------------------------------------------------------------
  const QuaternionType& quaternion() const { return q_; }
  Vector4 wxyz() const { return Vector4(q_.w(), q_.x(), q_.y(), q_.z()); }
  Vector4 xyzw() const { return q_.coeffs(); }
  // R(q), scaled by 1/‖q‖² through a Newton step (unit_quaternion_matrix_rows in
  // rotation/quaternion.hpp says why that form).
  Matrix3 matrix() const {
    Scalar m[9];
    unit_quaternion_matrix_rows(q_.x(), q_.y(), q_.z(), q_.w(), m);
    return Eigen::Map<const Eigen::Matrix<Scalar, 3, 3, Eigen::RowMajor>>(m);
  }
  Matrix3 rotation_matrix() const { return matrix(); }
  Vector3 to_rotation_vector() const { return log(); }
  AxisAngle<Scalar> to_axis_angle() const {
    const Vector3 v = log();
    const Scalar a = v.norm();
    if (value_of(a) == Real(0)) return {Vector3::UnitX(), a};
    return {v / a, a};
  }
  // Euler angles in SciPy's canonical ranges; *gimbal_lock (optional) reports the degeneracy,
  // in which case the third angle is 0.
  Vector3 to_euler(const EulerSequence& seq, bool* gimbal_lock = nullptr) const {
    return quaternion_to_euler(seq, q_, gimbal_lock);
  }
  // Davenport angles of three axes (rotation/davenport.hpp): first and third in [−π, π], the
  // middle in [−λ, π − λ] or [λ − π, λ] (λ the angle between the first and third axes); at gimbal
  // lock the third angle is 0 and *gimbal_lock (optional) is set.
  Vector3 to_davenport(const DavenportAxes<Scalar>& axes, bool* gimbal_lock = nullptr) const {
    return axes.angles(q_, gimbal_lock);
  }
  // (roll, pitch, yaw) of the aerospace 3-2-1 sequence; inverse of from_rpy.
  Vector3 to_rpy(bool* gimbal_lock = nullptr) const {
    const Vector3 ypr = to_euler(EulerSequence("ZYX"), gimbal_lock);
    return Vector3(ypr(2), ypr(1), ypr(0));
  }

  // Rotation angle in [0, π].
  Scalar angle() const {
    using std::abs;
    using std::atan2;
    return Scalar(2) * atan2(q_.vec().norm(), abs(q_.w()));
  }

  // ---- group -------------------------------------------------------------------------------
  SO3 inverse() const { return SO3(q_.conjugate()); }
  // Hamilton product, brought back to unit norm by one Newton step (core/unit_norm.hpp), so that
  // chains of compositions stay on the group.
  SO3 compose(const SO3& other) const {
    QuaternionType q = q_ * other.q_;
    detail::renormalize_near_unit(q.coeffs());
    return SO3(q);
  }
  // R·p by the quaternion formula p + 2w (v × p) + 2 v × (v × p) (Eigen's q * p), which costs less
  // than forming R first.
  Point act(const Point& p) const { return q_ * p; }
  // R·p with J_R = −R·hat(p) (right perturbation) and J_p = R (Solà et al. 2018, App. B). The value
  // is act(p), the same formula whether or not Jacobians are requested.
  Point act(const Point& p, Matrix3* J_R, Matrix3* J_p = nullptr) const {
    if (J_R || J_p) {
      const Matrix3 R = matrix();
      if (J_R) *J_R = -detail::times_hat(R, p);
      if (J_p) *J_p = R;
    }
    return act(p);
  }

  // Jr(θ) = I − B θ× + C θ×², Jr⁻¹(θ) = I + ½ θ× + D θ×² (Solà et al. 2018, App. B;
  // Barfoot 2017, §7.1.5), with B = (1 − cos θ)/θ², C = (θ − sin θ)/θ³,
  // D = (1 − (θ/2) cot(θ/2))/θ², each with its series (core/series.hpp). Jr⁻¹ is regular on
  // [0, 2π): the half-angle cotangent keeps it exact near π. (groups/detail/so3_kernels.hpp)
  static Jacobian right_jacobian(const Tangent& theta) {
    return detail::so3_right_jacobian(theta, series::Angle<Scalar>(theta.squaredNorm()));
  }
  static Jacobian right_jacobian_inverse(const Tangent& theta) {
    return detail::so3_right_jacobian_inverse(theta, series::Angle<Scalar>(theta.squaredNorm()));
  }

  // Euler angles with Jacobians. d(R ⊕ δ)/d(angles) is the matrix E_B that maps Euler-angle
  // rates to body rates (rotation/euler_rates.hpp); d(angles)/dδ is its inverse, which does
  // not exist at gimbal lock: to_euler then throws std::invalid_argument when J is requested.
  static SO3 from_euler(const EulerSequence& seq, const Vector3& angles, Matrix3* J_angles) {
    if (J_angles) *J_angles = euler_rates_to_body_rates(seq, angles);
    return from_euler(seq, angles);
  }
  Vector3 to_euler(const EulerSequence& seq, bool* gimbal_lock, Matrix3* J_R) const {
    const Vector3 angles = to_euler(seq, gimbal_lock);
    if (J_R) *J_R = body_rates_to_euler_rates(seq, angles);
    return angles;
  }
  // From a quaternion of any non-zero norm, with J_q (3×4, columns x, y, z, w): the right
  // perturbation δ of R caused by dq is δ = (2/‖q‖)·vec(q̂* ⊗ dq), q̂ = q/‖q‖ (first order).
  static SO3 from_quaternion_normalized(const QuaternionType& q, Eigen::Matrix<Scalar, 3, 4>* J_q) {
    const SO3 R = from_quaternion_normalized(q);
    if (J_q) {
      const Scalar k = Scalar(2) / q.coeffs().norm();
      const QuaternionType& u = R.q_;
      // rows of vec(u* ⊗ dq) as a linear map of dq = (dx, dy, dz, dw)
      Eigen::Matrix<Scalar, 3, 4> M;
      M << u.w(), u.z(), -u.y(), -u.x(),  //
          -u.z(), u.w(), u.x(), -u.y(),   //
          u.y(), -u.x(), u.w(), -u.z();
      *J_q = k * M;
    }
    return R;
  }
  // d q / d δ for q ⊗ Exp(δ): ½ q ⊗ (0, δ) = ½ Λ(q) δ, as a 4×3 matrix with rows x, y, z, w;
  // Λ(q) = [w I + v×; −vᵀ] has orthonormal columns, orthogonal to q (Solà et al. 2018, eq. 18 for
  // the product matrix, Exp(δ) ≈ (1, δ/2)).
  Eigen::Matrix<Scalar, 4, 3> quaternion_jacobian() const { return Scalar(0.5) * product_columns(); }
  // The storage Jacobians of the Ceres manifold (ceres/manifolds.hpp): d storage(R·Exp(δ))/dδ at
  // δ = 0 (the above), and its left inverse, the derivative of Log(R⁻¹·Y) in the quaternion of Y at
  // Y = R: Log's atan2 form ignores the norm of the quaternion, so it is the pseudo-inverse 2 Λ(q)ᵀ.
  StoragePlusJacobian storage_plus_jacobian() const { return quaternion_jacobian(); }
  StorageMinusJacobian storage_minus_jacobian() const { return Scalar(2) * product_columns().transpose(); }

  // ---- Lie algebra -------------------------------------------------------------------------
  // Exp(θ) = (cos(θ/2), sin(θ/2) θ/‖θ‖) and Log(q) = 2 atan2(‖v‖, w) v/‖v‖ with the sign of q
  // chosen so that w ≥ 0 (angle in [0, π]): Solà et al. 2018, App. B, with their series below
  // small_angle (rotation/detail/quaternion_exp_log.hpp).
  static SO3 exp(const Tangent& theta) {
    return SO3(detail::quaternion_exp(theta, series::Angle<Scalar>(theta.squaredNorm())));
  }
  // Exp(θ) with J = Jr(θ), sharing one sincos between the two.
  static SO3 exp(const Tangent& theta, Jacobian* J) {
    const series::Angle<Scalar> a(theta.squaredNorm());
    if (J) *J = detail::so3_right_jacobian(theta, a);
    return SO3(detail::quaternion_exp(theta, a));
  }
  Tangent log() const { return detail::quaternion_log(q_); }
  // Log with J = Jr⁻¹(Log R); the half-angle cotangent comes from the quaternion (w/‖v‖), no trig.
  Tangent log(Jacobian* J) const {
    const detail::QuaternionLog<Scalar> r = detail::quaternion_log_with_angle(q_);
    if (J) *J = detail::so3_right_jacobian_inverse(r.tau, r.angle);
    return r.tau;
  }

  static Matrix3 hat(const Tangent& v) { return kinema::hat(v); }
  static Tangent vee(const Matrix3& M) { return kinema::vee(M); }
  // Ad_R = R (Solà et al. 2018, App. B); ad_θ = hat(θ).
  Matrix3 Adjoint() const { return matrix(); }
  static Matrix3 adjoint(const Tangent& theta) { return hat(theta); }

  // Storage (x, y, z, w), the layout Ceres parameter blocks use. Read-only: an element changes only
  // through the operations, which keep the quaternion unit; parameters from outside come in through
  // the constructors (from_storage_unchecked, then normalize() if they may be off the sphere).
  const Storage& storage() const { return q_.coeffs(); }
  static SO3 from_storage_unchecked(const Storage& s) { return SO3(QuaternionType(s(3), s(0), s(1), s(2))); }
  const Scalar* data() const { return q_.coeffs().data(); }

 private:
  explicit SO3(const QuaternionType& q) : q_(q) {}
  // Λ(q) = [w I + v×; −vᵀ], rows x, y, z, w: q ⊗ (0, δ) = Λ(q) δ.
  Eigen::Matrix<Scalar, 4, 3> product_columns() const {
    const QuaternionType& u = q_;
    Eigen::Matrix<Scalar, 4, 3> L;
    L << u.w(), -u.z(), u.y(),  //
        u.z(), u.w(), -u.x(),   //
        -u.y(), u.x(), u.w(),   //
        -u.x(), -u.y(), -u.z();
    return L;
  }
  QuaternionType q_;
};

using SO3d = SO3<double>;
using SO3f = SO3<float>;

// The aerospace 3-2-1 direction-cosine matrix from inertial to body, C_BI = R_I^B =
// R1(φ) R2(θ) R3(ψ) with the elementary (passive) matrices of Das & Waslander 2017, e.g.
//   R3(ψ) = [cos ψ  sin ψ  0; −sin ψ  cos ψ  0; 0 0 1].
// It is the transpose of SO3::from_rpy(φ, θ, ψ).matrix() (= R_IB).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> dcm_321(const Scalar& roll, const Scalar& pitch, const Scalar& yaw) {
  using std::cos;
  using std::sin;
  const Scalar one(1), zero(0);
  Eigen::Matrix<Scalar, 3, 3> R1, R2, R3;
  R1 << one, zero, zero, zero, cos(roll), sin(roll), zero, -sin(roll), cos(roll);
  R2 << cos(pitch), zero, -sin(pitch), zero, one, zero, sin(pitch), zero, cos(pitch);
  R3 << cos(yaw), sin(yaw), zero, -sin(yaw), cos(yaw), zero, zero, zero, one;
  return R1 * R2 * R3;
}

}  // namespace kinema
