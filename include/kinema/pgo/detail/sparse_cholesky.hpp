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
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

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
  // Whether CHOLMOD chose its supernodal factorisation for the last matrix analysed.
  bool supernodal() const { return m_cholmodFactor != nullptr && m_cholmodFactor->is_super; }
};
#else
using SparseLLT = Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
#endif

}  // namespace kinema::pgo::cholesky_detail
