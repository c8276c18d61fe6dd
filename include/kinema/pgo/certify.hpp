// Certifiably optimal pose-graph optimisation for the chordal cost: SE-Sync's semidefinite
// relaxation (Rosen, Carlone, Bandeira & Leonard, "SE-Sync: A certifiably correct algorithm for
// synchronization over the special Euclidean group", IJRR 2019), solved by the Riemannian
// staircase with Ceres, verified by the eigenvalue certificate. The model, the formulas and the
// rules are written out in docs/certified-pose-graph.md.
//
//   kinema::io::G2oFile f = kinema::io::read_g2o("smallGrid3D.g2o");
//   kinema::pgo::CertifySummary s = kinema::pgo::certify_pose_graph(f.graph3);
//   // s.certified, s.rounded_cost (f(R̂, t̂)), s.relaxation_cost, s.suboptimality_bound, s.levels
//
// The same code serves 2-D and 3-D graphs (D = 2, 3).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/chordal.hpp"
#include "kinema/pgo/detail/certify_residuals.hpp"
#include "kinema/pgo/detail/sparse_cholesky.hpp"
#include "kinema/pgo/detail/stiefel.hpp"
#include "kinema/pgo/graph_types.hpp"
#include "kinema/pgo/spanning_tree.hpp"

namespace kinema::pgo {

struct CertifyOptions {
  // The certificate holds when λ_min(Q − Λ) ≥ −eigenvalue_tolerance (SE-Sync's min_eig_num_tol,
  // default 1e-4 in its C++ implementation): the test is a Cholesky factorisation of
  // Q − Λ + tolerance·I.
  double eigenvalue_tolerance = 1e-4;
  int max_rank = 10;         // the staircase stops (not certified) above this rank (r ≤ max_rank)
  int max_iterations = 500;  // Levenberg-Marquardt iterations at most per staircase level
  // Levenberg-Marquardt stops after iterations_before_newton iterations, or earlier at a relative
  // decrease below function_tolerance; the Newton steps (newton_polish) then converge
  // quadratically where it would converge linearly. Where they do not converge from there,
  // Levenberg-Marquardt goes on (up to max_iterations) to fallback_function_tolerance.
  int iterations_before_newton = 1;
  double function_tolerance = 1e-3;
  double fallback_function_tolerance = 1e-5;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-14;
  int newton_steps = 10;  // Riemannian Newton steps at most after each Levenberg-Marquardt solve; 0: none
  // Levenberg-Marquardt's first damping is 1/radius; the start (chordal, or the lifted solution of
  // the level below) is close, so Gauss-Newton steps from the start.
  double initial_trust_region_radius = 1e12;
  int threads = 1;
  bool chordal_start = true;    // false: start the staircase from the graph's rotations
  std::ostream* log = nullptr;  // a line per staircase level, or nothing
};

struct StaircaseLevel {
  int rank = 0;
  double cost = 0;        // F(Y) = tr(Q YᵀY) at the end of the level's solve
  double lambda_min = 0;  // λ_min(Q − Λ(Y)) (NaN when the eigensolver did not converge)
  bool certified = false;
  int iterations = 0;    // Levenberg-Marquardt iterations
  int newton_steps = 0;  // Riemannian Newton steps after them (newton_polish)
  double seconds = 0;    // the solve and the certificate
};

struct CertifySummary {
  int poses = 0, edges = 0, dimension = 0;
  std::vector<StaircaseLevel> levels;
  bool certified = false;
  int rank = 0;                    // the rank of the last level
  double relaxation_cost = 0;      // F(Y) at the last level: a lower bound on f* when certified
  double rounded_cost = 0;         // f(R̂, t̂) of the rounded solution written into the graph
  double suboptimality_bound = 0;  // rounded_cost − relaxation_cost (≥ 0 up to rounding error)
  // Weak duality (docs/certified-pose-graph.md): Λ − η'I is dual feasible when Q − Λ + η'I ⪰ 0,
  // so f* ≥ tr(Λ) − dn·η' = relaxation_cost − dn·η', η' the smallest shift proven by Cholesky.
  // −infinity when not certified.
  double dual_lower_bound = -std::numeric_limits<double>::infinity();
  double lambda_min = 0;  // of the last level
  double eigenvalue_tolerance = 0;
  double init_seconds = 0, solve_seconds = 0, certificate_seconds = 0, total_seconds = 0;
};

namespace certify_detail {

// The position of entry (row, col) in A's compressed storage (A.valuePtr()[position]); a
// std::logic_error where A's pattern does not hold it.
inline int entry_position(const Eigen::SparseMatrix<double>& A, int row, int col) {
  const int* rows = A.innerIndexPtr();
  const int* first = rows + A.outerIndexPtr()[col];
  const int* last = rows + A.outerIndexPtr()[col + 1];
  const int* at = std::lower_bound(first, last, row);
  if (at == last || *at != row)
    throw std::logic_error("certify: entry (" + std::to_string(row) + ", " + std::to_string(col) +
                           ") is missing from a sparse pattern");
  return static_cast<int>(at - rows);
}

using cholesky_detail::SparseLLT;  // CHOLMOD's LLᵀ where linked (detail/sparse_cholesky.hpp)

template <int D>
struct Measurement {
  int i = 0, j = 0;  // vertex indices (positions in g.vertices)
  Eigen::Matrix<double, D, D> R;
  Eigen::Matrix<double, D, 1> t;
  double kappa = 0, tau = 0;
};

// κ and τ from an edge's information matrix Ω (g2o order: translation block first), as SE-Sync's
// reference implementation derives them (the isotropic approximation minimising the information
// divergence): τ = d / tr(Ω_tt⁻¹); κ = 3 / (2 tr(Ω_RR⁻¹)) in 3-D, κ = Ω_θθ in 2-D.
template <int D>
std::vector<Measurement<D>> measurements(const io::PoseGraph<D>& g) {
  using Traits = PoseTraits<D>;
  constexpr int kRot = D == 3 ? 3 : 1;
  std::vector<Measurement<D>> out;
  out.reserve(g.edges.size());
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    const std::string where = "edge " + std::to_string(k) + " (" + std::to_string(e.from) + "->" +
                              std::to_string(e.to) + (e.line > 0 ? ", line " + std::to_string(e.line) : "") + ")";
    if (!e.information.allFinite() || !e.measurement.t.allFinite())
      throw std::invalid_argument("certify: " + where + " has a non-finite measurement or information matrix");
    Measurement<D> m;
    m.i = g.index_of.at(e.from);
    m.j = g.index_of.at(e.to);
    if (m.i == m.j) throw std::invalid_argument("certify: " + where + " joins a vertex to itself");
    m.R = Traits::rotation_matrix(e.measurement);
    m.t = e.measurement.t;
    if (!m.R.allFinite()) throw std::invalid_argument("certify: " + where + " has a non-finite rotation");
    const Eigen::Matrix<double, D, D> Wt =
        0.5 * (e.information.template topLeftCorner<D, D>() + e.information.template topLeftCorner<D, D>().transpose());
    const Eigen::Matrix<double, kRot, kRot> Wr =
        0.5 * (e.information.template bottomRightCorner<kRot, kRot>() +
               e.information.template bottomRightCorner<kRot, kRot>().transpose());
    const Eigen::LLT<Eigen::Matrix<double, D, D>> llt_t(Wt);
    const Eigen::LLT<Eigen::Matrix<double, kRot, kRot>> llt_r(Wr);
    if (llt_t.info() != Eigen::Success)
      throw std::invalid_argument("certify: " + where +
                                  ": the translation block of the information matrix is not positive definite");
    if (llt_r.info() != Eigen::Success)
      throw std::invalid_argument("certify: " + where +
                                  ": the rotation block of the information matrix is not positive definite");
    const double cov_t = llt_t.solve(Eigen::Matrix<double, D, D>::Identity()).trace();
    m.tau = D / cov_t;
    if constexpr (D == 3) {
      m.kappa = 3.0 / (2.0 * llt_r.solve(Eigen::Matrix3d::Identity()).trace());
    } else {
      m.kappa = Wr(0, 0);
    }
    if (!(m.tau > 0 && std::isfinite(m.tau) && m.kappa > 0 && std::isfinite(m.kappa)))
      throw std::invalid_argument("certify: " + where + ": the weights kappa, tau are not positive and finite");
    out.push_back(m);
  }
  return out;
}

// The data of the problem with the translation of vertex `anchor` set to 0 (the cost does not
// change when all translations move together). Over z = (t_v for v ≠ anchor; vec(R_1 … R_n)),
// the cost of a rank-r point X = [T  Y] (r × (n − 1 + dn)) is tr(X M Xᵀ) with
//     M = [ L   V ]     L = L(W^τ) (reduced), V = Ṽ (reduced), C = L(G̃^ρ) + Σ̃
//         [ Vᵀ  C ]
// (Rosen et al. 2019, the block matrix of the translation-explicit problem), and eliminating
// the translations gives the data matrix Q = C − Vᵀ L⁻¹ V (their Q̃, the Schur complement).
template <int D>
class DataMatrix {
 public:
  using Sparse = Eigen::SparseMatrix<double>;

