// The sparse Cholesky factorisation LLᵀ of the pose-graph solvers' own positive definite systems
// (the chordal initialisation, the certified solve's Newton steps, its translation Laplacian and
// its certificate): CHOLMOD where the program links it (KINEMA_HAVE_CHOLMOD), else Eigen's
// simplicial LLᵀ. Both report a matrix that is not positive definite by info() != Success, which
// the certificate relies on (docs/certified-pose-graph.md).
//
// CHOLMOD chooses per matrix, after its symbolic analysis, between its simplicial (column by
// column) and its supernodal (dense BLAS blocks) factorisation: supernodal when the flop count
// per nonzero of L is at least `supernodal_switch`. Measured on the shared graphs' Newton systems
// (docs/certified-pose-graph.md, "Sparse Cholesky"), simplicial is the faster below about 60 flops
// per nonzero (intel 17, M3500 43, parking-garage 61: 1.5-4.5x) and supernodal above about 100
// (smallGrid3D 111: 1.3x, sphere2500 250: 2.5x); CHOLMOD's own default switch is 40, so it is
// raised to 80. The factorisation is LLᵀ in both (final_ll): CHOLMOD's simplicial LDLᵀ, its
// default, does not stop at every indefinite matrix.
//
// The certified solve's systems (its translation Laplacian, its Newton systems, its certificate)
// all have the pose graph's node pattern with blocks of a few scalars per node. Their
// fill-reducing order is computed once, by AMD on the n-node graph (fill_reducing_order), and
// expanded to each matrix's scalars (analyzePattern with an order): CHOLMOD's own AMD of each
// matrix's scalar pattern, several times the size, is then not run (Ceres orders its Jacobian's
// blocks the same way).
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <numeric>
#include <vector>

#ifdef KINEMA_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace kinema::pgo::cholesky_detail {

#ifdef KINEMA_HAVE_CHOLMOD
class SparseLLT : public Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  SparseLLT() {
    setMode(Eigen::CholmodAuto);
    cholmod().final_asis = 0;   // the factor in the form the two settings below ask for:
    cholmod().final_ll = 1;     // LLᵀ when simplicial too, failing at a pivot that is not positive
    cholmod().final_super = 1;  // and a supernodal factor kept supernodal
    cholmod().supernodal_switch = 80;
    cholmod().print = 0;  // "not positive definite" is an answer here, not a warning
  }
  explicit SparseLLT(const Eigen::SparseMatrix<double>& A) : SparseLLT() { compute(A); }
  using CholmodDecomposition::analyzePattern;
  // The symbolic analysis in a given elimination order (order[k]: the column eliminated k-th),
  // instead of CHOLMOD's own ordering of A; CHOLMOD's own where `order` is not a permutation of
  // A's columns.
  void analyzePattern(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order) {
    std::vector<char> seen(order.size(), 0);
    bool permutation = static_cast<Eigen::Index>(order.size()) == A.cols();
    for (size_t k = 0; permutation && k < order.size(); ++k) {
      const int c = order[k];
      permutation = c >= 0 && c < static_cast<int>(order.size()) && !seen[c];
      if (permutation) seen[c] = 1;
    }
    if (!permutation) return analyzePattern(A);
    if (m_cholmodFactor != nullptr) {
      cholmod_free_factor(&m_cholmodFactor, &cholmod());
      m_cholmodFactor = nullptr;
    }
    cholmod_sparse a = Eigen::viewAsCholmod(A.selfadjointView<Eigen::Lower>());
    const int nmethods = cholmod().nmethods, ordering = cholmod().method[0].ordering;
    cholmod().nmethods = 1;  // the given order alone (with 0, CHOLMOD would also try AMD)
    cholmod().method[0].ordering = CHOLMOD_GIVEN;
    std::vector<int> perm = order;  // CHOLMOD takes a non-const pointer
    m_cholmodFactor = cholmod_analyze_p(&a, perm.data(), nullptr, 0, &cholmod());
    cholmod().nmethods = nmethods;
    cholmod().method[0].ordering = ordering;
    if (m_cholmodFactor == nullptr) return analyzePattern(A);
    m_isInitialized = true;
    m_info = Eigen::Success;
    m_analysisIsOk = true;
    m_factorizationIsOk = false;
  }
  // Whether CHOLMOD chose its supernodal factorisation for the last matrix analysed.
  bool supernodal() const { return m_cholmodFactor != nullptr && m_cholmodFactor->is_super; }
};

// AMD's elimination order of a symmetric pattern (its lower triangle read; Amestoy, Davis & Duff,
// "An approximate minimum degree ordering algorithm", SIAM J. Matrix Anal. Appl. 1996): order[k]
// is the node eliminated k-th. The identity where AMD fails.
inline std::vector<int> fill_reducing_order(const Eigen::SparseMatrix<double>& pattern) {
  std::vector<int> order(static_cast<size_t>(pattern.rows()));
  std::iota(order.begin(), order.end(), 0);
  if (pattern.rows() < 2) return order;
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  cholmod_sparse a = Eigen::viewAsCholmod(pattern.selfadjointView<Eigen::Lower>());
  std::vector<int> perm(order.size());
  if (cholmod_amd(&a, nullptr, 0, perm.data(), &common)) order = perm;
  cholmod_finish(&common);
  return order;
}
#else
// Eigen's simplicial LLᵀ orders each matrix itself (AMD): a given order is not used.
class SparseLLT : public Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  SparseLLT() = default;
  explicit SparseLLT(const Eigen::SparseMatrix<double>& A) { compute(A); }
  using SimplicialLLT::analyzePattern;
  void analyzePattern(const Eigen::SparseMatrix<double>& A, const std::vector<int>& /*order*/) { analyzePattern(A); }
};
inline std::vector<int> fill_reducing_order(const Eigen::SparseMatrix<double>& pattern) {
  std::vector<int> order(static_cast<size_t>(pattern.rows()));
  std::iota(order.begin(), order.end(), 0);
  return order;
}
#endif

}  // namespace kinema::pgo::cholesky_detail
