// The lifted SE-Sync cost as Ceres residual blocks (docs/certified-pose-graph.md). With Y_i ∈
// St(d, r) (r×d, column-major) and t_i ∈ ℝ^r, edge i→j with measurement (R̃, t̃) and weights
// κ, τ contributes
//     κ ‖Y_j − Y_i R̃‖²_F  and  τ ‖t_j − t_i − Y_i t̃‖²
// (Rosen, Carlone, Bandeira & Leonard, "SE-Sync", IJRR 2019: the objective of the maximum-
// likelihood problem with R_i replaced by Y_i), the residuals √κ (Y_j − Y_i R̃) (r·d entries) and
// √τ (t_j − t_i − Y_i t̃) (r entries), stacked in one residual block per edge. Ceres minimises
// ½ Σ ‖residual‖², half of SE-Sync's cost.
// Analytic Jacobians: vec(Y_i R̃) = (R̃ᵀ ⊗ I_r) vec(Y_i), vec(Y_i t̃) = (t̃ᵀ ⊗ I_r) vec(Y_i).
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cmath>

namespace kinema::pgo::certify_detail {

// Edge i→j's residual [√κ vec(Y_j − Y_i R̃); √τ (t_j − t_i − Y_i t̃)] (r·d + r entries) over the
// parameter blocks x_i = [vec(Y_i); t_i] and x_j = [vec(Y_j); t_j] (r·d + r doubles each): one
// block per edge and one per vertex, so that Ceres's per-block work (the Jacobian's block
// structure, its products JᵀJ, the manifold's steps) is over 2 blocks per edge, not 5.
class LiftedEdgeCost final : public ::ceres::CostFunction {
 public:
  LiftedEdgeCost(const Eigen::MatrixXd& R, const Eigen::VectorXd& t, double kappa, double tau, int r)
      : R_(R), t_(t), wr_(std::sqrt(kappa)), wt_(std::sqrt(tau)), r_(r) {
    const int d = static_cast<int>(R.rows()), size = r * d + r;
    set_num_residuals(size);
    mutable_parameter_block_sizes()->push_back(size);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const int d = static_cast<int>(R_.rows()), rd = r_ * d, size = rd + r_;
    const Eigen::Map<const Eigen::MatrixXd> Yi(p[0], r_, d), Yj(p[1], r_, d);
    const Eigen::Map<const Eigen::VectorXd> ti(p[0] + rd, r_), tj(p[1] + rd, r_);
    Eigen::Map<Eigen::MatrixXd>(residuals, r_, d) = wr_ * (Yj - Yi * R_);
    Eigen::Map<Eigen::VectorXd>(residuals + rd, r_) = wt_ * (tj - ti - Yi * t_);
    if (jacobians == nullptr) return true;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians[0] != nullptr) {
      Eigen::Map<RowMajor> J(jacobians[0], size, size);
      J.setZero();
      for (int l = 0; l < d; ++l)                                                   // column l of Y_i
        for (int a = 0; a < r_; ++a) {                                              // row a
          for (int k = 0; k < d; ++k) J(k * r_ + a, l * r_ + a) = -wr_ * R_(l, k);  // residual column k
          J(rd + a, l * r_ + a) = -wt_ * t_(l);
        }
      for (int a = 0; a < r_; ++a) J(rd + a, rd + a) = -wt_;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<RowMajor> J(jacobians[1], size, size);
      J.setZero();
      for (int c = 0; c < rd; ++c) J(c, c) = wr_;
      for (int a = 0; a < r_; ++a) J(rd + a, rd + a) = wt_;
    }
    return true;
  }

 private:
  Eigen::MatrixXd R_;
  Eigen::VectorXd t_;
  double wr_, wt_;
  int r_;
};

}  // namespace kinema::pgo::certify_detail
