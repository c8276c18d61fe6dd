// A whole pose-graph optimisation run, as `kinema pgo` makes it (docs/pose-graph.md): checks of
// the graph, the initial values, the robust cost and the solves; one options struct in, one
// summary out. The poses of the graph are optimised in place.
//
//   kinema::io::G2oFile f = kinema::io::read_g2o("sphere2500.g2o");
//   kinema::pgo::PoseGraphOptions opt;
//   opt.robust = kinema::pgo::RobustKind::kGnc;
//   const kinema::pgo::PoseGraphSummary s = kinema::pgo::optimize_pose_graph(f.graph3, opt);
//   // s.converged, s.final_cost, s.outliers (edge indices into f.graph3.edges), ...
//
// Initial values (InitKind): chordal relaxation (pgo/chordal.hpp), or "odometry": the file's own
// vertex values, or, for a file of edges only, their composition along a spanning tree
// (pgo/spanning_tree.hpp). The anchor is the FIX vertices, else the first vertex (for a file of
// edges only: the smallest id). A graph of several connected components is an error.
//
// Robust costs (RobustKind, pgo/robust.hpp): none; huber and cauchy (one solve with Ceres's loss
// functions); gnc, graduated non-convexity with truncated least squares (Yang, Antonante,
// Tzoumas & Carlone, RA-L 2020), made of weighted least-squares solves:
//   1. w = 1 for every edge: a least-squares solve. When no edge that may be an outlier has
//      s = rᵀΩr above c² there, that is the answer (it is a minimum of the TLS cost too).
//   2. μ₀ = c²/(2 s_max − c²), s_max the largest s of the edges that may be outliers, at the
//      initial values (kinema's default; the solve of 1. then only tests for outliers and is
//      capped at check_iterations) or at the estimate of 1. (least_squares_first: Yang et al.'s
//      and GTSAM's order), from where the steps go on.
//   3. repeat: w_k = gnc_tls_weight(s_k, c², μ) (known inliers keep w = 1); solve from the last
//      estimate; stop when every weight is within weight_tolerance of 0 or 1, or when the
//      weighted cost Σ w_k s_k changed by less than cost_tolerance relative to the previous step
//      (Yang et al.'s rule, with GTSAM GncParams' default tolerances), or after max_iterations;
//      else μ ← mu_step · μ (1.4, Yang et al.).
//   4. kinema's addition: the weights are rounded (w < ½ is an outlier) and a last solve over
//      the inliers alone gives the result, which is then the least-squares optimum of the graph
//      without the outliers (not one with almost-zero weights left on them).
//   5. kinema's addition: TLS descent. An outlier whose s at that optimum is ≤ c² rejoins, an
//      inlier with s > c² leaves (either lowers ½ Σ min(s, c²)), and the inliers are solved
//      again, until no edge changes side (GNC, like any local method, can end where one edge
//      more or less would be cheaper; on M3500 with 10 % false loop closures it had rejected a
//      true one). The outliers reported are the edges left out of the last solve.
//   6. kinema's addition: deletion test. An inlier that bent the map to fit it has a small s but
//      a large deletion residual d_k (pose_graph_detail::leave_one_out_residuals: twice the drop of the
//      least-squares cost when it is left out, to first order); the inlier with the largest d_k,
//      when d_k > c², leaves, and stays out (followed by the TLS descent again) only if the TLS
//      cost went down; else its studentised form (data snooping): with the information of the
//      known inliers and of the loop closures scaled by their variance components, the inlier
//      with the largest d_k / min(1, σ̂²_(k)) (σ̂²_(k): the variance factor of the other
//      candidate inliers), when above the χ²_d quantile at 1 − snooping_level / n, leaves for
//      good if its re-solved drop passes the same test (where the information matrices are
//      conservative a false edge can bend the map for less than TLS charges) and the re-solved
//      map no longer fits it within c² at face value (else it stays in, and is not tested again:
//      a true edge with a heavy-tailed error); at most deletion_rounds edges.
//   7. kinema's addition: insertion test, the mirror of 6. for the outliers. A true edge that GNC
//      rejected while the map was bent, and that the map, settled without it, no longer fits
//      (s > c²), can still have a small insertion residual a_k (leave_one_out_residuals: twice
//      the rise of the least-squares cost when it joins, to first order); the outlier with the
//      smallest a_k, when a_k < c² · min(1, σ̂²) (σ̂²: the variance factor of the inliers; the
//      test is on the edge's studentised residual), rejoins, and stays (followed by the TLS
//      descent) only if the TLS cost went down; at most insertion_rounds edges.
//   8. kinema's addition: chordal restart. The inliers solved from their own chordal relaxation,
//      kept when their least-squares cost is not higher (Levenberg-Marquardt from a map that was
//      bent stops early on the flat tail of the minimum).
// Edges that cannot be outliers (KnownInliers): by default the odometry edges (consecutive ids),
// plus any listed in known_inlier_edges. huber and cauchy apply their loss to the same edges. The
// chordal start of a robust run is the relaxation over the known inliers (initialize_pose_graph).
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/chordal.hpp"
#include "kinema/pgo/detail/sparse_inverse.hpp"
#include "kinema/pgo/robust.hpp"
#include "kinema/pgo/solver.hpp"
#include "kinema/pgo/spanning_tree.hpp"

