// The Stiefel manifold St(d, r) = {Y ∈ ℝ^{r×d} : YᵀY = I_d} as a ceres::Manifold, for the
// rank-r relaxation of certified pose-graph optimisation (docs/certified-pose-graph.md).
//
// Storage: the r×d matrix Y column-major (r·d doubles). Tangent space at Y (Absil, Mahony &
// Sepulchre, "Optimization Algorithms on Matrix Manifolds", 2008, eq. 3.35):
//     T_Y St = {Y A + Y⊥ B : A ∈ ℝ^{d×d} skew, B ∈ ℝ^{(r−d)×d}},  dimension r·d − d(d+1)/2,
// with Y⊥ an orthonormal basis of the complement of Y's columns (from a Householder QR of Y).
// The tangent coordinates are the Frobenius-orthonormal basis (Y(e_a e_bᵀ − e_b e_aᵀ)/√2 for
// a < b, then Y⊥ e_k e_lᵀ).
// Retraction: the polar one, Plus(Y, ξ) = (Y + ξ)(I + ξᵀξ)^{-1/2} = U Vᵀ from the thin SVD of
// Y + ξ (Absil et al. 2008, example 4.1.3; computed as M (MᵀM)^{-1/2}, M = Y + ξ: polar()).
// Its inverse (Minus) solves for the symmetric S with Y + ξ = Z S and Yᵀξ skew:
// (YᵀZ) S + S (ZᵀY) = 2 I, a d×d Lyapunov equation (Kaneko, Fiori & Tanaka, "Empirical
// arithmetic averaging over the compact Stiefel manifold", IEEE TSP 2013).
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace kinema::pgo::certify_detail {

class StiefelManifold final : public ::ceres::Manifold {
 public:
  StiefelManifold(int d, int r) : d_(d), r_(r) {
    if (d < 1 || r < d) throw std::invalid_argument("StiefelManifold: need 1 <= d <= r");
  }
  int AmbientSize() const override { return r_ * d_; }
  int TangentSize() const override { return r_ * d_ - d_ * (d_ + 1) / 2; }

  // The tangent basis at Y: column k is basis vector k (r·d entries, column-major).
  Eigen::MatrixXd tangent_basis(const double* y) const {
    const Eigen::Map<const Eigen::MatrixXd> Y(y, r_, d_);
    Eigen::MatrixXd basis(r_ * d_, TangentSize());
    int k = 0;
    for (int a = 0; a < d_; ++a)
      for (int b = a + 1; b < d_; ++b) {
        Eigen::MatrixXd E = Eigen::MatrixXd::Zero(r_, d_);
        E.col(b) += Y.col(a) / std::sqrt(2.0);
        E.col(a) -= Y.col(b) / std::sqrt(2.0);
        basis.col(k++) = Eigen::Map<const Eigen::VectorXd>(E.data(), r_ * d_);
      }
    if (r_ > d_) {
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Y);
      const Eigen::MatrixXd Qfull = qr.householderQ() * Eigen::MatrixXd::Identity(r_, r_);
      const Eigen::MatrixXd perp = Qfull.rightCols(r_ - d_);
      for (int c = 0; c < d_; ++c)
        for (int p = 0; p < r_ - d_; ++p) {
          Eigen::MatrixXd E = Eigen::MatrixXd::Zero(r_, d_);
          E.col(c) = perp.col(p);
          basis.col(k++) = Eigen::Map<const Eigen::VectorXd>(E.data(), r_ * d_);
        }
    }
    return basis;
  }

  // The nearest matrix with orthonormal columns (U Vᵀ of the thin SVD): the polar retraction.
  // For d = 2, 3 it is M (MᵀM)^{-1/2} (Higham, "Functions of Matrices", 2008, thm. 8.1), from the
  // eigendecomposition of the d×d MᵀM (fixed size, no allocation; the retraction runs once per
  // vertex per step), then one Newton–Schulz step P ← P (3I − PᵀP)/2 (Higham 2008, ch. 8), which
  // squares the orthonormality error. Squaring M squares its condition number, so that is used
  // only while λ_min(MᵀM) ≥ 1e-2 λ_max (κ(M) ≤ 10; the retraction's Y + ξ, with ξ tangent, has
  // κ² = (1 + σ_max(ξ)²)/(1 + σ_min(ξ)²)); otherwise, and for other d, the SVD.
  static Eigen::MatrixXd polar(const Eigen::MatrixXd& M) {
    if (M.cols() == 3) return polar_fixed<3>(M);
    if (M.cols() == 2) return polar_fixed<2>(M);
    return polar_svd(M);
  }
  static Eigen::MatrixXd polar_svd(const Eigen::MatrixXd& M) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
    return svd.matrixU() * svd.matrixV().transpose();
  }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::MatrixXd> Y(x, r_, d_);
    const Eigen::VectorXd xi = tangent_basis(x) * Eigen::Map<const Eigen::VectorXd>(delta, TangentSize());
    const Eigen::MatrixXd Z = polar(Y + Eigen::Map<const Eigen::MatrixXd>(xi.data(), r_, d_));
    Eigen::Map<Eigen::MatrixXd>(x_plus_delta, r_, d_) = Z;
    return true;
  }
  // The differential of a retraction at ξ = 0 is the identity on the tangent space: the basis.
  bool PlusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        jacobian, AmbientSize(), TangentSize()) = tangent_basis(x);
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const Eigen::Map<const Eigen::MatrixXd> X(x, r_, d_), Z(y, r_, d_);
    const Eigen::MatrixXd M = X.transpose() * Z;  // d×d
    // (I ⊗ M + M ⊗ I) vec(S) = vec(2I) for M S + S Mᵀ = 2I (column-major vec).
    const int dd = d_ * d_;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dd, dd);
    for (int i = 0; i < d_; ++i)
      for (int j = 0; j < d_; ++j)
        for (int k = 0; k < d_; ++k) {
          K(j * d_ + i, j * d_ + k) += M(i, k);  // (M S)(i, j) = Σ_k M(i,k) S(k,j)
          K(j * d_ + i, k * d_ + i) += M(j, k);  // (S Mᵀ)(i, j) = Σ_k S(i,k) M(j,k)
        }
    const Eigen::MatrixXd two = 2.0 * Eigen::MatrixXd::Identity(d_, d_);
    const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(two.data(), dd);
    const Eigen::VectorXd s = K.fullPivLu().solve(rhs);
    const Eigen::MatrixXd S = Eigen::Map<const Eigen::MatrixXd>(s.data(), d_, d_);
    const Eigen::MatrixXd xi = Z * (0.5 * (S + S.transpose())) - X;
    Eigen::Map<Eigen::VectorXd>(y_minus_x, TangentSize()) =
        tangent_basis(x).transpose() * Eigen::Map<const Eigen::VectorXd>(xi.data(), r_ * d_);
    return true;
  }
  // The differential of the inverse retraction at y = x: the orthogonal projection onto the
  // tangent space, in the coordinates of the (orthonormal) basis.
  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        jacobian, TangentSize(), AmbientSize()) = tangent_basis(x).transpose();
    return true;
  }

 private:
  template <int K>
  static Eigen::MatrixXd polar_fixed(const Eigen::MatrixXd& M) {
    using MatK = Eigen::Matrix<double, K, K>;
    const MatK G = M.transpose() * M;
    const Eigen::SelfAdjointEigenSolver<MatK> es(G);
    const auto& w = es.eigenvalues();  // ascending
    if (es.info() != Eigen::Success || !(w(0) >= 1e-2 * w(K - 1)) || !(w(0) > 0)) return polar_svd(M);
    const MatK inverse_sqrt =
        es.eigenvectors() * w.cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    const Eigen::MatrixXd P = M * inverse_sqrt;
    const MatK PtP = P.transpose() * P;
    return P * (0.5 * (3.0 * MatK::Identity() - PtP));
  }

  int d_, r_;
};

}  // namespace kinema::pgo::certify_detail
