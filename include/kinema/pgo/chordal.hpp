// Chordal initialisation of a pose graph (Carlone, Tron, Daniilidis & Dellaert, "Initialization
// techniques for 3D SLAM: a survey on rotation estimation and its use in pose graph
// optimization", ICRA 2015, section IV-B and the translation step of section V).
//
// 1. Rotations. Each edge i→j with measured rotation Z_ij asks R_j = R_i Z_ij. Relaxing SO(d)
//    to all d×d matrices gives the linear least-squares problem
//        min Σ w_ij ‖R_j − R_i Z_ij‖²_F ,  the anchors' rotations held at their given values.
//    Row k of the equation reads x_jᵀ = Z_ijᵀ x_iᵀ with x the k-th row of R: the d rows decouple
//    into one sparse system with d right-hand sides, of size d·(n − anchors). Its normal
//    equations H U = B are solved by sparse Cholesky (detail/sparse_cholesky.hpp), and each estimate
//    is projected to the nearest rotation (SVD with det fixed to +1).
// 2. Translations. With the rotations fixed, t_j − t_i = R_i t_ij is linear; with isotropic edge
//    weights its normal matrix is the weighted graph Laplacian (⊗ I_d), solved the same way.
// The weights are w_ij = tr(Ω_rot)/dim_rot and tr(Ω_trans)/d of the edge's information matrix
// (the chordal cost is isotropic). Vertices not connected to an anchor make the problem
// singular: that is reported as an error naming a vertex.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/detail/sparse_cholesky.hpp"
#include "kinema/pgo/graph_types.hpp"

