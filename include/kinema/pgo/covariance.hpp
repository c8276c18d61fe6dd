// Marginal covariances of the poses of a pose graph at its optimum (docs/pose-graph.md,
// "Uncertainty"): the Laplace approximation of the posterior, Σ = (Jᵀ J)⁻¹ with J the Jacobian of
// the whitened residuals S r_k in the tangent of every free pose, and the marginal of a pose its
// diagonal block (Barfoot 2017, section 4.2.2; Dellaert & Kaess 2017, section 5 on marginals).
//
// The tangent is kinema's right perturbation, T = T̂ · Exp(δ), δ ~ N(0, Σ), in kinema's order
// (ρ, θ) in 3-D and (ρx, ρy, θ) in 2-D (docs/conventions.md); rows and columns of the 6×6 (3×3)
// matrix follow it. The anchors (FIX vertices, else the first vertex) are held constant, so they
// fix the gauge: their covariance is zero, and every other covariance is relative to them.
//
//   kinema::pgo::optimize_pose_graph(g, opt);                      // g at its optimum
//   kinema::pgo::CovarianceOptions co;
//   co.excluded_edges = summary.outliers;                          // a robust run: the inliers
//   auto cov = kinema::pgo::marginal_covariances(g, co);           // every pose, in g's order
//   // cov[k].id, cov[k].covariance (Eigen 6×6), cov[k].fixed
//
// J is the Jacobian of the same PoseGraphProblem the optimiser solves (pgo/solver.hpp, Ceres's
// Evaluate in the manifolds' tangent spaces): the least-squares problem of the edges kept, without
// loss functions (after a robust run pass its outliers as excluded_edges; a Huber or Cauchy run's
// down-weighted inliers are then counted at full weight). Two ways to the blocks of (JᵀJ)⁻¹:
// - CovarianceMethod::kSparseInverse (the default): a sparse LDLᵀ factorisation of H = JᵀJ
//   (Eigen's SimplicialLDLT, AMD ordering), then the entries of H⁻¹ on the sparsity pattern of L
//   by the Takahashi recursion (Takahashi, Fagan & Chen 1973; Erisman & Tinney, "On computing
//   certain elements of the inverse of a sparse matrix", CACM 1975), processed from the last
//   column back: for L unit lower triangular and S(i) the rows of column i below the diagonal,
//       Z_ji = −Σ_{k∈S(i)} L_ki Z_kj   (j ∈ S(i)),      Z_ii = 1/D_i − Σ_{k∈S(i)} L_ki Z_ki,
//   every Z_kj needed lying on the pattern already computed (S(i) is a clique of the filled
//   graph). The diagonal blocks of the poses are on that pattern. Cost Σ_i |S(i)|², far below
//   one solve per column.
// - CovarianceMethod::kCeresSparseQR: ceres::Covariance with its SPARSE_QR algorithm
//   (SuiteSparseQR), one solve with R per column: the same numbers (test_pgo_covariance.cpp
//   compares them) and, on parking-garage, about 40 times slower.
#pragma once

#include <ceres/covariance.h>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/detail/sparse_inverse.hpp"
#include "kinema/pgo/graph_types.hpp"
#include "kinema/pgo/pose_graph.hpp"
#include "kinema/pgo/solver.hpp"

