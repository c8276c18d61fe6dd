// The entries of H⁻¹ of a sparse symmetric positive definite H on the sparsity pattern of its
// LDLᵀ factor, by the Takahashi recursion (pgo/covariance.hpp describes it): the marginal
// covariances of the poses (pgo/covariance.hpp) and the leave-one-out residuals of GNC's deletion
// and insertion tests (pgo/pose_graph.hpp) read their blocks from it.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace kinema::pgo {

namespace covariance_detail {

// The entries of H⁻¹ on the pattern of the LDLᵀ factor of P H Pᵀ (the Takahashi recursion).
class SparseInverse {
 public:
  SparseInverse(const Eigen::SparseMatrix<double>& H, double min_pivot_ratio) {
    ldlt_.compute(H);
    if (ldlt_.info() != Eigen::Success) throw std::runtime_error(rank_message());
    const Eigen::VectorXd D = ldlt_.vectorD();
    const double largest = D.size() ? D.maxCoeff() : 0.0;
    for (Eigen::Index i = 0; i < D.size(); ++i)
      if (!(D(i) > min_pivot_ratio * largest)) throw std::runtime_error(rank_message());
    const auto& L = ldlt_.matrixL().nestedExpression();  // strictly lower, rows ascending per column
    const Eigen::Index n = H.rows();
    perm_ = ldlt_.permutationP().indices();
    lp_ = L.outerIndexPtr();
    li_ = L.innerIndexPtr();
    lx_ = L.valuePtr();
    diag_.resize(n);
    z_.assign(L.nonZeros(), 0.0);
    Eigen::MatrixXd B;  // Z on S(i) × S(i), gathered once per column (symmetric: the lower half read)
    Eigen::VectorXd l, z;
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      const int begin = lp_[i], end = lp_[i + 1], s = end - begin;
      if (s > 0) {
        B.resize(s, s);
        l = Eigen::Map<const Eigen::VectorXd>(lx_ + begin, s);
        for (int a = 0; a < s; ++a) {
          const int j = li_[begin + a];
          B(a, a) = diag_[j];
          // Z_kj for the rows k > j of S(i): all in column j (S(i) is a clique of the filled graph),
          // in ascending order, so each search starts where the last one ended.
          const int* from = li_ + lp_[j];
          const int* last = li_ + lp_[j + 1];
          for (int b = a + 1; b < s; ++b) {
            const int k = li_[begin + b];
            from = std::lower_bound(from, last, k);
            if (from == last || *from != k)
              throw std::logic_error("covariance: an entry off the pattern of the factor");
            B(b, a) = z_[from - li_];
          }
        }
        z.noalias() = B.selfadjointView<Eigen::Lower>() * l;
        for (int a = 0; a < s; ++a) z_[begin + a] = -z(a);
        diag_[i] = 1.0 / D(i) + l.dot(z);
      } else {
        diag_[i] = 1.0 / D(i);
      }
    }
  }

  // (H⁻¹)_{ab} for a, b indices of H (both on the pattern: e.g. within one diagonal block of H).
  double inverse(int a, int b) const { return at(perm_(a), perm_(b)); }
  // H⁻¹ B, by the factor (for the entries of H⁻¹ off its pattern).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const { return ldlt_.solve(B); }

 private:
  static std::string rank_message() {
    return "covariance: the information matrix of the pose graph is singular or rank-deficient (a zero or "
           "negligible pivot in its LDL' factorisation): some pose is not determined by the edges kept";
  }
  // Z_kj of the permuted matrix, k and j on the computed pattern.
  double at(int k, int j) const {
    if (k == j) return diag_[k];
    if (k < j) std::swap(k, j);
    const int* first = li_ + lp_[j];
    const int* last = li_ + lp_[j + 1];
    const int* it = std::lower_bound(first, last, k);
    if (it == last || *it != k) throw std::logic_error("covariance: an entry off the pattern of the factor");
    return z_[it - li_];
  }

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  Eigen::VectorXi perm_;
  const int* lp_ = nullptr;
  const int* li_ = nullptr;
  const double* lx_ = nullptr;
  std::vector<double> diag_, z_;
};

}  // namespace covariance_detail

}  // namespace kinema::pgo
