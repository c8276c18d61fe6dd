// Pose-graph optimisation with Ceres: the g2o graph becomes a ceres::Problem with one
// RelativePose{3,2}Cost per edge (analytic Jacobians, whitened by the square root of the
// information matrix, pgo/whitening.hpp) and one SE{3,2}Manifold per vertex; the anchors (FIX
// vertices, or the first vertex) are held constant. Levenberg-Marquardt with sparse normal
// Cholesky (SuiteSparse CHOLMOD when Ceres has it).
//
// The cost is ½ Σ ‖S r‖² = ½ Σ rᵀΩr with r = Log(Z⁻¹ T_i⁻¹ T_j): GTSAM's graph.error() of the
// same BetweenFactors (whose Pose3/Pose2 Local is Logmap), which is what makes the two comparable.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/ceres/manifolds.hpp"
#include "kinema/ceres/residuals.hpp"
#include "kinema/io/g2o.hpp"
#include "kinema/pgo/graph_types.hpp"
#include "kinema/pgo/whitening.hpp"

namespace kinema::pgo {

struct SolverOptions {
  int max_iterations = 100;
  int threads = 1;
  // Stop when the relative cost decrease of a step is below this (GTSAM's LM default is 1e-5).
  double function_tolerance = 1e-5;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  // Levenberg-Marquardt starts with damping 1/radius (relative to the diagonal of JᵀJ).
  double initial_trust_region_radius = 1e12;
  std::ostream* log = nullptr;         // per-iteration lines, or nothing
  std::string* full_report = nullptr;  // Ceres's FullReport(), if wanted
};

struct SolveSummary {
  int poses = 0;
  int edges = 0;
  int fixed = 0;
  double initial_cost = 0;
  double final_cost = 0;
  int iterations = 0;  // minimiser iterations (Ceres's iteration 0 is the start, not counted)
  int successful_steps = 0;
  double solve_seconds = 0;      // ceres::Solve wall time (pre-processing, iterations)
  double solve_cpu_seconds = 0;  // the same, process CPU time (all threads; less sensitive to load)
  double setup_seconds = 0;      // whitening and building the problem
  bool converged = false;
  bool iteration_cap_reached = false;  // stopped by max_iterations (not converged)
  std::string termination;             // Ceres's message (and what cap was reached)
  WhiteningReport whitening;
};

namespace solver_detail {

template <int D>
struct CostFor;
template <>
struct CostFor<3> {
  using Cost = RelativePose3Cost;
  using Manifold = SE3Manifold;
};
template <>
struct CostFor<2> {
  using Cost = RelativePose2Cost;
  using Manifold = SE2Manifold;
};

class LogIterations final : public ::ceres::IterationCallback {
 public:
  explicit LogIterations(std::ostream& os) : os_(os) {}
  ::ceres::CallbackReturnType operator()(const ::ceres::IterationSummary& s) override {
    char line[160];
    if (s.iteration == 0) {
      os_ << " iter          cost    rel. decrease   step   time [s]\n";
      std::snprintf(line, sizeof line, "%5d  %14.7e  %14s  %5s  %9.4f\n", s.iteration, s.cost, "-", "-",
                    s.cumulative_time_in_seconds);
    } else {
      const double before = s.step_is_successful ? s.cost + s.cost_change : s.cost;
      const double rel = s.step_is_successful && before > 0 ? s.cost_change / before : 0.0;
      std::snprintf(line, sizeof line, "%5d  %14.7e  %14.6e  %5s  %9.4f\n", s.iteration, s.cost, rel,
                    s.step_is_successful ? "ok" : "rej", s.cumulative_time_in_seconds);
    }
    os_ << line << std::flush;
    return ::ceres::SOLVER_CONTINUE;
  }

