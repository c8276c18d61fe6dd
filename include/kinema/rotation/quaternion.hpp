// Hamilton quaternion algebra (i² = j² = k² = ijk = −1, ij = k), written out as in
// Das & Waslander 2017, "Rotations and Transformations" (quaternion section; docs/references.md).
//
// Quaternions are Eigen::Quaternion<Scalar> (memory order x, y, z, w). The 4×4 matrix forms act
// on coefficient vectors in scalar-first order (w, x, y, z), the order in which Das & Waslander
// print them; the names say so.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinema/core/scalar.hpp"

namespace kinema {

template <class S>
using Quaternion = Eigen::Quaternion<S>;

// Scalar-first coefficient vector (w, x, y, z) and back.
template <class S>
Eigen::Matrix<S, 4, 1> to_wxyz(const Eigen::Quaternion<S>& q) {
  return Eigen::Matrix<S, 4, 1>(q.w(), q.x(), q.y(), q.z());
}
template <class S>
Eigen::Quaternion<S> from_wxyz(const Eigen::Matrix<S, 4, 1>& v) {
  return Eigen::Quaternion<S>(v(0), v(1), v(2), v(3));
}

// r = p q: r0 = p0 q0 − p·q, r = p0 q + q0 p + p × q   (Das & Waslander 2017, "the product of two quaternions").
template <class S>
Eigen::Quaternion<S> hamilton_product(const Eigen::Quaternion<S>& p, const Eigen::Quaternion<S>& q) {
  const Eigen::Matrix<S, 3, 1> pv = p.vec(), qv = q.vec();
  const Eigen::Matrix<S, 3, 1> rv = p.w() * qv + q.w() * pv + pv.cross(qv);
  return Eigen::Quaternion<S>(p.w() * q.w() - pv.dot(qv), rv.x(), rv.y(), rv.z());
}

// q* = q0 − q.
template <class S>
Eigen::Quaternion<S> quaternion_conjugate(const Eigen::Quaternion<S>& q) {
  return Eigen::Quaternion<S>(q.w(), -q.x(), -q.y(), -q.z());
}

// ‖q‖ = sqrt(q q*).
template <class S>
S quaternion_norm(const Eigen::Quaternion<S>& q) {
  return q.coeffs().norm();
}

// q⁻¹ = q* / ‖q‖².
template <class S>
Eigen::Quaternion<S> quaternion_inverse(const Eigen::Quaternion<S>& q) {
  const S n2 = q.coeffs().squaredNorm();
  return Eigen::Quaternion<S>(q.w() / n2, -q.x() / n2, -q.y() / n2, -q.z() / n2);
}

// L(p) with wxyz(p q) = L(p) · wxyz(q): the matrix form of the product in Das & Waslander 2017.
template <class S>
Eigen::Matrix<S, 4, 4> left_product_matrix_wxyz(const Eigen::Quaternion<S>& p) {
  Eigen::Matrix<S, 4, 4> L;
  L << p.w(), -p.x(), -p.y(), -p.z(),  //
      p.x(), p.w(), -p.z(), p.y(),     //
      p.y(), p.z(), p.w(), -p.x(),     //
      p.z(), -p.y(), p.x(), p.w();
  return L;
}

// R(q) with wxyz(p q) = R(q) · wxyz(p).
template <class S>
Eigen::Matrix<S, 4, 4> right_product_matrix_wxyz(const Eigen::Quaternion<S>& q) {
  Eigen::Matrix<S, 4, 4> R;
  R << q.w(), -q.x(), -q.y(), -q.z(),  //
      q.x(), q.w(), q.z(), -q.y(),     //
      q.y(), -q.z(), q.w(), q.x(),     //
      q.z(), q.y(), -q.x(), q.w();
  return R;
}

// The rotation operator R_q(v) = q v q* on the pure quaternion v = (0, v), evaluated as two
// Hamilton products (the definition, not a shortcut).
template <class S>
Eigen::Matrix<S, 3, 1> rotate_by_quaternion_operator(const Eigen::Quaternion<S>& q, const Eigen::Matrix<S, 3, 1>& v) {
  const Eigen::Quaternion<S> pure(S(0), v.x(), v.y(), v.z());
  return hamilton_product(hamilton_product(q, pure), quaternion_conjugate(q)).vec();
}

// The quaternion-to-matrix formula of Das & Waslander 2017 for a unit quaternion:
//   [2(q0²+q1²)−1  2q1q2−2q0q3  2q1q3+2q0q2; 2q1q2+2q0q3  2(q0²+q2²)−1  2q2q3−2q0q1; ...]
template <class S>
Eigen::Matrix<S, 3, 3> quaternion_to_matrix(const Eigen::Quaternion<S>& q) {
  const S w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const S one(1), two(2);
  Eigen::Matrix<S, 3, 3> R;
  R << two * (w * w + x * x) - one, two * (x * y - w * z), two * (x * z + w * y),  //
      two * (x * y + w * z), two * (w * w + y * y) - one, two * (y * z - w * x),   //
      two * (x * z - w * y), two * (y * z + w * x), two * (w * w + z * z) - one;
  return R;
}

// The rotation matrix of q = (x, y, z, w), row by row into m[0..8], scaled by 1/‖q‖²:
//   [w²+x²−y²−z²  2(xy−wz)  2(xz+wy); 2(xy+wz)  w²−x²+y²−z²  2(yz−wx); 2(xz−wy)  2(yz+wx)  w²−x²−y²+z²]
// (the conventions page's matrix), with 1/‖q‖² taken as 2 − ‖q‖², one Newton step for it from 1.
// SO3::matrix() and the batched quaternions_to_matrices (rotation/matrix_batch.hpp) are this
// formula. Why this form:
// - The rounding left in ‖q‖ (about ε) would otherwise scale R − I and cost orthonormality: over
//   10⁶ random rotations max |RᵀR − I| is 8.9e-16 here, where 1 − 2(y² + z²) (Eigen's
//   toRotationMatrix) reaches 2.6e-15.
// - The Newton step's relative error is (‖q‖² − 1)², at most (8ε)² under the invariant
//   |‖q‖ − 1| ≤ 4ε, far below ε; its first derivative at ‖q‖ = 1 is that of 1/‖q‖² (Jets); and it
//   needs no division, which made the batch as_matrix 1.3-1.5x slower.
template <class S>
void unit_quaternion_matrix_rows(const S& x, const S& y, const S& z, const S& w, S* m) {
  const S ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  const S h = S(2) - (ww + xx + (yy + zz)), k = S(2) * h;
  m[0] = h * ((ww + xx) - (yy + zz));
  m[1] = k * (x * y - w * z);
  m[2] = k * (x * z + w * y);
  m[3] = k * (x * y + w * z);
  m[4] = h * ((ww + yy) - (xx + zz));
  m[5] = k * (y * z - w * x);
  m[6] = k * (x * z - w * y);
  m[7] = k * (y * z + w * x);
  m[8] = h * ((ww + zz) - (xx + yy));
}

// Matrix → unit quaternion, the one algorithm of kinema (SO3::from_matrix, project, and the Python
// from_matrix all use it), after Markley 2008, "Unit quaternion from rotation matrix", J. Guid.
// Control Dyn. 31(2). The symmetric matrix 4 q qᵀ has the columns
//   4x·q = (1 + R00 − R11 − R22, R01 + R10, R02 + R20, R21 − R12)      (x, y, z, w)
//   4y·q = (R01 + R10, 1 − R00 + R11 − R22, R12 + R21, R02 − R20)
//   4z·q = (R02 + R20, R12 + R21, 1 − R00 − R11 + R22, R10 − R01)
//   4w·q = (R21 − R12, R02 − R20, R10 − R01, 1 + R00 + R11 + R22),
// each a multiple of q whose leading entry 4x², 4y², 4z², 4w² is read off the diagonal and the
// trace. The column of the largest of (R00, R11, R22, trace), the first on ties (so the diagonal
// before the trace, x before y before z), has a leading entry ≥ 1 and is normalised; no branch
// divides by a small number (Shepperd 1978, J. Guidance Control 1(3), chose the branch this way),
// and the normalisation absorbs mild non-orthogonality. That component of q is positive: with
// this tie rule the signs are SciPy's (Rotation.from_matrix(...).as_quat()).
template <class Derived>
Eigen::Quaternion<typename Derived::Scalar> matrix_to_quaternion(const Eigen::MatrixBase<Derived>& R) {
  using S = typename Derived::Scalar;
  const S trace = R(0, 0) + R(1, 1) + R(2, 2);
  int choice = 0;
  auto best = value_of(R(0, 0));
  if (value_of(R(1, 1)) > best) best = value_of(R(1, 1)), choice = 1;
  if (value_of(R(2, 2)) > best) best = value_of(R(2, 2)), choice = 2;
  if (value_of(trace) > best) choice = 3;
  Eigen::Matrix<S, 4, 1> v;  // x, y, z, w
  if (choice == 3) {
    v << R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1), S(1) + trace;
  } else {
    const int i = choice, j = (i + 1) % 3, k = (j + 1) % 3;
    v(i) = (S(1) + R(i, i)) - (R(j, j) + R(k, k));
    v(j) = R(j, i) + R(i, j);
    v(k) = R(k, i) + R(i, k);
    v(3) = R(k, j) - R(j, k);
  }
  v /= v.norm();
  return Eigen::Quaternion<S>(v(3), v(0), v(1), v(2));
}

}  // namespace kinema