namespace kinema::pgo {

enum class InitKind { kChordal, kOdometry };
enum class KnownInliers { kOdometry, kNone };

inline const char* init_kind_name(InitKind k) { return k == InitKind::kChordal ? "chordal" : "odometry"; }
// The start a front end (`kinema pgo --init`, Python's PoseGraph.optimize(init=...)) names: one of
// InitKind, or "certified", the certified optimum of the chordal cost (pgo/certify.hpp,
// docs/certified-pose-graph.md), which the front end computes from the chordal start and hands to
// the ordinary solve.
struct InitChoice {
  InitKind kind = InitKind::kChordal;
  bool certified = false;
};
inline InitChoice parse_init_choice(const std::string& name) {
  if (name == "chordal") return {InitKind::kChordal, false};
  if (name == "odometry") return {InitKind::kOdometry, false};
  if (name == "certified") return {InitKind::kChordal, true};
  throw std::invalid_argument("unknown initialisation '" + name + "' (expected chordal, odometry or certified)");
}
inline const char* known_inliers_name(KnownInliers k) { return k == KnownInliers::kOdometry ? "odometry" : "none"; }
inline KnownInliers parse_known_inliers(const std::string& name) {
  if (name == "odometry") return KnownInliers::kOdometry;
  if (name == "none") return KnownInliers::kNone;
  throw std::invalid_argument("unknown known-inlier rule '" + name + "' (expected odometry or none)");
}

struct GncOptions {
  double mu_step = 1.4;            // μ ← mu_step · μ after each step (Yang et al. 2020)
  int max_iterations = 100;        // GNC steps at most (each a Levenberg-Marquardt solve)
  double cost_tolerance = 1e-5;    // stop when Σ w s changes by less than this, relative
  double weight_tolerance = 1e-4;  // stop when every weight is this close to 0 or 1
  // Both ways start with a least-squares solve over all edges; when no edge that may be an
  // outlier is above the threshold there, that is the answer. Otherwise
  // true:  the GNC steps go on from that estimate, μ₀ from its residuals (Yang et al.'s first
  //        step, and GTSAM's);
  // false (default): they start again from the initial values, μ₀ from their residuals: the
  //        least-squares estimate is bent by the outliers, and Levenberg-Marquardt (a local
  //        solver, unlike the global solvers of the paper) often cannot undo that.
  bool least_squares_first = false;
  // After the rounded solve (4. above): rounds of TLS descent at most (5. above).
  int polish_rounds = 10;
  // After the TLS descent: inliers left out by the deletion test at most (6. above; 0: no test).
  // A safety net, not a tuning knob: on parking-garage with 50 % false loop closures the test
  // ends by itself after 107 edges left out, and a cap of 100 had stopped it with 7 false edges
  // still in.
  int deletion_rounds = 500;
  // The studentised form of the deletion test: the probability, when every edge left in is an
  // inlier and the information matrices are right up to a common scale, that it leaves one out
  // (a family-wise level: each edge is tested at snooping_level / n, n the candidate inliers when
  // the test starts, with the probability 1 − snooping_level / n capped at 1 − 1e-10). 1e-5, not
  // Baarda's 1e-3: real loop closures are heavier-tailed than the Gaussian the level assumes, and
  // the false edges this test is for sit far above either limit (docs/pose-graph.md, step 6).
  double snooping_level = 1e-5;
  // Then: outliers put back by the insertion test at most (7. above; 0: no test).
  int insertion_rounds = 20;
  // Last: the inliers solved again from their chordal relaxation (8. above), kept when lower.
  bool chordal_restart = true;
  // Levenberg-Marquardt iterations at most of that first least-squares solve when it only tests
  // for outliers (least_squares_first false): without outliers it converges in a few (2 to 5 on
  // the public graphs from the chordal start); with them it crawls, and its result is dropped.
  int check_iterations = 10;
};

struct PoseGraphOptions {
  InitKind init = InitKind::kChordal;
  bool initialize = true;  // false: start from g's values as they are (the caller initialised them)
  RobustKind robust = RobustKind::kNone;
  // c, the threshold on the Mahalanobis distance √(rᵀΩr); 0: √χ²_d(inlier_probability).
  double robust_threshold = 0;
  double inlier_probability = 0.99;
  KnownInliers known_inliers = KnownInliers::kOdometry;
  std::vector<int> known_inlier_edges;  // further edges (indices into g.edges) that are never outliers
  GncOptions gnc;
  SolverOptions solver;             // Levenberg-Marquardt of every solve (max_iterations: per solve)
  std::ostream* gnc_log = nullptr;  // gnc: a line per step (μ, weighted cost, edges below ½), or nothing
};

struct PoseGraphSummary : SolveSummary {
  // SolveSummary's fields describe the whole run: initial_cost and final_cost are ½ Σ rᵀΩr over
  // all edges (the least-squares cost, outliers included) before and after; iterations,
  // successful_steps and the times add up all solves; converged/iteration_cap_reached/termination
  // are the run's.
  std::string init;  // "chordal" or "odometry" ("odometry (spanning tree)" for a file of edges only)
  double init_seconds = 0;
  RobustKind robust = RobustKind::kNone;
  double threshold_squared = 0;  // c²
  double robust_cost = 0;        // the cost minimised, at the end: ½ Σ ρ(s) (= final_cost for none)
  double inlier_cost = 0;        // ½ Σ rᵀΩr over the edges not reported as outliers
  int solves = 0;                // Levenberg-Marquardt runs
  int gnc_iterations = 0;        // GNC steps (3. above)
  double gnc_final_mu = 0;
  int polish_rounds = 0;             // TLS descent rounds that changed an edge (5. above)
  int polish_changes = 0;            // edges that changed side in them
  int deletions = 0;                 // inliers left out by the deletion test (6. above)
  int studentised_deletions = 0;     // of them, by its studentised form
  int insertions = 0;                // outliers put back by the insertion test (7. above)
  bool chordal_restart = false;      // the inliers' solve from their chordal relaxation was kept (8. above)
  int known_inliers = 0;             // edges that could not be outliers
  std::vector<int> outliers;         // indices into g.edges, ascending
  std::vector<double> edge_weights;  // gnc: the weights of the last GNC step; huber/cauchy: ρ'(s); none: 1
};

namespace pose_graph_detail {

// ρ(s) = w·s: the loss of one edge in a weighted least-squares step of GNC.
class WeightedLoss final : public ::ceres::LossFunction {
 public:
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = weight * s;
    rho[1] = weight;
    rho[2] = 0;
  }
  double weight = 1;
};

inline void accumulate(SolveSummary& total, const SolveSummary& s) {
  total.iterations += s.iterations;
  total.successful_steps += s.successful_steps;
  total.solve_seconds += s.solve_seconds;
  total.solve_cpu_seconds += s.solve_cpu_seconds;
}

// The leave-one-out residuals of the candidate edges, at the current values of the problem: with
// J the Jacobian of the whitened residuals of the edges of weight 1 (the inliers, and the edges
// that cannot be outliers), Σ = (JᵀJ)⁻¹, and e_k, J_k the whitened residual of edge k and its
// rows,
//   weight 1 (an inlier):   the deletion residual  d_k = e_kᵀ (I − J_k Σ J_kᵀ)⁻¹ e_k,
//   weight 0 (an outlier):  the insertion residual a_k = e_kᵀ (I + J_k Σ J_kᵀ)⁻¹ e_k,
// twice the drop (d_k) or the rise (a_k) of the least-squares cost when edge k is left out or
// joins and the rest is solved again, to first order (exact for linear least squares: the
// leave-one-out identities of regression diagnostics, Cook & Weisberg, "Residuals and Influence in
// Regression", 1982, section 2.2; a_k is the squared prediction residual of edge k from the
// others). The outliers' rows are not in J, nor in the pattern of its factor (a false loop
// closure joins two random poses: its rows would fill the factor in). An inlier's blocks of Σ
// (J_k touches the two poses of the edge) lie on that pattern (detail/sparse_inverse.hpp). An
// outlier's off-diagonal block in general does not: as [Σ_ii Σ_ij; Σ_ji Σ_jj] ⪯ 2 diag(Σ_ii, Σ_jj)
// (the difference is the same block matrix with Σ_ij negated, positive semidefinite too), the
// diagonal blocks alone give a lower bound on a_k, and when that bound is at least
// insertion_limit it is what the outlier gets; otherwise a_k is computed exactly, Σ J_kᵀ by
// solves with the factor. information_scale, when given, multiplies each edge's information (its
// rows and e_k by the square root): the variance components of the studentised deletion test.
// redundancy_numbers, when given, gets each edge of weight 1 (known inliers too) its redundancy
// number r_k = d − tr(J_k Σ J_kᵀ) (Baarda 1968: its share of the redundancy; they sum to the
// redundancy of the problem), the others 0. An inlier whose removal would leave a pose
// undetermined (I − J_k Σ J_kᵀ singular) gets 0, as do the edges that are not candidates; a
// singular JᵀJ gives none at all (an empty vector).
template <int D>
std::vector<double> leave_one_out_residuals(PoseGraphProblem<D>& problem, const std::vector<WeightedLoss>& weights,
                                            const std::vector<char>& candidate,
                                            double insertion_limit = std::numeric_limits<double>::infinity(),
                                            std::vector<double>* redundancy_numbers = nullptr,
                                            const std::vector<double>* information_scale = nullptr) {
  constexpr int kDoF = PoseTraits<D>::kDoF;
  using Mat = Eigen::Matrix<double, kDoF, kDoF>;
  using Vec = Eigen::Matrix<double, kDoF, 1>;
  const int m = static_cast<int>(candidate.size());
  std::vector<double*> free_blocks;
  for (auto& v : problem.values())
    if (!problem.problem().IsParameterBlockConstant(v.data())) free_blocks.push_back(v.data());
  // Every edge's rows, in the order of the edges (the columns: kDoF per free pose, in order): the
  // edges out of the problem (weight 0) go back in for the evaluation.
  std::vector<int> inactive;
  for (int k = 0; k < m; ++k)
    if (!problem.active(k)) {
      inactive.push_back(k);
      problem.set_active(k, true);
    }
  ::ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = free_blocks;
  eo.residual_blocks = problem.residual_blocks();
  eo.apply_loss_function = false;  // every edge's own rows; JᵀJ weights them below
  ::ceres::CRSMatrix crs;
  std::vector<double> r;
  double cost = 0;
  const bool evaluated = problem.problem().Evaluate(eo, &cost, &r, nullptr, &crs);
  for (int k : inactive) problem.set_active(k, false);
  if (!evaluated) return {};
  auto weight_of = [&](int k) { return candidate[k] ? weights[k].weight : 1.0; };
  auto scale_of = [&](int k) { return information_scale ? (*information_scale)[k] : 1.0; };
  // J: the rows of the edges of positive weight, edge k's times √(w_k · scale_k).
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(crs.values.size());
  for (int k = 0; k < m; ++k) {
    const double w = weight_of(k);
    if (!(w > 0)) continue;
    const double root = std::sqrt(w * scale_of(k));
    for (int row = kDoF * k; row < kDoF * (k + 1); ++row)
      for (int p = crs.rows[row]; p < crs.rows[row + 1]; ++p)
        entries.emplace_back(row, crs.cols[p], root * crs.values[p]);
  }
  Eigen::SparseMatrix<double> J(crs.num_rows, crs.num_cols);
  J.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> H = Eigen::SparseMatrix<double>(J.transpose()) * J;
  std::vector<double> out(m, 0.0);
  if (redundancy_numbers) redundancy_numbers->assign(m, 0.0);
  // e_kᵀ M⁻¹ e_k for a symmetric M, or 0 when M is not safely positive definite.
  auto quadratic = [](const Mat& M, const Vec& e) {
    const Eigen::SelfAdjointEigenSolver<Mat> eig(0.5 * (M + M.transpose()));
    if (!(eig.eigenvalues().minCoeff() > 1e-9)) return 0.0;
    const Vec u = eig.eigenvectors().transpose() * e;
    return u.dot(eig.eigenvalues().cwiseInverse().cwiseProduct(u));
  };
  try {
    const covariance_detail::SparseInverse inv(H, 1e-14);
    std::vector<int> cols;
    for (int k = 0; k < m; ++k) {
      const double w = weight_of(k);
      const bool residual_wanted = candidate[k] && (w == 1.0 || w == 0.0);
      if (!residual_wanted && !(redundancy_numbers && w == 1.0)) continue;
      const double root = std::sqrt(scale_of(k));
      cols.clear();
      for (int row = kDoF * k; row < kDoF * (k + 1); ++row)
        for (int p = crs.rows[row]; p < crs.rows[row + 1]; ++p) cols.push_back(crs.cols[p]);
      std::sort(cols.begin(), cols.end());
      cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
      const int nc = static_cast<int>(cols.size());
      Eigen::MatrixXd Jk = Eigen::MatrixXd::Zero(kDoF, nc), S(nc, nc);
      for (int row = 0; row < kDoF; ++row)
        for (int p = crs.rows[kDoF * k + row]; p < crs.rows[kDoF * k + row + 1]; ++p)
          Jk(row, std::lower_bound(cols.begin(), cols.end(), crs.cols[p]) - cols.begin()) = root * crs.values[p];
      const Vec e = root * Eigen::Map<const Vec>(r.data() + kDoF * k);
      const bool inlier = w == 1.0;
      if (inlier) {
        for (int a = 0; a < nc; ++a)
          for (int b = 0; b <= a; ++b) S(a, b) = S(b, a) = inv.inverse(cols[a], cols[b]);
        const Mat P = Jk * S * Jk.transpose();
        if (candidate[k]) out[k] = quadratic(Mat(Mat::Identity() - P), e);
        if (redundancy_numbers) (*redundancy_numbers)[k] = kDoF - P.trace();
        continue;
      }
      // An outlier: the bound from 2 diag(Σ_ii, Σ_jj) first (the columns of one pose: col / kDoF).
      for (int a = 0; a < nc; ++a)
        for (int b = 0; b <= a; ++b)
          S(a, b) = S(b, a) = cols[a] / kDoF == cols[b] / kDoF ? 2 * inv.inverse(cols[a], cols[b]) : 0.0;
      const double bound = quadratic(Mat(Mat::Identity() + Jk * S * Jk.transpose()), e);
      if (bound >= insertion_limit) {
        out[k] = bound;
        continue;
      }
      Eigen::MatrixXd JkT = Eigen::MatrixXd::Zero(crs.num_cols, kDoF);
      for (int a = 0; a < nc; ++a) JkT.row(cols[a]) = Jk.col(a).transpose();
      const Eigen::MatrixXd X = inv.solve(JkT);  // Σ J_kᵀ
      Mat P = Mat::Zero();
      for (int a = 0; a < nc; ++a) P += Jk.col(a) * X.row(cols[a]);
      out[k] = quadratic(Mat(Mat::Identity() + P), e);
    }
  } catch (const std::runtime_error&) {
    return {};
  }
  return out;
}

}  // namespace pose_graph_detail