  DataMatrix(int n, int anchor, const std::vector<Measurement<D>>& ms) : n_(n), anchor_(anchor) {
    tpos_.assign(n, -1);
    int k = 0;
    for (int v = 0; v < n; ++v)
      if (v != anchor) tpos_[v] = k++;
    const int nt = n - 1, nr = D * n;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(ms.size() * (D * (D + 1) * (D + 1) * 4 + 16));
    // Each scalar residual is x·c for a coefficient vector c; M += w c cᵀ.
    std::vector<std::pair<int, double>> c;
    auto add = [&](double w) {
      for (const auto& a : c)
        for (const auto& b : c) trip.emplace_back(a.first, b.first, w * a.second * b.second);
    };
    auto rot = [&](int v, int k2) { return nt + D * v + k2; };
    for (const auto& m : ms) {
      for (int col = 0; col < D; ++col) {  // κ ‖R_j e_col − R_i R̃ e_col‖²
        c.clear();
        c.emplace_back(rot(m.j, col), 1.0);
        for (int l = 0; l < D; ++l) c.emplace_back(rot(m.i, l), -m.R(l, col));
        add(m.kappa);
      }
      c.clear();  // τ ‖t_j − t_i − R_i t̃‖²
      if (tpos_[m.j] >= 0) c.emplace_back(tpos_[m.j], 1.0);
      if (tpos_[m.i] >= 0) c.emplace_back(tpos_[m.i], -1.0);
      for (int l = 0; l < D; ++l) c.emplace_back(rot(m.i, l), -m.t(l));
      add(m.tau);
    }
    // The full d×d diagonal blocks, so that the certificate's Λ fits the pattern.
    for (int v = 0; v < n; ++v)
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) trip.emplace_back(rot(v, a), rot(v, b), 0.0);
    M_.resize(nt + nr, nt + nr);
    M_.setFromTriplets(trip.begin(), trip.end());
    // Where each rotation column's diagonal block starts in M's storage (its d rows are
    // consecutive, so they follow one another).
    block_start_.resize(nr);
    for (int col = 0; col < nr; ++col) block_start_[col] = entry_position(M_, nt + col - col % D, nt + col);
    L_ = M_.topLeftCorner(nt, nt);
    V_ = M_.topRightCorner(nt, nr);
    C_ = M_.bottomRightCorner(nr, nr);
    // The nodes' elimination order, for every system of the certified solve (the graph's pattern
    // with a block per node: detail/sparse_cholesky.hpp).
    {
      std::vector<Eigen::Triplet<double>> edges;
      edges.reserve(ms.size() + n);
      for (int v = 0; v < n; ++v) edges.emplace_back(v, v, 1.0);
      for (const auto& m : ms) edges.emplace_back(std::max(m.i, m.j), std::min(m.i, m.j), 1.0);
      Sparse pattern(n, n);
      pattern.setFromTriplets(edges.begin(), edges.end());
      order_ = cholesky_detail::fill_reducing_order(pattern);
    }
    if (nt > 0) {
      std::vector<int> order;
      order.reserve(nt);
      for (const int v : order_)
        if (tpos_[v] >= 0) order.push_back(tpos_[v]);
      L_solver_.analyzePattern(L_, order);
      L_solver_.factorize(L_);
      if (L_solver_.info() != Eigen::Success)
        throw std::runtime_error(
            "certify: the translation Laplacian could not be factorised (is the graph connected?)");
    }
  }