namespace kinema::pgo {

enum class CovarianceMethod { kSparseInverse, kCeresSparseQR };

struct CovarianceOptions {
  std::vector<int> ids;             // the vertex ids wanted, in this order; empty: every vertex, in g's order
  std::vector<int> excluded_edges;  // edges (indices into g.edges) left out, e.g. a robust run's outliers
  CovarianceMethod method = CovarianceMethod::kSparseInverse;
  int threads = 1;  // kCeresSparseQR's column solves (kSparseInverse runs on one thread)
  // The rank test: kSparseInverse, a pivot D_i ≤ this · max_j D_j; kCeresSparseQR, Ceres's test of
  // its QR factor, |R_ii| / max |R_jj| below √(this).
  double min_reciprocal_condition_number = 1e-14;
};

template <int D>
struct PoseCovariance {
  static constexpr int kDoF = PoseTraits<D>::kDoF;
  int id = 0;
  Eigen::Matrix<double, kDoF, kDoF> covariance = Eigen::Matrix<double, kDoF, kDoF>::Zero();
  bool fixed = false;  // an anchor: held constant, covariance zero
};

// The marginal covariance of each pose asked for, at g's current values (call it at the optimum).
// Throws std::invalid_argument for an id that is not a vertex or an excluded edge index out of
// range, and std::runtime_error when the information matrix is rank-deficient (a pose that the
// edges kept do not determine).
template <int D>
std::vector<PoseCovariance<D>> marginal_covariances(const io::PoseGraph<D>& g, const CovarianceOptions& opt = {}) {
  constexpr int kDoF = PoseTraits<D>::kDoF;
  if (g.vertices.empty()) throw std::invalid_argument("covariance: the pose graph has no vertices");
  std::vector<int> wanted;
  if (opt.ids.empty()) {
    for (int k = 0; k < static_cast<int>(g.vertices.size()); ++k) wanted.push_back(k);
  } else {
    for (int id : opt.ids) {
      const auto it = g.index_of.find(id);
      if (it == g.index_of.end())
        throw std::invalid_argument("covariance: vertex id " + std::to_string(id) + " is not in the graph");
      wanted.push_back(it->second);
    }
  }
  for (int k : opt.excluded_edges)
    if (k < 0 || k >= static_cast<int>(g.edges.size()))
      throw std::invalid_argument("covariance: excluded edge " + std::to_string(k) +
                                  " is not an edge index (the graph has " + std::to_string(g.edges.size()) + " edges)");
  const io::PoseGraph<D> kept = opt.excluded_edges.empty() ? io::PoseGraph<D>{} : without_edges(g, opt.excluded_edges);
  const io::PoseGraph<D>& graph = opt.excluded_edges.empty() ? g : kept;
  require_connected(graph);  // several components: the poses of all but the anchor's are undetermined

  PoseGraphProblem<D> problem(graph);
  std::vector<char> is_anchor(graph.vertices.size(), 0);
  for (int a : anchor_indices(graph)) is_anchor[a] = 1;

  std::vector<PoseCovariance<D>> out(wanted.size());
  std::vector<std::pair<const double*, const double*>> blocks;
  for (size_t n = 0; n < wanted.size(); ++n) {
    const int k = wanted[n];
    out[n].id = graph.vertices[k].id;
    out[n].fixed = is_anchor[k] != 0;
    if (!out[n].fixed) blocks.emplace_back(problem.values()[k].data(), problem.values()[k].data());
  }
  if (blocks.empty()) return out;  // only anchors asked for

  if (opt.method == CovarianceMethod::kSparseInverse) {
    // J over the free poses, in the tangent spaces (Ceres's Evaluate; anchors left out: constant).
    std::vector<int> column(graph.vertices.size(), -1);
    std::vector<double*> free_blocks;
    for (size_t k = 0; k < graph.vertices.size(); ++k)
      if (!is_anchor[k]) {
        column[k] = kDoF * static_cast<int>(free_blocks.size());
        free_blocks.push_back(problem.values()[k].data());
      }
    ::ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = free_blocks;
    eo.apply_loss_function = false;
    eo.num_threads = opt.threads;
    ::ceres::CRSMatrix crs;
    double cost = 0;
    if (!problem.problem().Evaluate(eo, &cost, nullptr, nullptr, &crs))
      throw std::runtime_error("covariance: Ceres could not evaluate the Jacobian");
    const int cols = kDoF * static_cast<int>(free_blocks.size());
    if (crs.num_cols != cols) throw std::logic_error("covariance: the Jacobian is not in the tangent spaces");
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> J(
        crs.num_rows, crs.num_cols, static_cast<Eigen::Index>(crs.values.size()), crs.rows.data(), crs.cols.data(),
        crs.values.data());
    const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
    const covariance_detail::SparseInverse inv(H, opt.min_reciprocal_condition_number);
    for (size_t n = 0; n < wanted.size(); ++n) {
      if (out[n].fixed) continue;
      const int c0 = column[wanted[n]];
      for (int r = 0; r < kDoF; ++r)
        for (int c = 0; c <= r; ++c) out[n].covariance(r, c) = out[n].covariance(c, r) = inv.inverse(c0 + r, c0 + c);
    }
    return out;
  }

  ::ceres::Covariance::Options co;
  co.algorithm_type = ::ceres::SPARSE_QR;
  co.num_threads = opt.threads;
  co.min_reciprocal_condition_number = opt.min_reciprocal_condition_number;
  co.apply_loss_function = false;
  ::ceres::Covariance covariance(co);
  if (!covariance.Compute(blocks, &problem.problem()))
    throw std::runtime_error(
        "covariance: the information matrix of the pose graph is rank-deficient (Ceres's sparse QR found a "
        "rank below the number of free pose parameters): some pose is not determined by the edges kept");
  Eigen::Matrix<double, kDoF, kDoF, Eigen::RowMajor> block;
  for (size_t n = 0; n < wanted.size(); ++n) {
    if (out[n].fixed) continue;
    const double* x = problem.values()[wanted[n]].data();
    if (!covariance.GetCovarianceBlockInTangentSpace(x, x, block.data()))
      throw std::runtime_error("covariance: Ceres returned no block for vertex " + std::to_string(out[n].id));
    out[n].covariance = 0.5 * (block + block.transpose());  // symmetric to the last bit
  }
  return out;
}

// The text format of `kinema pgo --covariance`: '#' comment lines, then one line per pose: the
// vertex id and the k×k covariance row-major (k = 6 in 3-D, 3 in 2-D), 17 significant digits.
template <int D>
void write_covariances(std::ostream& os, const std::vector<PoseCovariance<D>>& cov) {
  constexpr int kDoF = PoseTraits<D>::kDoF;
  os << "# kinema pgo marginal covariances (" << D << "-D): id, then the " << kDoF << "x" << kDoF
     << " covariance row-major in the right-perturbation tangent T = T_opt * Exp(d), d = "
     << (D == 3 ? "(rho_x rho_y rho_z theta_x theta_y theta_z)" : "(rho_x rho_y theta)")
     << "; fixed (anchor) poses have zero covariance\n";
  char number[32];
  for (const auto& c : cov) {
    os << c.id;
    for (int r = 0; r < kDoF; ++r)
      for (int col = 0; col < kDoF; ++col) {
        std::snprintf(number, sizeof number, " %.17g", c.covariance(r, col));
        os << number;
      }
    os << '\n';
  }
}

}  // namespace kinema::pgo