// Sets the initial values of g (the anchor's pose stays); returns what was done: "chordal",
// "odometry" (g's values kept) or "odometry (spanning tree)" (a graph read from edges only).
// trusted (one flag per edge, or empty): the edges that cannot be outliers. The chordal
// relaxation of a robust run uses only those when they connect the graph (on a graph whose only
// known inliers are its odometry chain, that is the dead reckoning): a relaxation over all edges
// would bend under the very outliers the robust cost is there to reject. It says so in the result
// ("chordal (known inliers: N edges)").
template <int D>
std::string initialize_pose_graph(io::PoseGraph<D>& g, InitKind init, const std::vector<char>& trusted = {}) {
  require_connected(g);
  std::string what = "odometry";
  if (init == InitKind::kChordal) {
    const size_t n_trusted = static_cast<size_t>(std::count(trusted.begin(), trusted.end(), 1));
    bool done = false;
    if (!trusted.empty() && n_trusted < g.edges.size()) {
      io::PoseGraph<D> sub = g;
      sub.edges.clear();
      for (size_t k = 0; k < g.edges.size(); ++k)
        if (trusted.at(k)) sub.edges.push_back(g.edges[k]);
      if (connected_components(sub).count() == 1) {
        chordal_initialization(sub);
        g.vertices = sub.vertices;
        what = "chordal (known inliers: " + std::to_string(n_trusted) + " edges)";
        done = true;
      } else {
        what = "chordal (all edges: the known inliers do not connect the graph)";
      }
    }
    if (!done) {
      chordal_initialization(g);
      if (what == "odometry") what = "chordal";
    }
  } else if (!g.vertex_values_given) {
    spanning_tree_initialization(g);
    what = "odometry (spanning tree)";
  }
  g.vertex_values_given = true;  // from here on, the vertices hold values
  return what;
}