  int n() const { return n_; }
  int anchor() const { return anchor_; }
  int translation_index(int v) const { return tpos_[v]; }  // −1 for the anchor
  // The vertices in a fill-reducing elimination order (AMD on the graph).
  const std::vector<int>& node_order() const { return order_; }
  const Sparse& full() const { return M_; }
  // The position in full()'s storage of the entry (rotation row D v, rotation column D v + b),
  // the first of column D v + b's entries in v's d × d diagonal block.
  int rotation_block_position(int v, int b) const { return block_start_[D * v + b]; }

  // The translations minimising the cost for X = Yᵀ (dn × r): T (n − 1 × r) = −L⁻¹ V X.
  Eigen::MatrixXd optimal_translations(const Eigen::MatrixXd& X) const {
    if (n_ == 1) return Eigen::MatrixXd(0, X.cols());
    return -L_solver_.solve(Eigen::MatrixXd(V_ * X));
  }
  // Q X for X (dn × r), without forming the dense Q.
  Eigen::MatrixXd times_Q(const Eigen::MatrixXd& X) const {
    Eigen::MatrixXd out = C_ * X;
    if (n_ > 1) out += V_.transpose() * optimal_translations(X);
    return out;
  }
  // F(Y) = tr(Q YᵀY) for X = Yᵀ.
  double cost(const Eigen::MatrixXd& X) const { return (X.array() * times_Q(X).array()).sum(); }

 private:
  int n_, anchor_;
  std::vector<int> tpos_;
  std::vector<int> order_;
  std::vector<int> block_start_;
  Sparse M_, L_, V_, C_;
  SparseLLT L_solver_;
};

// (Q − Λ − σI)⁻¹ for Spectra's shift-and-invert Lanczos, through the sparse block matrix: the
// rotation block of [L V; Vᵀ C − Λ − σI]⁻¹ is the inverse of its Schur complement Q − Λ − σI.
// set_shift factorises; a failed Cholesky factorisation (the shifted matrix is not positive
// definite) is reported by ok().
class ShiftInvertOp {
 public:
  using Scalar = double;
  using Sparse = Eigen::SparseMatrix<double>;
  // `diagonal`: the positions of the rotation block's diagonal entries in base's storage;
  // `order`: base's elimination order.
  ShiftInvertOp(const Sparse& base, std::vector<int> diagonal, const std::vector<int>& order, int nt)
      : base_(base), shifted_(base), diagonal_(std::move(diagonal)), nt_(nt) {
    llt_.analyzePattern(base_, order);
  }
  Eigen::Index rows() const { return base_.rows() - nt_; }
  Eigen::Index cols() const { return rows(); }
  void set_shift(double sigma) {
    if (ok_ && sigma == sigma_) return;  // factorised at this shift already
    sigma_ = sigma;
    for (const int p : diagonal_) shifted_.valuePtr()[p] = base_.valuePtr()[p] - sigma;
    llt_.factorize(shifted_);
    ok_ = llt_.info() == Eigen::Success;
  }
  bool ok() const { return ok_; }
  void perform_op(const double* x, double* y) const {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(base_.rows());
    rhs.tail(rows()) = Eigen::Map<const Eigen::VectorXd>(x, rows());
    const Eigen::VectorXd z = llt_.solve(rhs);
    Eigen::Map<Eigen::VectorXd>(y, rows()) = z.tail(rows());
  }

 private:
  const Sparse& base_;
  Sparse shifted_;  // base − σ I on the rotation block (the same pattern)
  std::vector<int> diagonal_;
  int nt_;
  double sigma_ = 0;
  bool ok_ = false;
  SparseLLT llt_;
};

struct Certificate {
  bool holds = false;
  // The smallest shift η' tried (η·1e-6, η·1e-4, η) at which Q − Λ + η'I factorised:
  // a proof that λ_min(Q − Λ) > −η' (infinity when not even η did).
  double proven_shift = std::numeric_limits<double>::infinity();
  double lambda_min = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd eigenvector;  // for λ_min (dn entries), when computed
};