 private:
  std::ostream& os_;
};

// Levenberg-Marquardt with sparse normal Cholesky on a pose-graph problem, from its current
// values: the solver fields of the summary (costs with the loss functions applied, iterations,
// times, termination); throws when Ceres fails (a numerical failure, not an iteration cap).
inline SolveSummary levenberg_marquardt(::ceres::Problem& problem, const SolverOptions& opt) {
  ::ceres::Solver::Options so;
  so.minimizer_type = ::ceres::TRUST_REGION;
  so.trust_region_strategy_type = ::ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ::ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.num_threads = opt.threads;
  so.function_tolerance = opt.function_tolerance;
  so.gradient_tolerance = opt.gradient_tolerance;
  so.parameter_tolerance = opt.parameter_tolerance;
  so.initial_trust_region_radius = opt.initial_trust_region_radius;
  so.logging_type = ::ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  std::unique_ptr<solver_detail::LogIterations> cb;
  if (opt.log) {
    cb = std::make_unique<solver_detail::LogIterations>(*opt.log);
    so.callbacks.push_back(cb.get());
  }
  SolveSummary out;
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  ::ceres::Solver::Summary summary;
  ::ceres::Solve(so, &problem, &summary);
  const std::clock_t c2 = std::clock();
  const auto t2 = std::chrono::steady_clock::now();
  out.solve_cpu_seconds = static_cast<double>(c2 - c1) / CLOCKS_PER_SEC;
  out.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
  if (opt.full_report) *opt.full_report = summary.FullReport();
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  out.successful_steps = summary.num_successful_steps;
  out.converged = summary.termination_type == ::ceres::CONVERGENCE;
  out.iteration_cap_reached = summary.termination_type == ::ceres::NO_CONVERGENCE;
  out.termination = out.iteration_cap_reached ? "iteration cap (" + std::to_string(opt.max_iterations) +
                                                    " Levenberg-Marquardt iterations) reached: " + summary.message
                                              : summary.message;
  if (summary.termination_type == ::ceres::FAILURE)
    throw std::runtime_error("pose-graph optimisation failed: " + summary.message);
  return out;
}

}  // namespace solver_detail

// A pose graph as a ceres::Problem: the vertex values (in kinema's storage), one residual block
// per edge (each with its loss function or none) and the anchors held constant. Solving it several
// times from where the last solve stopped (the steps of GNC, pgo/pose_graph.hpp) reuses the
// problem. An edge can be taken out of the problem and put back (set_active): a robust run takes
// out the edges of weight 0, whose rows would otherwise stay in the structure of JᵀJ and fill its
// Cholesky factor in (a false loop closure joins two random poses). Not copyable: Ceres holds
// pointers into it.
template <int D>
class PoseGraphProblem {
 public:
  using Traits = PoseTraits<D>;
  using Storage = typename Traits::Storage;
  static constexpr int kAmbient = Traits::kAmbient, kDoF = Traits::kDoF;

  // losses: empty, or one per edge (nullptr: plain least squares); not owned, they must outlive
  // the problem.
  explicit PoseGraphProblem(const io::PoseGraph<D>& g, const std::vector<::ceres::LossFunction*>& losses = {})
      : problem_(problem_options()), losses_(losses) {
    if (!losses.empty() && losses.size() != g.edges.size())
      throw std::invalid_argument("PoseGraphProblem: one loss function per edge, or none");
    x_.resize(g.vertices.size());
    for (size_t k = 0; k < g.vertices.size(); ++k) x_[k] = Traits::group(g.vertices[k].pose).storage();
    for (auto& xk : x_) problem_.AddParameterBlock(xk.data(), kAmbient, &manifold_);
    const size_t m = g.edges.size();
    costs_.reserve(m);
    ends_.reserve(m);
    blocks_.assign(m, nullptr);
    for (size_t k = 0; k < m; ++k) {
      const auto& e = g.edges[k];
      const Eigen::Matrix<double, kDoF, kDoF> S = sqrt_information<kDoF>(e.information, &whitening_);
      costs_.push_back(std::make_unique<Cost>(Traits::group(e.measurement), S));
      ends_.push_back({g.index_of.at(e.from), g.index_of.at(e.to)});
      set_active(static_cast<int>(k), true);
    }
    for (int a : anchor_indices(g)) {
      problem_.SetParameterBlockConstant(x_[a].data());
      ++fixed_;
    }
  }
  PoseGraphProblem(const PoseGraphProblem&) = delete;
  PoseGraphProblem& operator=(const PoseGraphProblem&) = delete;

  // Levenberg-Marquardt from the current values, over the active edges. Fills the solver fields
  // of the summary (costs with the loss functions applied, iterations, times, termination);
  // throws when Ceres fails (a numerical failure, not an iteration cap).
  SolveSummary solve(const SolverOptions& opt) {
    SolveSummary out = solver_detail::levenberg_marquardt(problem_, opt);
    out.poses = static_cast<int>(x_.size());
    out.edges = static_cast<int>(blocks_.size());
    out.fixed = fixed_;
    out.whitening = whitening_;
    return out;
  }