namespace kinema::pgo {

template <int D>
Eigen::Matrix<double, D, D> project_to_rotation_matrix(const Eigen::Matrix<double, D, D>& M) {
  Eigen::JacobiSVD<Eigen::Matrix<double, D, D>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, D, D> S = Eigen::Matrix<double, D, D>::Identity();
  S(D - 1, D - 1) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

namespace chordal_detail {
// Throws when a vertex cannot be reached from an anchor.
template <int D>
void check_connected(const io::PoseGraph<D>& g, const std::vector<int>& anchors) {
  const int n = static_cast<int>(g.vertices.size());
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : g.edges) {
    const int i = g.index_of.at(e.from), j = g.index_of.at(e.to);
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  std::vector<char> seen(n, 0);
  std::queue<int> q;
  for (int a : anchors) {
    seen[a] = 1;
    q.push(a);
  }
  while (!q.empty()) {
    const int v = q.front();
    q.pop();
    for (int w : adj[v])
      if (!seen[w]) {
        seen[w] = 1;
        q.push(w);
      }
  }
  for (int v = 0; v < n; ++v)
    if (!seen[v])
      throw std::invalid_argument("chordal initialisation: vertex " + std::to_string(g.vertices[v].id) +
                                  " is not connected to the anchor vertex " +
                                  std::to_string(g.vertices[anchors.at(0)].id) +
                                  " by any chain of edges; the graph has several components");
}

// The unknowns' numbering: −1 for the anchors, 0, 1, … for the other vertices in order; m their
// count.
inline std::vector<int> number_unknowns(int n, const std::vector<int>& anchors, int& m) {
  std::vector<int> unknown(n, 0);
  for (int a : anchors) unknown[a] = -1;
  m = 0;
  for (int v = 0; v < n; ++v)
    if (unknown[v] == 0) unknown[v] = m++;
  return unknown;
}
}  // namespace chordal_detail

// Step 1 alone: the chordal estimate of every vertex's rotation (the anchors' as given), in the
// order of g.vertices. The certified solve (pgo/certify.hpp) starts from these and needs no
// translations.
template <int D>
std::vector<Eigen::Matrix<double, D, D>> chordal_rotations(const io::PoseGraph<D>& g) {
  using Traits = PoseTraits<D>;
  using MatD = Eigen::Matrix<double, D, D>;
  constexpr int kRotDoF = D == 3 ? 3 : 1;
  const int n = static_cast<int>(g.vertices.size());
  std::vector<MatD> R(n);
  for (int v = 0; v < n; ++v) R[v] = Traits::rotation_matrix(g.vertices[v].pose);
  const std::vector<int> anchors = anchor_indices(g);
  if (anchors.empty()) return R;
  chordal_detail::check_connected(g, anchors);
  int m = 0;
  const std::vector<int> unknown = chordal_detail::number_unknowns(n, anchors, m);
  if (m == 0) return R;

  // H U = B, U is (D·m)×D, column k = the k-th rows of all unknown R_i
  {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(g.edges.size() * 4 * D * D);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(D * m, D);
    auto add_block = [&](int bi, int bj, const MatD& M) {
      for (int r = 0; r < D; ++r)
        for (int c = 0; c < D; ++c)
          if (M(r, c) != 0.0) trip.emplace_back(D * bi + r, D * bj + c, M(r, c));
    };
    for (const auto& e : g.edges) {
      const int i = g.index_of.at(e.from), j = g.index_of.at(e.to);
      const MatD Z = Traits::rotation_matrix(e.measurement);
      const double w = e.information.template bottomRightCorner<kRotDoF, kRotDoF>().trace() / kRotDoF;
      if (!(w > 0)) continue;
      const int ui = unknown[i], uj = unknown[j];
      // Residual per row: u_j − Zᵀ u_i, with u = (row of R)ᵀ.
      if (ui >= 0) add_block(ui, ui, w * MatD::Identity());  // (Zᵀ)ᵀ Zᵀ = I
      if (uj >= 0) add_block(uj, uj, w * MatD::Identity());
      if (ui >= 0 && uj >= 0) {
        add_block(ui, uj, -w * Z);
        add_block(uj, ui, -w * Z.transpose());
      } else if (ui >= 0) {  // j known: −Z (u_j − Zᵀ u_i) → b_i += w Z u_j
        B.template middleRows<D>(D * ui) += w * Z * R[j].transpose();
      } else if (uj >= 0) {  // i known: b_j += w Zᵀ u_i
        B.template middleRows<D>(D * uj) += w * Z.transpose() * R[i].transpose();
      }
    }
    Eigen::SparseMatrix<double> H(D * m, D * m);
    H.setFromTriplets(trip.begin(), trip.end());
    // H's elimination order from AMD on the unknowns' graph, D rows per unknown
    // (detail/sparse_cholesky.hpp).
    std::vector<Eigen::Triplet<double>> links;
    links.reserve(trip.size());
    for (const auto& t : trip)
      if (t.row() / D >= t.col() / D) links.emplace_back(t.row() / D, t.col() / D, 1.0);
    Eigen::SparseMatrix<double> pattern(m, m);
    pattern.setFromTriplets(links.begin(), links.end());
    std::vector<int> order;
    order.reserve(D * m);
    for (const int u : cholesky_detail::fill_reducing_order(pattern))
      for (int r = 0; r < D; ++r) order.push_back(D * u + r);
    cholesky_detail::SparseLLT solver;
    solver.analyzePattern(H, order);
    solver.factorize(H);
    if (solver.info() != Eigen::Success)
      throw std::runtime_error("chordal initialisation: the rotation system could not be factorised");
    const Eigen::MatrixXd U = solver.solve(B);
    for (int v = 0; v < n; ++v)
      if (unknown[v] >= 0) {
        const MatD rows = U.template middleRows<D>(D * unknown[v]);  // column k = row k of R
        R[v] = project_to_rotation_matrix<D>(rows.transpose());
      }
  }
  return R;
}

// Replaces every non-anchor vertex pose of g by its chordal estimate.
template <int D>
void chordal_initialization(io::PoseGraph<D>& g) {
  using Traits = PoseTraits<D>;
  using VecD = Eigen::Matrix<double, D, 1>;
  const int n = static_cast<int>(g.vertices.size());
  const std::vector<int> anchors = anchor_indices(g);
  if (anchors.empty()) return;
  int m = 0;
  const std::vector<int> unknown = chordal_detail::number_unknowns(n, anchors, m);
  if (m == 0) return;
  const auto R = chordal_rotations(g);  // step 1 (and the connectivity check)

  // ---- translations: weighted Laplacian L T = C, one column per coordinate ----
  std::vector<VecD> t(n);
  for (int v = 0; v < n; ++v) t[v] = g.vertices[v].pose.t;
  {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(g.edges.size() * 4);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m, D);
    for (const auto& e : g.edges) {
      const int i = g.index_of.at(e.from), j = g.index_of.at(e.to);
      const double w = e.information.template topLeftCorner<D, D>().trace() / D;
      if (!(w > 0)) continue;
      const VecD c = R[i] * e.measurement.t;  // t_j − t_i = R_i t_ij
      const int ui = unknown[i], uj = unknown[j];
      if (ui >= 0) {
        trip.emplace_back(ui, ui, w);
        C.row(ui) -= w * c.transpose();
        if (uj < 0) C.row(ui) += w * t[j].transpose();
      }
      if (uj >= 0) {
        trip.emplace_back(uj, uj, w);
        C.row(uj) += w * c.transpose();
        if (ui < 0) C.row(uj) += w * t[i].transpose();
      }
      if (ui >= 0 && uj >= 0) {
        trip.emplace_back(ui, uj, -w);
        trip.emplace_back(uj, ui, -w);
      }
    }
    Eigen::SparseMatrix<double> L(m, m);
    L.setFromTriplets(trip.begin(), trip.end());
    const cholesky_detail::SparseLLT solver(L);
    if (solver.info() != Eigen::Success)
      throw std::runtime_error("chordal initialisation: the translation system could not be factorised");
    const Eigen::MatrixXd T = solver.solve(C);
    for (int v = 0; v < n; ++v)
      if (unknown[v] >= 0) t[v] = T.row(unknown[v]).transpose();
  }

  for (int v = 0; v < n; ++v) {
    if (unknown[v] < 0) continue;
    Traits::set_rotation(g.vertices[v].pose, R[v]);
    g.vertices[v].pose.t = t[v];
  }
}

}  // namespace kinema::pgo