// Λ = SymBlockDiag(Q YᵀY) (Rosen et al. 2019, the certificate of optimality) and the test of
// Q − Λ ⪰ −tolerance·I: a Cholesky factorisation of the block matrix with Λ − tolerance·I taken
// from its rotation block (positive definite exactly when Q − Λ + tolerance·I is, since L is),
// then λ_min and its eigenvector by shift-and-invert Lanczos (Spectra) at a shift below it.
template <int D>
Certificate certificate(const DataMatrix<D>& data, const Eigen::MatrixXd& X, double tolerance) {
  using Sparse = Eigen::SparseMatrix<double>;
  const int n = data.n(), nt = n - 1, nr = D * n;
  const Eigen::MatrixXd QX = data.times_Q(X);
  // [L V; Vᵀ C − Λ]: M with Λ's d × d blocks taken from its rotation block's diagonal blocks, in
  // place (M holds every entry of those blocks).
  Sparse base = data.full();
  std::vector<int> diagonal(nr);
  for (int v = 0; v < n; ++v) {
    const Eigen::Matrix<double, D, D> B = QX.middleRows(D * v, D) * X.middleRows(D * v, D).transpose();
    const Eigen::Matrix<double, D, D> S = 0.5 * (B + B.transpose());
    for (int b = 0; b < D; ++b) {
      const int first = data.rotation_block_position(v, b);  // entry (row of v's first, column D v + b)
      for (int a = 0; a < D; ++a) base.valuePtr()[first + a] -= S(a, b);
      diagonal[D * v + b] = first + b;
    }
  }
  std::vector<int> order;  // the nodes' order, each node's translation and then its rotation
  order.reserve(nt + nr);
  for (const int v : data.node_order()) {
    if (data.translation_index(v) >= 0) order.push_back(data.translation_index(v));
    for (int a = 0; a < D; ++a) order.push_back(nt + D * v + a);
  }
  ShiftInvertOp op(base, std::move(diagonal), order, nt);
  Certificate out;
  // A factorisation at shift η' proves λ_min > −η' (and one at a shift implies one at every
  // larger shift). The shifts η·10⁻⁶, η·10⁻⁴ and η (SE-Sync's test), smallest first, up to the
  // first that factorises: at an optimum that is the first, so the test costs one factorisation.
  // (η·10⁻⁸ first would tighten the dual bound below from d·n·η·10⁻⁶, at most 4e-7 of f* on the
  // shared graphs, but at their optima λ_min is rounding of ±1e-11 and η·10⁻⁸ = 1e-12 failed on
  // two of six, each time one factorisation more.) The shift kept, near λ_min, also separates
  // λ_min from the d-fold eigenvalue 0 of S at Yᵀ, which the Lanczos iteration would otherwise
  // confuse with an eigenvalue in (−η, 0).
  double sigma = -tolerance;
  for (const double closer : {1e-6, 1e-4, 1.0}) {
    op.set_shift(-tolerance * closer);
    if (op.ok()) {
      out.holds = true, out.proven_shift = tolerance * closer, sigma = -tolerance * closer;
      break;
    }
  }
  // When the test failed, a shift below λ_min: further down until the factorisation succeeds
  // (the Schur complement's λ_min is at least the block matrix's, so a Gershgorin bound of the
  // latter ends this).
  for (int k = 0; !op.ok() && k < 60; ++k) {
    sigma *= 4;
    op.set_shift(sigma);
  }
  if (!op.ok()) return out;
  // The Krylov subspace's size. Where the test held, σ = −η' sits just below the cluster at
  // λ_min ≈ 0 (the d-fold 0 at Yᵀ), whose eigenvalues of the inverse, ≥ 1/η', stand far above the
  // others (1/(λ − σ) for the next eigenvalue λ): 2d + 2 vectors hold it, and Lanczos converges in
  // its first pass (2d + 3 products, against 21 for 20 vectors, to the same λ_min on every shared
  // graph; Spectra restarts where it would not). Otherwise λ_min is a negative eigenvalue that
  // need not stand apart: 20.
  const int ncv = std::min<int>(nr, out.holds ? 2 * D + 2 : 20);
  if (nr < 2) return out;
  Spectra::SymEigsShiftSolver<ShiftInvertOp> eigs(op, 1, std::max(ncv, 2), sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
  if (eigs.info() == Spectra::CompInfo::Successful) {
    out.lambda_min = eigs.eigenvalues()(0);
    out.eigenvector = eigs.eigenvectors().col(0);
  }
  return out;
}

// Riemannian Newton steps on ℝ^{r×(n−1)} × St(d, r)ⁿ from X (= Yᵀ, dn × r), the translations kept
// optimal. Levenberg-Marquardt uses JᵀJ, the ambient M, which misses the −Λ term of the exact
// Hessian (the curvature of the constraints Y_iᵀY_i = I weighted by their multipliers); along the
// soft modes of a large graph that term is comparable to JᵀJ, and Levenberg-Marquardt converges
// only linearly (each step about twice too short). The Riemannian Hessian on St(d, r) of a cost
// with Euclidean gradient G is ξ ↦ P_Y(∇²f[ξ] − ξ sym(YᵀG)) (Absil, Mahony & Sepulchre 2008,
// sec. 5.5; Rosen et al. 2019, the Hessian of the rank-restricted problem), and sym(Y_iᵀG_i) = 2Λ_i
// here, so its quadratic form on tangent vectors Ξ = [δT ξ] is 2 tr(Ξ (M − diag(0, Λ)) Ξᵀ). Each
// step solves Pᵀ((M − diag(0, Λ)) ⊗ I_r) P δ = −Pᵀ vec(Z M), P the tangent bases, by sparse
// Cholesky, retracts, and is kept when F decreases. Stops when a step does not lower F, when the
// Hessian is not positive definite (away from a minimum), or after max_steps; and, converged, once
// a step's predicted decrease, or the rest that the decreases so far bound, is at rounding level
// (below).
//
// The system is assembled block by block, never as the products Pᵀ K P: P is block diagonal (the
// identity on the translations, the tangent basis B_v of St(d, r) at Y_v on rotation v), so the
// Hessian's block between rotations u and v is B_uᵀ (A_uv ⊗ I_r) B_v, that between translation c
// and rotation v is (A_cv ⊗ I_r) B_v, and that between translations c and c' is A_cc' I_r, for
// A = M − diag(0, Λ) and ⊗ in the order of vec(Y_v) (its r entries per column of Y_v). Only the
// lower triangle is formed (the Cholesky factorisations read no other), the anchor's rotation has
// no columns (it stays, the O(r) gauge), and the pattern is the same at every step, so its
// ordering and symbolic factorisation are computed once per call.
struct NewtonResult {
  int steps = 0;           // steps kept
  bool converged = false;  // stopped at rounding level (below), not at a Hessian that is not
                           // positive definite, a step that did not lower F, or max_steps
};

template <int D>
NewtonResult newton_polish(const DataMatrix<D>& data, Eigen::MatrixXd& X, int max_steps) {
  using Sparse = Eigen::SparseMatrix<double>;
  const Sparse& M = data.full();
  const int n = data.n(), nt = n - 1, r = static_cast<int>(X.cols()), anchor = data.anchor();
  const StiefelManifold st(D, r);
  const int k = st.TangentSize(), rd = r * D, N = nt + D * n;
  const int cols = nt * r + (n - 1) * k;
  // Tangent column of rotation v's first coordinate (−1 for the anchor).
  std::vector<int> rcol(n, -1);
  for (int v = 0, c = nt * r; v < n; ++v)
    if (v != anchor) rcol[v] = c, c += k;
  // The node of row or column c of M: a translation (c < nt) or rotation (c − nt) / d.
  const auto rotation_of = [&](int c) { return c < nt ? -1 : (c - nt) / D; };
  double f = data.cost(X);
  // F's rounding level: its terms are each at most about tr(M) (‖Y_v‖ = √d, translations of the
  // graph's size); a predicted decrease below 1e-8 F plus that is converged (below).
  double trace = 0;
  for (int c = 0; c < N; ++c) trace += M.coeff(c, c);
  const double rounding = std::numeric_limits<double>::epsilon() * trace;
  NewtonResult result;
  double previous_decrease = 0;  // the last step's predicted decrease (0 before the first)
  SparseLLT llt;
  bool analysed = false;
  std::vector<Eigen::MatrixXd> B(n);
  // H's entries are emitted in the same order at every step (the loops below run over M's fixed
  // pattern): the first step collects them as triplets and records where each one lands in H's
  // compressed storage; the later steps add each entry into its place, with no triplets, sort or
  // allocation (and the same sums, in the same order, as setFromTriplets forms).
  Sparse H(cols, cols);
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<int> place;  // entry e of a step lands in H.valuePtr()[place[e]]
  std::vector<int> diagonal(cols);
  std::size_t entry = 0;
  const auto emit = [&](int row, int col, double value) {
    if (place.empty())
      trip.emplace_back(row, col, value);
    else
      H.valuePtr()[place[entry++]] += value;
  };
  Eigen::MatrixXd AB, Huv;
  Eigen::VectorXd e(rd);
  // Per node u, the block A_uv of the rotation v being visited (d × d for a rotation, 1 × d for a
  // translation), and the nodes met; mark[u] == v while u's block is in use.
  std::vector<Eigen::Matrix<double, D, D>> block(N);
  std::vector<int> mark(N, -1), met;
  while (result.steps < max_steps) {
    std::fill(mark.begin(), mark.end(), -1);
    Eigen::MatrixXd Zt(N, r);  // Zᵀ = [T; X], T the optimal translations
    Zt.topRows(nt) = data.optimal_translations(X);
    Zt.bottomRows(D * n) = X;
    const Eigen::MatrixXd W = M * Zt;  // M Zᵀ: row c is column c of Z M
    // Λ_v = sym((Q YᵀY)_vv) and the tangent bases.
    std::vector<Eigen::Matrix<double, D, D>> Lam(n);
    for (int v = 0; v < n; ++v) {
      const Eigen::Matrix<double, D, D> G = W.middleRows(nt + D * v, D) * X.middleRows(D * v, D).transpose();
      Lam[v] = 0.5 * (G + G.transpose());
      const Eigen::MatrixXd Yv = X.middleRows(D * v, D).transpose();  // r × d
      B[v] = st.tangent_basis(Yv.data());                             // rd × k
    }
    // The gradient Pᵀ vec(Z M).
    Eigen::VectorXd g(cols);
    for (int c = 0; c < nt; ++c) g.segment(c * r, r) = W.row(c).transpose();
    for (int v = 0; v < n; ++v) {
      if (rcol[v] < 0) continue;
      // e: vec of (rows of W for v)ᵀ, r × d
      for (int d = 0; d < D; ++d) e.segment(d * r, r) = W.row(nt + D * v + d).transpose();
      g.segment(rcol[v], k) = B[v].transpose() * e;
    }
    // The lower triangle of the Hessian. Translation columns first (rows c ≥ column c').
    if (!place.empty()) std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
    entry = 0;
    for (int c0 = 0; c0 < nt; ++c0)
      for (Sparse::InnerIterator it(M, c0); it; ++it) {
        const int c = static_cast<int>(it.row());
        if (c < c0) continue;
        if (c < nt) {
          for (int a = 0; a < r; ++a) emit(c * r + a, c0 * r + a, it.value());
        }
      }
    // Rotation columns, a rotation v at a time: its d columns of A = M − diag(0, Λ), gathered per
    // node u of their rows; then the blocks with u after v (translations come before every
    // rotation, so their blocks with v are above the diagonal: they are emitted transposed, as
    // rows of v against columns of c).
    for (int v = 0; v < n; ++v) {
      met.clear();
      for (int d2 = 0; d2 < D; ++d2) {
        const int col = nt + D * v + d2;
        for (Sparse::InnerIterator it(M, col); it; ++it) {
          const int c = static_cast<int>(it.row());
          const int u = rotation_of(c);
          const int node = c < nt ? c : nt + u;  // slot of the node
          if (mark[node] != v) {
            mark[node] = v;
            block[node].setZero();
            met.push_back(node);
          }
          block[node](c < nt ? 0 : (c - nt) % D, d2) += it.value();
        }
      }
      if (rcol[v] < 0) continue;
      for (const int node : met) {
        if (node < nt) {
          // (A_cv ⊗ I_r) B_v: row c·r + a, tangent column j of v; emitted as (v's row, c's column).
          const Eigen::Matrix<double, 1, D> Acv = block[node].row(0);
          for (int j = 0; j < k; ++j)
            for (int a = 0; a < r; ++a) {
              double h = 0;
              for (int d2 = 0; d2 < D; ++d2) h += Acv(d2) * B[v](d2 * r + a, j);
              emit(rcol[v] + j, node * r + a, h);
            }
          continue;
        }
        const int u = node - nt;
        if (u < v || rcol[u] < 0) continue;
        Eigen::Matrix<double, D, D> Auv = block[node];
        if (u == v) Auv -= Lam[v];
        // B_uᵀ (A_uv ⊗ I_r) B_v: (A_uv ⊗ I_r) B_v first (rd × k).
        AB.resize(rd, k);
        for (int j = 0; j < k; ++j)
          for (int du = 0; du < D; ++du)
            for (int a = 0; a < r; ++a) {
              double h = 0;
              for (int dv = 0; dv < D; ++dv) h += Auv(du, dv) * B[v](dv * r + a, j);
              AB(du * r + a, j) = h;
            }
        Huv.noalias() = B[u].transpose() * AB;  // k × k
        for (int j = 0; j < k; ++j)
          for (int i = u == v ? j : 0; i < k; ++i) emit(rcol[u] + i, rcol[v] + j, Huv(i, j));
      }
    }
    if (place.empty()) {
      H.setFromTriplets(trip.begin(), trip.end());
      place.resize(trip.size());
      for (std::size_t t = 0; t < trip.size(); ++t) place[t] = entry_position(H, trip[t].row(), trip[t].col());
      for (int c = 0; c < cols; ++c) diagonal[c] = entry_position(H, c, c);
      std::vector<Eigen::Triplet<double>>().swap(trip);
    }
    // A damping far below the curvature: for r ≥ d + 2 fixing one Y_i leaves an O(r − d) gauge
    // without any.
    double max_diagonal = 0;
    for (int c = 0; c < cols; ++c) max_diagonal = std::max(max_diagonal, H.valuePtr()[diagonal[c]]);
    for (int c = 0; c < cols; ++c) H.valuePtr()[diagonal[c]] += 1e-12 * max_diagonal;
    if (!analysed) {
      std::vector<int> order;  // the nodes' order, each node's translation and then its rotation
      order.reserve(cols);
      for (const int v : data.node_order()) {
        const int c = data.translation_index(v);
        if (c >= 0)
          for (int a = 0; a < r; ++a) order.push_back(c * r + a);
        if (rcol[v] >= 0)
          for (int j = 0; j < k; ++j) order.push_back(rcol[v] + j);
      }
      llt.analyzePattern(H, order);
      analysed = true;
    }
    llt.factorize(H);
    if (llt.info() != Eigen::Success) break;
    const Eigen::VectorXd delta = -llt.solve(g);
    Eigen::MatrixXd Xn = X;
    for (int v = 0; v < n; ++v) {
      if (rcol[v] < 0) continue;
      const Eigen::VectorXd step = B[v] * delta.segment(rcol[v], k);  // vec of the r × d step
      const Eigen::MatrixXd Yv =
          X.middleRows(D * v, D).transpose() + Eigen::Map<const Eigen::MatrixXd>(step.data(), r, D);
      Xn.middleRows(D * v, D) = StiefelManifold::polar(Yv).transpose();
    }
    const double fn = data.cost(Xn);
    if (!(fn < f)) {
      // At rounding level already: F's change is rounding, not the model's prediction.
      result.converged = -g.dot(delta) <= 1e-8 * f + rounding;
      break;
    }
    X = Xn;
    ++result.steps;
    f = fn;
    // The step's predicted decrease gᵀH⁻¹g (the model's gradient and Hessian are 2g and 2H)
    // matched the actual one to a few per cent. In the quadratic region the next one is about its
    // square relative to F (sphere2500: 5.3e-9 F, then 4.6e-18 F; M3500: 4.6e-8 F, then 1.6e-14 F;
    // intel: 4.4e-5 F, then 2.4e-12 F), so below 1e-8 F another step would change F by rounding.
    // After the second step the decreases also bound what is left: were they to go on shrinking
    // only by the ratio ρ of the last two (Newton's shrink faster), the rest would sum to
    // δ ρ / (1 − ρ); below 1e-8 F that step is not taken either (parking-garage: 2.0e-4 F, then
    // 6.8e-7 F, rest ≤ 2.3e-9 F, the next step measured at 2.6e-10 F).
    const double decrease = -g.dot(delta);
    const double ratio = previous_decrease > 0 ? decrease / previous_decrease : 1.0;
    if (decrease <= 1e-8 * f + rounding || (ratio < 1 && decrease * ratio / (1 - ratio) <= 1e-8 * f)) {
      result.converged = true;
      break;
    }
    previous_decrease = decrease;
  }
  return result;
}

// The nearest rotations to the rank-r solution (Rosen et al. 2019, the rounding procedure): the
// top d right singular vectors of Y scaled by their singular values, the sign chosen so that most
// blocks have det > 0, each block projected to SO(d). Returns R̂ᵀ stacked (dn × d), as X.
template <int D>
Eigen::MatrixXd round_solution(const Eigen::MatrixXd& X) {
  const int n = static_cast<int>(X.rows()) / D;
  // Y = U Σ Wᵀ with Y = Xᵀ (r × dn): the top d rows of Uᵀ Y are Σ_d W_dᵀ.
  const Eigen::MatrixXd G = X.transpose() * X;  // Y Yᵀ, r × r
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const int r = static_cast<int>(G.rows());
  const Eigen::MatrixXd Ud = es.eigenvectors().rightCols(D).rowwise().reverse();  // largest first
  Eigen::MatrixXd R = X * Ud;                                                     // dn × d: (Ud ᵀ Y)ᵀ
  (void)r;
  int positive = 0;
  for (int v = 0; v < n; ++v) positive += R.middleRows(D * v, D).determinant() > 0 ? 1 : 0;
  if (2 * positive < n) R.col(D - 1) *= -1;  // reflect: flips every block's determinant
  for (int v = 0; v < n; ++v) {
    const Eigen::Matrix<double, D, D> Bt = R.middleRows(D * v, D);  // R_vᵀ
    R.middleRows(D * v, D) = project_to_rotation_matrix<D>(Bt.transpose()).transpose();
  }
  return R;
}

}  // namespace certify_detail