  // Puts edge k into the problem (active) or takes it out; every edge starts active.
  void set_active(int k, bool active) {
    if (active == (blocks_.at(k) != nullptr)) return;
    if (active) {
      blocks_[k] = problem_.AddResidualBlock(costs_[k].get(), losses_.empty() ? nullptr : losses_[k],
                                             x_[ends_[k][0]].data(), x_[ends_[k][1]].data());
    } else {
      problem_.RemoveResidualBlock(blocks_[k]);
      blocks_[k] = nullptr;
    }
  }
  bool active(int k) const { return blocks_.at(k) != nullptr; }

  // s = rᵀΩr = ‖S r‖² of edge k at the current values (no loss function applied), active or not.
  double squared_residual(int k) const {
    const double* parameters[2] = {x_[ends_.at(k)[0]].data(), x_[ends_[k][1]].data()};
    Eigen::Matrix<double, kDoF, 1> r;
    if (!costs_[k]->Evaluate(parameters, r.data(), nullptr))
      throw std::runtime_error("pose graph: the residual of edge " + std::to_string(k) + " cannot be evaluated");
    return r.squaredNorm();
  }

  void write_to(io::PoseGraph<D>& g) const {
    for (size_t k = 0; k < g.vertices.size(); ++k)
      g.vertices[k].pose = Traits::pose(Traits::Group::from_storage_unchecked(x_[k]));
  }

  ::ceres::Problem& problem() { return problem_; }
  std::vector<Storage>& values() { return x_; }  // per vertex, in the order of g.vertices
  // Per edge, in the order of g.edges: its residual block, nullptr while the edge is not active.
  // (Ceres's own order of the blocks changes as edges leave and return: Evaluate must be given
  // these.)
  const std::vector<::ceres::ResidualBlockId>& residual_blocks() const { return blocks_; }
  const WhiteningReport& whitening() const { return whitening_; }
  int fixed() const { return fixed_; }

 private:
  using Cost = typename solver_detail::CostFor<D>::Cost;
  using Manifold = typename solver_detail::CostFor<D>::Manifold;
  static ::ceres::Problem::Options problem_options() {
    ::ceres::Problem::Options po;
    po.manifold_ownership = ::ceres::DO_NOT_TAKE_OWNERSHIP;
    po.cost_function_ownership = ::ceres::DO_NOT_TAKE_OWNERSHIP;  // costs_ owns them
    po.loss_function_ownership = ::ceres::DO_NOT_TAKE_OWNERSHIP;
    po.enable_fast_removal = true;  // set_active: removal in constant time
    return po;
  }

  Manifold manifold_;  // before problem_: Ceres refers to it until the problem is destroyed
  std::vector<Storage> x_;
  std::vector<std::unique_ptr<Cost>> costs_;  // before problem_, which refers to them
  ::ceres::Problem problem_;
  std::vector<::ceres::LossFunction*> losses_;
  std::vector<std::array<int, 2>> ends_;  // the vertex indices of each edge
  std::vector<::ceres::ResidualBlockId> blocks_;
  WhiteningReport whitening_;
  int fixed_ = 0;
};

// Optimises the vertex poses of g in place (plain least squares from g's values; the options of
// a whole run, robust costs and initialisation among them, are pgo/pose_graph.hpp's).
template <int D>
SolveSummary optimize(io::PoseGraph<D>& g, const SolverOptions& opt = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  PoseGraphProblem<D> p(g);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SolveSummary out = p.solve(opt);
  out.setup_seconds = setup;
  p.write_to(g);
  return out;
}

// ½ Σ rᵀΩr of the graph's current vertex values (the same number Ceres and GTSAM report).
template <int D>
double graph_cost(const io::PoseGraph<D>& g) {
  using Traits = PoseTraits<D>;
  double cost = 0;
  for (const auto& e : g.edges) {
    const auto Ti = Traits::group(g.vertices[g.index_of.at(e.from)].pose);
    const auto Tj = Traits::group(g.vertices[g.index_of.at(e.to)].pose);
    const auto r = (Traits::group(e.measurement).inverse() * Ti.inverse() * Tj).log();
    cost += 0.5 * r.dot(e.information * r);
  }
  return cost;
}

}  // namespace kinema::pgo