// Which edges are known inliers under the options (all of them when the cost is not robust).
template <int D>
std::vector<char> known_inlier_mask(const io::PoseGraph<D>& g, const PoseGraphOptions& opt) {
  const int m = static_cast<int>(g.edges.size());
  std::vector<char> known(m, opt.robust == RobustKind::kNone ? 1 : 0);
  if (opt.robust == RobustKind::kNone) return known;
  if (opt.known_inliers == KnownInliers::kOdometry)
    for (int k = 0; k < m; ++k)
      if (is_odometry_edge(g.edges[k])) known[k] = 1;
  for (int k : opt.known_inlier_edges) {
    if (k < 0 || k >= m)
      throw std::invalid_argument("known inlier edge " + std::to_string(k) + " is not an edge index (the graph has " +
                                  std::to_string(m) + " edges)");
    known[k] = 1;
  }
  return known;
}

template <int D>
PoseGraphSummary optimize_pose_graph(io::PoseGraph<D>& g, const PoseGraphOptions& opt = {}) {
  using pose_graph_detail::accumulate;
  constexpr int kDoF = PoseTraits<D>::kDoF;
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const int m = static_cast<int>(g.edges.size());
  if (g.vertices.empty()) throw std::invalid_argument("the pose graph has no vertices");
  if (!(opt.inlier_probability > 0 && opt.inlier_probability < 1))
    throw std::invalid_argument("inlier probability must be in (0, 1), got " + std::to_string(opt.inlier_probability));
  if (opt.robust_threshold < 0 || !std::isfinite(opt.robust_threshold))
    throw std::invalid_argument("robust threshold must be positive (or 0 for the default)");
  if (!(opt.gnc.mu_step > 1)) throw std::invalid_argument("GNC mu step must be > 1");
  if (!(opt.gnc.snooping_level > 0 && opt.gnc.snooping_level < 1))
    throw std::invalid_argument("GNC snooping level must be in (0, 1)");
  const std::vector<char> known = known_inlier_mask(g, opt);
  require_connected(g);

  PoseGraphSummary out;
  out.robust = opt.robust;
  out.threshold_squared = opt.robust_threshold > 0 ? opt.robust_threshold * opt.robust_threshold
                                                   : default_robust_threshold_squared(kDoF, opt.inlier_probability);
  const double c2 = out.threshold_squared;

  // ---- initial values ----
  if (opt.initialize) {
    const auto t_init = Clock::now();
    out.init = initialize_pose_graph(g, opt.init, known);
    out.init_seconds = since(t_init);
  } else {
    out.init = "given";
  }

  // ---- which edges may be outliers ----
  std::vector<char> candidate(m);
  for (int k = 0; k < m; ++k) {
    candidate[k] = known[k] ? 0 : 1;
    out.known_inliers += known[k];
  }

  // ---- the problem and its losses ----
  const auto t_setup = Clock::now();
  std::vector<pose_graph_detail::WeightedLoss> weights(opt.robust == RobustKind::kGnc ? m : 0);
  std::unique_ptr<::ceres::LossFunction> kernel;
  const double c = std::sqrt(c2);
  if (opt.robust == RobustKind::kHuber) kernel = std::make_unique<::ceres::HuberLoss>(c);
  if (opt.robust == RobustKind::kCauchy) kernel = std::make_unique<::ceres::CauchyLoss>(c);
  std::vector<::ceres::LossFunction*> losses;
  if (opt.robust != RobustKind::kNone) {
    losses.assign(m, nullptr);
    for (int k = 0; k < m; ++k)
      if (candidate[k]) losses[k] = kernel ? kernel.get() : static_cast<::ceres::LossFunction*>(&weights[k]);
  }
  PoseGraphProblem<D> problem(g, losses);
  out.setup_seconds = since(t_setup);
  out.poses = static_cast<int>(g.vertices.size());
  out.edges = m;
  out.fixed = problem.fixed();
  out.whitening = problem.whitening();
  std::vector<double> s(m);
  auto update_residuals = [&] {
    for (int k = 0; k < m; ++k) s[k] = problem.squared_residual(k);
  };
  auto least_squares_cost = [&] {
    double sum = 0;
    for (int k = 0; k < m; ++k) sum += s[k];
    return 0.5 * sum;
  };
  update_residuals();
  out.initial_cost = least_squares_cost();

  SolveSummary last;
  auto solve = [&](int max_iterations) {
    // gnc: the edges of weight 0 out of the problem (no rows, no fill-in), the others in.
    for (int k = 0; k < static_cast<int>(weights.size()); ++k)
      if (candidate[k]) problem.set_active(k, weights[k].weight > 0);
    SolverOptions so = opt.solver;
    so.max_iterations = max_iterations;
    last = problem.solve(so);
    accumulate(out, last);
    ++out.solves;
    update_residuals();
  };
  const std::vector<typename PoseTraits<D>::Storage> start = problem.values();
  // Least squares over all edges (gnc: every weight 1), or the M-estimator.
  const bool check_only = opt.robust == RobustKind::kGnc && !opt.gnc.least_squares_first;
  solve(check_only ? std::min(opt.gnc.check_iterations, opt.solver.max_iterations) : opt.solver.max_iterations);
  out.converged = last.converged;
  out.iteration_cap_reached = last.iteration_cap_reached;
  out.termination = last.termination;
  out.edge_weights.assign(m, 1.0);

  if (opt.robust == RobustKind::kHuber || opt.robust == RobustKind::kCauchy) {
    out.robust_cost = last.final_cost;
    for (int k = 0; k < m; ++k) {
      if (!candidate[k]) continue;
      double rho[3];
      kernel->Evaluate(s[k], rho);
      out.edge_weights[k] = rho[1];
      if (s[k] > c2) out.outliers.push_back(k);
    }
  } else if (opt.robust == RobustKind::kGnc) {
    auto largest_candidate_residual = [&] {
      double s_max = 0;
      for (int k = 0; k < m; ++k)
        if (candidate[k]) s_max = std::max(s_max, s[k]);
      return s_max;
    };
    double mu = gnc_tls_initial_mu(largest_candidate_residual(), c2);
    std::string gnc_stop;
    bool gnc_converged = false;
    if (!std::isfinite(mu) && !(check_only && last.iteration_cap_reached)) {
      gnc_stop = "GNC: no edge above the threshold at the least-squares optimum";
      gnc_converged = true;
    } else {
      if (!opt.gnc.least_squares_first) {
        // Back to the initial values: the steps start there, μ₀ from their residuals.
        std::copy(start.begin(), start.end(), problem.values().begin());
        update_residuals();
        mu = gnc_tls_initial_mu(largest_candidate_residual(), c2);
        if (!std::isfinite(mu)) mu = 1;  // every edge inside the threshold at the start: TLS from μ = 1
      }
      double previous = -1;
      for (int it = 0; it < opt.gnc.max_iterations; ++it) {
        for (int k = 0; k < m; ++k)
          if (candidate[k]) weights[k].weight = gnc_tls_weight(s[k], c2, mu);
        solve(opt.solver.max_iterations);
        ++out.gnc_iterations;
        out.gnc_final_mu = mu;
        // The weights at the new estimate, and the weighted cost they give.
        double weighted = 0;
        bool binary = true;
        int below_half = 0;
        for (int k = 0; k < m; ++k) {
          const double w = candidate[k] ? gnc_tls_weight(s[k], c2, mu) : 1.0;
          weighted += w * s[k];
          below_half += w < 0.5 ? 1 : 0;
          if (candidate[k] && w > opt.gnc.weight_tolerance && w < 1 - opt.gnc.weight_tolerance) binary = false;
        }
        if (opt.gnc_log) {
          if (it == 0) *opt.gnc_log << " GNC step        mu   weighted cost  w < 1/2  LM iters\n";
          char line[160];
          std::snprintf(line, sizeof line, "%9d  %9.3e  %14.7e  %7d  %8d\n", it + 1, mu, 0.5 * weighted, below_half,
                        last.iterations);
          *opt.gnc_log << line << std::flush;
        }
        if (binary) {
          gnc_stop = "GNC: weights binary";
          gnc_converged = true;
          break;
        }
        if (previous >= 0 && std::abs(weighted - previous) <= opt.gnc.cost_tolerance * std::max(previous, 1e-12)) {
          gnc_stop = "GNC: weighted cost converged";
          gnc_converged = true;
          break;
        }
        previous = weighted;
        mu *= opt.gnc.mu_step;
      }
      if (!gnc_converged)
        gnc_stop = "GNC: iteration cap (" + std::to_string(opt.gnc.max_iterations) + " steps) reached";
      // The last step's weights, rounded: a least-squares solve over the inliers.
      for (int k = 0; k < m; ++k) {
        if (!candidate[k]) continue;
        const double w = gnc_tls_weight(s[k], c2, mu);
        out.edge_weights[k] = w;
        weights[k].weight = w < 0.5 ? 0.0 : 1.0;
      }
      solve(opt.solver.max_iterations);
      // TLS descent: an outlier that fits (s ≤ c²) lowers the TLS cost by rejoining, an inlier
      // with s > c² by leaving; reclassify, solve again, until no edge changes side. Each round
      // lowers ½ Σ min(s, c²), so this ends (at most polish_rounds rounds).
      // Edges left out by the studentised deletion test (below) stay out.
      std::vector<char> snooped(m, 0);
      auto tls_descent = [&] {
        for (int round = 0; round < opt.gnc.polish_rounds; ++round) {
          int changed = 0;
          for (int k = 0; k < m; ++k) {
            if (!candidate[k] || snooped[k]) continue;
            const double w = s[k] <= c2 ? 1.0 : 0.0;
            changed += w != weights[k].weight ? 1 : 0;
            weights[k].weight = w;
          }
          if (changed == 0) break;
          ++out.polish_rounds;
          out.polish_changes += changed;
          solve(opt.solver.max_iterations);
        }
      };
      tls_descent();
      // Deletion test: an inlier that bends the map to fit it has a small s but a large deletion
      // residual (below); the one with the largest, when above c², leaves, and stays out only if
      // the TLS cost of the re-solved graph is lower.
      auto tls_cost = [&] {
        double sum = 0;
        for (int k = 0; k < m; ++k) sum += candidate[k] ? std::min(s[k], c2) : s[k];
        return 0.5 * sum;
      };
      // One change of side of edge k (weight 0 or 1), kept only if keep() holds for the re-solved
      // graph; otherwise everything is put back as it was. Returns whether it was kept.
      auto try_change = [&](int k, double weight, auto&& keep) {
        const std::vector<typename PoseTraits<D>::Storage> values = problem.values();
        const std::vector<double> s_before = s;
        const SolveSummary last_before = last;
        const double old_weight = weights[k].weight;
        weights[k].weight = weight;
        solve(opt.solver.max_iterations);
        if (keep()) return true;
        weights[k].weight = old_weight;
        std::copy(values.begin(), values.end(), problem.values().begin());
        s = s_before;
        last = last_before;
        return false;
      };
      // The leave-one-out residuals at the current estimate; current says whether they still are
      // (a change that was undone restores the estimate exactly, so the insertion test's first
      // round reuses the deletion test's last residuals: one sparse inverse fewer).
      std::vector<double> residual;
      bool current = false;
      // The insertion test's limit on a_k at the current estimate, c² · min(1, σ̂²) (below); σ̂²
      // from the inliers' Σ s and their redundancy (their residual rows less the free
      // coordinates). Negative when the inliers have no redundancy (no test).
      struct InlierFit {
        double sum = 0;       // Σ w s over the inliers (the known inliers among them), w = scale or 1
        long redundancy = 0;  // their residual rows less the free coordinates
      };
      auto inlier_fit = [&](const std::vector<double>* scale = nullptr) {
        InlierFit f;
        long rows = 0;
        for (int e = 0; e < m; ++e)
          if (!candidate[e] || weights[e].weight == 1.0) {
            f.sum += (scale ? (*scale)[e] : 1.0) * s[e];
            rows += kDoF;
          }
        f.redundancy = rows - static_cast<long>(kDoF) * (static_cast<long>(problem.values().size()) - out.fixed);
        return f;
      };
      double variance_factor = 0;
      auto insertion_limit = [&] {
        const InlierFit f = inlier_fit();
        if (f.redundancy <= 0) return -1.0;
        variance_factor = f.sum / static_cast<double>(f.redundancy);
        return c2 * std::min(1.0, variance_factor);
      };
      std::vector<double> redundancy;  // every inlier's redundancy number, with residual
      auto residuals_now = [&] {
        return pose_graph_detail::leave_one_out_residuals(problem, weights, candidate, std::max(0.0, insertion_limit()),
                                                          &redundancy);
      };
      // The studentised form of the test (data snooping: Baarda, "A testing procedure for use in
      // geodetic networks", 1968; Pope 1976): with the information of the known inliers and of
      // the loop closures each scaled by its variance component (below; the odometry often fits
      // far tighter than the loop closures, or the other way round, and one common factor would
      // make every loop closure look significant), d_k / σ̂²_(k) ~ χ²_d for an inlier under the
      // model, σ̂²_(k) the variance factor of the other candidate inliers (their Σ s over their
      // sum of redundancy numbers), and the largest over the n candidate inliers is tested at the
      // family-wise level α = GncOptions::snooping_level
      // (Bonferroni: the χ²_d quantile at 1 − α/n). Where the information matrices are
      // conservative (σ̂² < 1), a false loop closure can bend the map for less than the ½ c²
      // TLS charges for leaving it out: on parking-garage with 10 % false loop closures GNC kept
      // 37 false edges, and that map has a lower TLS cost than the outlier-free one. The
      // studentised test is on d_k / min(1, σ̂²_(k)); the edge leaves for good (the TLS descent
      // does not bring it back) when the re-solved drop of Σ w s (the scaled inliers' sum) passes
      // the same test.
      int n_inliers = 0;
      for (int e = 0; e < m; ++e) n_inliers += candidate[e] && weights[e].weight == 1.0 ? 1 : 0;
      const double snooping_limit =
          chi_square_quantile(std::min(1 - 1e-10, 1 - opt.gnc.snooping_level / std::max(1, n_inliers)), kDoF);
      std::vector<char> fits_at_face_value(m, 0);  // kept in by the studentised test (below)
      for (int round = 0; round < opt.gnc.deletion_rounds; ++round) {
        residual = residuals_now();
        current = true;
        if (residual.empty()) break;
        int k = -1;
        for (int e = 0; e < m; ++e)
          if (weights[e].weight == 1.0 && residual[e] > c2 && (k < 0 || residual[e] > residual[k])) k = e;
        const double tls_before = tls_cost();
        if (k >= 0 && try_change(k, 0.0, [&] { return tls_cost() < tls_before; })) {
          current = false;
          ++out.deletions;
          tls_descent();
          continue;
        }
        // Not lower (or no such edge): the studentised test, else stop. First the variance
        // components of the two groups, the known inliers and the candidate inliers (Förstner,
        // "Ein Verfahren zur Schätzung von Varianz- und Kovarianzkomponenten", AVN 1979):
        // σ̂²_g = Σ_g w_g s / Σ_g r, each group's information scaled by w_g ← w_g / σ̂²_g (never
        // below its face value, w_g ≥ 1), repeated until the scales settle or for
        // kVarianceIterations rounds. The group sums used below are always those of the last
        // scales and their redundancy numbers (never of the scales before).
        constexpr int kVarianceIterations = 30;
        std::vector<double> scale(m, 1.0), d = residual, r = redundancy;
        double w_known = 1, w_loop = 1, loop_sum = 0, loop_redundancy = 0;
        for (int it = 0; !d.empty(); ++it) {
          double known_sum = 0, known_redundancy = 0;
          loop_sum = loop_redundancy = 0;
          for (int e = 0; e < m; ++e) {
            if (candidate[e] && weights[e].weight != 1.0) continue;
            (candidate[e] ? loop_sum : known_sum) += scale[e] * s[e];
            (candidate[e] ? loop_redundancy : known_redundancy) += r[e];
          }
          if (it == kVarianceIterations) break;
          // (A group that fits exactly, Σ s = 0, or has no redundancy keeps its scale.)
          const double next_known =
              known_redundancy > 0 && known_sum > 0 ? std::max(1.0, w_known * known_redundancy / known_sum) : w_known;
          const double next_loop =
              loop_redundancy > 0 && loop_sum > 0 ? std::max(1.0, w_loop * loop_redundancy / loop_sum) : w_loop;
          if (std::abs(next_known / w_known - 1) < 0.01 && std::abs(next_loop / w_loop - 1) < 0.01) break;
          w_known = next_known;
          w_loop = next_loop;
          for (int e = 0; e < m; ++e) scale[e] = candidate[e] ? w_loop : w_known;
          d = pose_graph_detail::leave_one_out_residuals(problem, weights, candidate, 0.0, &r, &scale);
        }
        if (d.empty()) break;
        const double sum_before = inlier_fit(&scale).sum;
        // The flagged edges in decreasing t. One is left out for good only if the settled map no
        // longer fits it at face value either (s > c², an outlier to TLS too). A true edge between
        // distant poses, where the other inliers' residuals are smaller than their information
        // says and heavy-tailed, can have a large t and still be fitted within c² once it is out:
        // it stays in, is not tested again, and the next flagged edge is tried (the estimate is
        // restored exactly, so the scales, d and t above still hold). A false edge that bent the
        // map is far outside c² once the map is free of it.
        int j = -1;
        bool kept = false;
        for (;;) {
          j = -1;
          double largest = 0;
          for (int e = 0; e < m; ++e) {
            if (!candidate[e] || weights[e].weight != 1.0 || fits_at_face_value[e] || !(d[e] > 0)) continue;
            const double rest = loop_redundancy - r[e];
            if (!(rest > 0)) continue;
            const double others = std::max(0.0, loop_sum - scale[e] * s[e]) / rest;  // σ̂²_(k)
            if (!(others > 0)) continue;
            const double t = d[e] / std::min(1.0, others);
            if (t > snooping_limit && t > largest) {
              largest = t;
              j = e;
            }
          }
          if (j < 0) break;
          if (opt.gnc_log) {
            char line[256];
            std::snprintf(
                line, sizeof line,
                " deletion test (studentised): edge %d, s = %.4g, d = %.4g, t = %.4g, limit %.4g (information scales: "
                "known inliers %.4g, loop closures %.4g)\n",
                j, s[j], residual[j], largest, snooping_limit, w_known, w_loop);
            *opt.gnc_log << line << std::flush;
          }
          const double variance = d[j] / largest;  // min(1, σ̂²_(j))
          bool fits = false;
          double s_without = 0;
          kept = try_change(j, 0.0, [&] {
            s_without = s[j];
            fits = !(s_without > c2);
            return !fits && (sum_before - inlier_fit(&scale).sum) / variance > snooping_limit;
          });
          if (!fits) break;
          fits_at_face_value[j] = 1;
          if (opt.gnc_log) {
            char line[160];
            std::snprintf(line, sizeof line, "   kept: without it the map fits edge %d within c^2 (s = %.4g)\n", j,
                          s_without);
            *opt.gnc_log << line << std::flush;
          }
        }
        if (j < 0 || !kept) break;
        current = false;
        snooped[j] = 1;
        ++out.deletions;
        ++out.studentised_deletions;
        tls_descent();
      }
      // Insertion test: an outlier rejoins when its insertion residual a_k (twice the rise of the
      // least-squares cost, to first order) is below c² (joining then lowers the TLS cost) and
      // below c² σ̂², σ̂² the variance factor of the inliers (Σ s over the inliers divided by the
      // redundancy, their residual rows less the free coordinates): a_k / σ̂² is the edge's
      // studentised prediction residual (Cook & Weisberg 1982; Pope, "The statistics of residuals
      // and the detection of outliers", NOAA Technical Report NOS 65 NGS 1, 1976), which tests the
      // edge against the noise the inliers show rather than against their information matrices.
      // Where those are conservative (the public graphs: σ̂² of 0.02-0.03), TLS at c² alone
      // would take in a false edge that bends the map by metres for less than ½ c². The smallest
      // a_k first; kept only if the re-solved TLS cost is lower; at most insertion_rounds edges.
      for (int round = 0; round < opt.gnc.insertion_rounds; ++round) {
        const double limit = insertion_limit();
        if (limit < 0) break;
        if (!current) residual = residuals_now();
        current = false;
        if (residual.empty()) break;
        int k = -1;
        for (int e = 0; e < m; ++e)
          if (candidate[e] && !snooped[e] && weights[e].weight == 0.0 && residual[e] > 0 && residual[e] < limit &&
              (k < 0 || residual[e] < residual[k]))
            k = e;
        if (opt.gnc_log && k >= 0) {
          char line[160];
          std::snprintf(line, sizeof line, " insertion test: edge %d, a = %.4g, limit %.4g (variance factor %.4g)\n", k,
                        residual[k], limit, variance_factor);
          *opt.gnc_log << line << std::flush;
        }
        const double tls_before = tls_cost();
        if (k < 0 || !try_change(k, 1.0, [&] { return tls_cost() < tls_before; })) break;
        ++out.insertions;
        tls_descent();
      }
      // The inliers' least-squares optimum from their chordal relaxation, as a run without the
      // outliers would start: the solves above start where the last one stopped, and on the flat
      // tail of a minimum that the map reached bent (by outliers since left out) Levenberg-Marquardt
      // stops early. Kept when its least-squares cost over the inliers is not higher.
      if (opt.gnc.chordal_restart) {
        auto inlier_sum = [&] {
          double sum = 0;
          for (int k = 0; k < m; ++k)
            if (!candidate[k] || weights[k].weight == 1.0) sum += s[k];
          return sum;
        };
        io::PoseGraph<D> inliers = g;  // g still holds the initial values
        inliers.edges.clear();
        for (int k = 0; k < m; ++k)
          if (!candidate[k] || weights[k].weight == 1.0) inliers.edges.push_back(g.edges[k]);
        // Without a chordal start for the inliers (their graph no longer connects every vertex to
        // an anchor, or its systems cannot be factorised) the result stays as it is.
        bool have_start = true;
        try {
          chordal_initialization(inliers);
        } catch (const std::exception&) {
          have_start = false;
        }
        const double before = inlier_sum();
        const std::vector<typename PoseTraits<D>::Storage> values = problem.values();
        const std::vector<double> s_before = s;
        const SolveSummary last_before = last;
        if (have_start) {
          for (size_t v = 0; v < inliers.vertices.size(); ++v)
            problem.values()[v] = PoseTraits<D>::group(inliers.vertices[v].pose).storage();
          solve(opt.solver.max_iterations);
        }
        if (!have_start || !(inlier_sum() <= before)) {
          std::copy(values.begin(), values.end(), problem.values().begin());
          s = s_before;
          last = last_before;
        } else {
          out.chordal_restart = true;
        }
      }
      for (int k = 0; k < m; ++k)
        if (candidate[k] && weights[k].weight == 0.0) out.outliers.push_back(k);
    }
    out.converged = gnc_converged && last.converged;
    out.iteration_cap_reached = !gnc_converged || last.iteration_cap_reached;
    out.termination = gnc_stop + "; last solve: " + last.termination;
    double tls = 0;
    for (int k = 0; k < m; ++k) tls += candidate[k] ? std::min(s[k], c2) : s[k];
    out.robust_cost = 0.5 * tls;
  }
  out.final_cost = least_squares_cost();
  if (opt.robust == RobustKind::kNone) out.robust_cost = out.final_cost;
  {
    std::vector<char> outlier(m, 0);
    for (int k : out.outliers) outlier[k] = 1;
    double sum = 0;
    for (int k = 0; k < m; ++k)
      if (!outlier[k]) sum += s[k];
    out.inlier_cost = 0.5 * sum;
  }
  problem.write_to(g);
  return out;
}

// g without the edges listed in `outliers` (indices into g.edges), e.g. to write the graph of the
// inliers after a robust run.
template <int D>
io::PoseGraph<D> without_edges(const io::PoseGraph<D>& g, const std::vector<int>& outliers) {
  io::PoseGraph<D> out = g;
  std::vector<char> drop(g.edges.size(), 0);
  for (int k : outliers) drop.at(k) = 1;
  out.edges.clear();
  for (size_t k = 0; k < g.edges.size(); ++k)
    if (!drop[k]) out.edges.push_back(g.edges[k]);
  return out;
}

}  // namespace kinema::pgo