// Solves SE-Sync's relaxation of g's chordal cost, certifies it, and writes the rounded poses
// into g (moved rigidly so that the first anchor, a FIX vertex or the first vertex, keeps its
// pose). Throws std::invalid_argument for a graph it cannot certify: no edges, several connected
// components, an edge with a non-finite value or an information block that is not positive
// definite.
template <int D>
CertifySummary certify_pose_graph(io::PoseGraph<D>& g, const CertifyOptions& opt = {}) {
  using namespace certify_detail;
  using Traits = PoseTraits<D>;
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const auto t_start = Clock::now();
  if (g.vertices.empty()) throw std::invalid_argument("certify: the pose graph has no vertices");
  if (g.edges.empty()) throw std::invalid_argument("certify: the pose graph has no edges");
  if (!(opt.eigenvalue_tolerance > 0) || !std::isfinite(opt.eigenvalue_tolerance))
    throw std::invalid_argument("certify: the eigenvalue tolerance must be positive");
  if (opt.max_rank < D) throw std::invalid_argument("certify: the largest rank must be at least the dimension");
  if (opt.iterations_before_newton < 1)
    throw std::invalid_argument(
        "certify: at least one Levenberg-Marquardt iteration must come before the Newton steps");
  for (const auto& v : g.vertices)
    if (!v.pose.t.allFinite())
      throw std::invalid_argument("certify: vertex " + std::to_string(v.id) + " is not finite");
  require_connected(g);
  const std::vector<Measurement<D>> ms = measurements(g);
  const int n = static_cast<int>(g.vertices.size());
  const int anchor = anchor_indices(g).at(0);

  CertifySummary out;
  out.poses = n;
  out.edges = static_cast<int>(ms.size());
  out.dimension = D;
  out.eigenvalue_tolerance = opt.eigenvalue_tolerance;

  // ---- the data matrix and the start (rank d) ----
  const auto t_init = Clock::now();
  const DataMatrix<D> data(n, anchor, ms);
  Eigen::MatrixXd X(D * n, D);  // Yᵀ: block v is Y_vᵀ (d × r)
  if (opt.chordal_start) {
    const auto R0 = chordal_rotations(g);
    for (int v = 0; v < n; ++v) X.middleRows(D * v, D) = R0[v].transpose();
  } else {
    for (int v = 0; v < n; ++v) X.middleRows(D * v, D) = Traits::rotation_matrix(g.vertices[v].pose).transpose();
  }
  out.init_seconds = since(t_init);

  // ---- the Riemannian staircase ----
  Certificate cert;
  for (int r = D;; ++r) {
    const auto t_level = Clock::now();
    StaircaseLevel level;
    level.rank = r;
    // Parameters: one block x_v = [vec(Y_v); t_v] per vertex (Y_v r×d column-major, t_v ∈ ℝʳ) on
    // St(d, r) × ℝʳ, the anchor's held constant (fixing one Y_v loses nothing: O(r) acts
    // transitively on St(d, r) and leaves the cost unchanged).
    const int rd = r * D;
    std::vector<Eigen::VectorXd> P(n, Eigen::VectorXd(rd + r));
    // Y and the optimal T from X, written into the buffers the Ceres problem points at.
    const auto load = [&] {
      const Eigen::MatrixXd Topt = data.optimal_translations(X);  // (n − 1) × r
      for (int v = 0; v < n; ++v) {
        Eigen::Map<Eigen::MatrixXd>(P[v].data(), r, D) = X.middleRows(D * v, D).transpose();
        const int k = data.translation_index(v);
        if (k >= 0)
          P[v].tail(r) = Topt.row(k).transpose();
        else
          P[v].tail(r).setZero();
      }
    };
    load();
    ::ceres::Problem::Options po;
    po.manifold_ownership = ::ceres::DO_NOT_TAKE_OWNERSHIP;
    ::ceres::Problem problem(po);
    ::ceres::ProductManifold<StiefelManifold, ::ceres::EuclideanManifold<::ceres::DYNAMIC>> pose_manifold(
        StiefelManifold(D, r), ::ceres::EuclideanManifold<::ceres::DYNAMIC>(r));
    for (int v = 0; v < n; ++v) problem.AddParameterBlock(P[v].data(), rd + r, &pose_manifold);
    for (const auto& m : ms)
      problem.AddResidualBlock(new LiftedEdgeCost(m.R, m.t, m.kappa, m.tau, r), nullptr, P[m.i].data(), P[m.j].data());
    problem.SetParameterBlockConstant(P[anchor].data());
    ::ceres::Solver::Options so;
    so.minimizer_type = ::ceres::TRUST_REGION;
    so.trust_region_strategy_type = ::ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ::ceres::SPARSE_NORMAL_CHOLESKY;
    so.gradient_tolerance = opt.gradient_tolerance;
    so.parameter_tolerance = opt.parameter_tolerance;
    so.num_threads = opt.threads;
    so.initial_trust_region_radius = opt.initial_trust_region_radius;
    so.logging_type = ::ceres::SILENT;
    // Levenberg-Marquardt to a relative decrease of ftol or max_iterations, then the Newton steps;
    // X holds the result.
    const auto solve = [&](double ftol, int max_iterations) {
      so.function_tolerance = ftol;
      so.max_num_iterations = max_iterations;
      ::ceres::Solver::Summary summary;
      const auto t_solve = Clock::now();
      ::ceres::Solve(so, &problem, &summary);
      out.solve_seconds += since(t_solve);
      level.iterations += static_cast<int>(summary.iterations.size()) - 1;
      if (!std::isfinite(summary.final_cost))
        throw std::runtime_error("certify: the rank-" + std::to_string(r) + " solve diverged (" + summary.message +
                                 ")");
      X.resize(D * n, r);
      for (int v = 0; v < n; ++v)
        X.middleRows(D * v, D) = Eigen::Map<const Eigen::MatrixXd>(P[v].data(), r, D).transpose();
      if (opt.newton_steps <= 0) return false;  // Levenberg-Marquardt alone: on to the fallback
      const NewtonResult nr = newton_polish(data, X, opt.newton_steps);
      level.newton_steps += nr.steps;
      return nr.converged;
    };
    // Where the Newton steps do not converge from the first, loose solve (a Hessian not positive
    // definite there, as at a saddle), or without Newton steps, Levenberg-Marquardt goes on from
    // there to the fallback tolerance.
    const int first_iterations =
        opt.newton_steps > 0 ? std::min(opt.max_iterations, opt.iterations_before_newton) : opt.max_iterations;
    if (!solve(opt.function_tolerance, first_iterations) &&
        (opt.fallback_function_tolerance < opt.function_tolerance || first_iterations < opt.max_iterations)) {
      load();
      solve(opt.fallback_function_tolerance, opt.max_iterations);
    }
    level.cost = data.cost(X);

    const auto t_cert = Clock::now();
    cert = certificate(data, X, opt.eigenvalue_tolerance);
    out.certificate_seconds += since(t_cert);
    level.lambda_min = cert.lambda_min;
    level.certified = cert.holds;
    level.seconds = since(t_level);
    out.levels.push_back(level);
    if (opt.log) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "  rank %2d  cost %.12e  lambda_min %11.4e  %s  %4d iterations + %d Newton  %.4f s\n", r,
                    level.cost, level.lambda_min, level.certified ? "certified    " : "not certified", level.iterations,
                    level.newton_steps, level.seconds);
      *opt.log << line << std::flush;
    }
    out.rank = r;
    out.relaxation_cost = level.cost;
    out.lambda_min = level.lambda_min;
    if (cert.holds || r + 1 > opt.max_rank || cert.eigenvector.size() == 0 || !(cert.lambda_min < 0)) break;

    // ---- escape the saddle: lift to rank r + 1 and step along the eigenvector (Rosen et al.
    // 2019, the Riemannian staircase: Ẏ = e_{r+1} vᵀ is a second-order descent direction) ----
    Eigen::MatrixXd Xup = Eigen::MatrixXd::Zero(D * n, r + 1);
    Xup.leftCols(r) = X;
    const double f0 = level.cost;
    bool stepped = false;
    for (double alpha = 1.0; alpha > 1e-10; alpha *= 0.5) {
      Eigen::MatrixXd Xt = Xup;
      Xt.col(r) = alpha * cert.eigenvector;
      for (int v = 0; v < n; ++v) {
        const Eigen::MatrixXd Yv = Xt.middleRows(D * v, D).transpose();
        Xt.middleRows(D * v, D) = StiefelManifold::polar(Yv).transpose();
      }
      if (data.cost(Xt) < f0) {
        X = Xt;
        stepped = true;
        break;
      }
    }
    if (!stepped) X = Xup;  // no decrease found along the direction: the next level starts lifted
  }
  out.certified = cert.holds;
  if (cert.holds) out.dual_lower_bound = out.relaxation_cost - D * n * cert.proven_shift;

  // ---- rounding and the translations ----
  const Eigen::MatrixXd Rt = round_solution<D>(X);  // dn × d, block v = R̂_vᵀ
  out.rounded_cost = data.cost(Rt);
  out.suboptimality_bound = out.rounded_cost - out.relaxation_cost;
  const Eigen::MatrixXd Topt = data.optimal_translations(Rt);  // (n − 1) × d
  using MatD = Eigen::Matrix<double, D, D>;
  using VecD = Eigen::Matrix<double, D, 1>;
  std::vector<MatD> R(n);
  std::vector<VecD> t(n);
  for (int v = 0; v < n; ++v) {
    R[v] = Rt.middleRows(D * v, D).transpose();
    const int k = data.translation_index(v);
    t[v] = k >= 0 ? VecD(Topt.row(k).transpose()) : VecD::Zero();
  }
  // The rigid motion that puts the anchor back where it was: T_v ← T_a,given · T_a⁻¹ · T_v.
  const MatD Ra_given = Traits::rotation_matrix(g.vertices[anchor].pose);
  const VecD ta_given = g.vertices[anchor].pose.t;
  const MatD G = Ra_given * R[anchor].transpose();
  const VecD ta = t[anchor];
  for (int v = 0; v < n; ++v) {
    Traits::set_rotation(g.vertices[v].pose, project_to_rotation_matrix<D>(G * R[v]));
    g.vertices[v].pose.t = G * (t[v] - ta) + ta_given;
  }
  g.vertex_values_given = true;
  out.total_seconds = since(t_start);
  return out;
}

// f(R, t) = Σ κ ‖R_j − R_i R̃_ij‖²_F + τ ‖t_j − t_i − R_i t̃_ij‖² at g's poses (SE-Sync's
// objective, no ½; κ, τ as in certify_pose_graph).
template <int D>
double chordal_cost(const io::PoseGraph<D>& g) {
  using Traits = PoseTraits<D>;
  const auto ms = certify_detail::measurements(g);
  double f = 0;
  for (const auto& m : ms) {
    const auto Ri = Traits::rotation_matrix(g.vertices[m.i].pose);
    const auto Rj = Traits::rotation_matrix(g.vertices[m.j].pose);
    f += m.kappa * (Rj - Ri * m.R).squaredNorm() +
         m.tau * (g.vertices[m.j].pose.t - g.vertices[m.i].pose.t - Ri * m.t).squaredNorm();
  }
  return f;
}

}  // namespace kinema::pgo
