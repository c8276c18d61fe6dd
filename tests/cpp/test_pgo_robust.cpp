// Robust pose-graph optimisation and graphs as they come (pgo/pose_graph.hpp, pgo/robust.hpp,
// pgo/spanning_tree.hpp): the χ² quantile, the GNC-TLS weights, GNC with no outliers (the
// least-squares optimum) and with injected false loop closures (the outlier-free optimum),
// Huber/Cauchy, files of edges only, connected components and iteration caps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/pose_graph.hpp"
#include "kinema/pgo/synthetic.hpp"
#include "test_support.hpp"

using namespace kinema;

namespace {

// Levenberg-Marquardt to the bottom of the valley, so that two optima can be compared tightly.
pgo::PoseGraphOptions tight(pgo::RobustKind robust = pgo::RobustKind::kNone) {
  pgo::PoseGraphOptions o;
  o.robust = robust;
  o.solver.function_tolerance = 1e-14;
  o.solver.parameter_tolerance = 1e-14;
  o.solver.gradient_tolerance = 1e-14;
  return o;
}

// The largest s = rᵀΩr over the loop closures of g at its current values.
double largest_loop_closure_residual(const io::PoseGraph<3>& g) {
  const pgo::PoseGraphProblem<3> p(g);
  double s = 0;
  for (int k = 0; k < static_cast<int>(g.edges.size()); ++k)
    if (!pgo::is_odometry_edge(g.edges[k])) s = std::max(s, p.squared_residual(k));
  return s;
}

// The sphere with information matrices that claim twice the standard deviation of its noise:
// conservative, as those of the public data sets are (sphere2500's optimum has ½ Σ rᵀΩr = 676 for
// 14700 degrees of freedom), so that the outlier-free optimum is also what truncated least
// squares prefers. (With information matrices exactly those of the noise, the 1 % tail of the
// χ² distribution is rejected as it should be, and the TLS optimum is not the least-squares one.)
io::PoseGraph<3> conservative_sphere(const pgo::SphereOptions& o) {
  auto g = pgo::make_sphere_graph(o).graph;
  for (auto& e : g.edges) e.information *= 0.25;
  return g;
}

pgo::SphereOptions small_sphere() {
  pgo::SphereOptions o;
  o.rings = 6;
  o.per_ring = 16;
  o.radius = 10;
  return o;
}
// A smaller one, 4 rings of 12 poses, for the studentised deletion tests.
pgo::SphereOptions four_ring_sphere() {
  pgo::SphereOptions o = small_sphere();
  o.rings = 4;
  o.per_ring = 12;
  return o;
}

// Largest |Δt| and rotation angle between the poses of two graphs with the same vertices.
template <int D>
std::pair<double, double> max_pose_difference(const io::PoseGraph<D>& a, const io::PoseGraph<D>& b) {
  double dt = 0, dr = 0;
  for (size_t k = 0; k < a.vertices.size(); ++k) {
    const auto Ta = pgo::PoseTraits<D>::group(a.vertices[k].pose), Tb = pgo::PoseTraits<D>::group(b.vertices[k].pose);
    dt = std::max(dt, (Ta.translation() - Tb.translation()).norm());
    dr = std::max(dr, (Ta.rotation().inverse() * Tb.rotation()).log().norm());
  }
  return {dt, dr};
}

// Appends `count` false loop closures to g: random vertex pairs (|j − i| > 1), uniformly random
// relative poses (translation in a cube of side 2·radius), the information of the first loop
// closure. Returns their edge indices.
std::vector<int> add_false_loop_closures(io::PoseGraph<3>& g, int count, double radius, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(g.vertices.size()) - 1);
  std::uniform_real_distribution<double> coord(-radius, radius);
  std::normal_distribution<double> gauss(0, 1);
  const auto info = std::find_if(g.edges.begin(), g.edges.end(), [](const auto& e) {
                      return !pgo::is_odometry_edge(e);
                    })->information;
  std::vector<int> added;
  while (static_cast<int>(added.size()) < count) {
    const int i = vertex(rng), j = vertex(rng);
    if (std::abs(i - j) <= 1) continue;
    io::G2oEdge<3> e;
    e.from = g.vertices[i].id;
    e.to = g.vertices[j].id;
    e.measurement.t = Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    e.measurement.q = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    e.information = info;
    added.push_back(static_cast<int>(g.edges.size()));
    g.edges.push_back(e);
  }
  return added;
}

// The graph's text with its VERTEX records removed: a file of edges only.
template <int D>
std::string edges_only_text(const io::PoseGraph<D>& g) {
  std::ostringstream full;
  io::write_g2o(full, g);
  std::istringstream in(full.str());
  std::string out, line;
  while (std::getline(in, line))
    if (line.rfind("VERTEX", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

// ---- χ² quantile and the TLS weights ----

TEST(ChiSquare, QuantilesMatchTables) {
  // Reference values: SciPy 1.17's scipy.stats.chi2.ppf (the table of Abramowitz & Stegun 26.8 to its digits).
  struct Case {
    double p;
    int dof;
    double x;
  };
  for (const Case& c :
       {Case{0.95, 1, 3.841458820694124}, Case{0.99, 1, 6.634896601021214}, Case{0.95, 3, 7.814727903251178},
        Case{0.99, 3, 11.344866730144373}, Case{0.95, 6, 12.591587243743977}, Case{0.99, 6, 16.811893829770927},
        Case{0.5, 6, 5.348120627447116}, Case{0.001, 6, 0.3810667551368064}})
    EXPECT_NEAR(pgo::chi_square_quantile(c.p, c.dof), c.x, 1e-11 * c.x) << c.p << " " << c.dof;
  // Two degrees of freedom: P(1, x/2) = 1 − exp(−x/2), so x = −2 log(1 − p).
  for (double p : {1e-9, 1e-4, 0.1, 0.5, 0.9, 0.999, 1 - 1e-9})
    EXPECT_NEAR(pgo::chi_square_quantile(p, 2), -2 * std::log1p(-p), 1e-11 * -2 * std::log1p(-p)) << p;
  // Round trip over many (p, dof).
  for (int dof = 1; dof <= 12; ++dof)
    for (double p = 0.005; p < 1; p += 0.0125)
      EXPECT_NEAR(pgo::regularized_lower_gamma(dof / 2.0, pgo::chi_square_quantile(p, dof) / 2), p, 1e-13)
          << p << " " << dof;
  EXPECT_EQ(pgo::default_robust_threshold_squared(6), pgo::chi_square_quantile(0.99, 6));
  test::expect_invalid_argument([] { pgo::chi_square_quantile(1.0, 3); }, "0 < p < 1");
  test::expect_invalid_argument([] { pgo::chi_square_quantile(0.5, 0); }, "degree");
}

TEST(GncTls, WeightsAreTheClosedFormOfYangEtAl) {
  const double c2 = 9.0;
  for (double mu : {1e-6, 0.01, 1.0, 50.0}) {
    const double lo = mu / (mu + 1) * c2, hi = (mu + 1) / mu * c2;
    EXPECT_EQ(pgo::gnc_tls_weight(0.0, c2, mu), 1.0);
    EXPECT_EQ(pgo::gnc_tls_weight(lo, c2, mu), 1.0);
    EXPECT_EQ(pgo::gnc_tls_weight(hi, c2, mu), 0.0);
    EXPECT_EQ(pgo::gnc_tls_weight(1e30, c2, mu), 0.0);
    // Continuous at both ends of the middle piece, decreasing in s.
    EXPECT_NEAR(pgo::gnc_tls_weight(lo * (1 + 1e-12), c2, mu), 1.0, 1e-9);
    EXPECT_NEAR(pgo::gnc_tls_weight(hi * (1 - 1e-12), c2, mu), 0.0, 1e-9);
    double previous = 1.0;
    for (double s = lo; s <= hi; s += (hi - lo) / 100) {
      const double w = pgo::gnc_tls_weight(s, c2, mu);
      EXPECT_LE(w, previous + 1e-15);
      EXPECT_NEAR(w, std::clamp(std::sqrt(c2 / s) * std::sqrt(mu * (mu + 1)) - mu, 0.0, 1.0), 1e-15);
      previous = w;
    }
  }
  // μ → ∞: the TLS indicator s ≤ c².
  EXPECT_EQ(pgo::gnc_tls_weight(0.999 * c2, c2, 1e6), 1.0);
  EXPECT_EQ(pgo::gnc_tls_weight(1.001 * c2, c2, 1e6), 0.0);
  // μ₀ puts the largest residual inside the middle piece: (μ₀+1)/μ₀ · c² = 2 s_max.
  const double mu0 = pgo::gnc_tls_initial_mu(1000.0, c2);
  EXPECT_NEAR((mu0 + 1) / mu0 * c2, 2000.0, 1e-9);
  EXPECT_GT(pgo::gnc_tls_weight(1000.0, c2, mu0), 0.0);
  EXPECT_TRUE(std::isinf(pgo::gnc_tls_initial_mu(c2, c2)));
}

// ---- GNC ----

TEST(Gnc, WithoutOutliersReturnsTheLeastSquaresOptimum) {
  // Exact information matrices: the premise below holds on this graph all the same.
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto plain = syn.graph, robust = syn.graph;
  const auto a = pgo::optimize_pose_graph(plain, tight());
  // The premise: at the least-squares optimum every loop closure is inside the default
  // threshold χ²₆(0.99) (as on the public data sets, whose information matrices are conservative).
  ASSERT_LT(largest_loop_closure_residual(plain), pgo::chi_square_quantile(0.99, 6));
  const auto b = pgo::optimize_pose_graph(robust, tight(pgo::RobustKind::kGnc));
  EXPECT_TRUE(a.converged) << a.termination;
  EXPECT_TRUE(b.converged) << b.termination;
  EXPECT_TRUE(b.outliers.empty());
  EXPECT_EQ(b.gnc_iterations, 0);
  EXPECT_NE(b.termination.find("no edge above the threshold"), std::string::npos) << b.termination;
  EXPECT_EQ(b.known_inliers, 6 * 16 - 1);  // the odometry chain
  EXPECT_NEAR(b.final_cost, a.final_cost, 1e-12 * a.final_cost);
  EXPECT_EQ(b.inlier_cost, b.final_cost);
  const auto [dt, dr] = max_pose_difference(plain, robust);
  EXPECT_LT(dt, 1e-9);
  EXPECT_LT(dr, 1e-9);
}

TEST(Gnc, InjectedFalseLoopClosuresAreFoundAndTheOutlierFreeOptimumRecovered) {
  const auto o = small_sphere();
  auto clean = conservative_sphere(o);
  auto corrupt = clean;
  const int loops = static_cast<int>(clean.edges.size()) - (o.rings * o.per_ring - 1);
  const std::vector<int> injected = add_false_loop_closures(corrupt, loops / 2, o.radius, 7);  // 1/3 false
  auto plain = corrupt;

  pgo::optimize_pose_graph(clean, tight());
  ASSERT_LT(largest_loop_closure_residual(clean), pgo::chi_square_quantile(0.99, 6));
  const auto s = pgo::optimize_pose_graph(corrupt, tight(pgo::RobustKind::kGnc));
  EXPECT_TRUE(s.converged) << s.termination;
  EXPECT_EQ(s.outliers, injected);                            // precision and recall 1
  const auto [dt, dr] = max_pose_difference(clean, corrupt);  // radius 10: 1e-7 of the extent
  EXPECT_LT(dt, 1e-6);
  EXPECT_LT(dr, 1e-7);
  EXPECT_NEAR(s.inlier_cost, pgo::graph_cost(clean), 1e-10 * s.inlier_cost);
  for (int k : injected) EXPECT_EQ(s.edge_weights[k], 0.0) << k;
  EXPECT_GT(s.gnc_iterations, 1);
  // After the TLS descent every outlier is above the threshold at the result, every other
  // candidate at or below it.
  const pgo::PoseGraphProblem<3> at_result(corrupt);
  for (int k = 0; k < static_cast<int>(corrupt.edges.size()); ++k) {
    if (pgo::is_odometry_edge(corrupt.edges[k])) continue;
    const bool outlier = std::binary_search(s.outliers.begin(), s.outliers.end(), k);
    EXPECT_EQ(outlier, at_result.squared_residual(k) > s.threshold_squared) << k;
  }

  // Without the robust cost the same graph is bent far away.
  pgo::optimize_pose_graph(plain, {});
  EXPECT_GT(max_pose_difference(clean, plain).first, 1.0);
}

TEST(Gnc, LeaveOneOutResidualsPredictTheCostChangeOfLeavingOutOrPuttingBackAnEdge) {
  // d_k = e_kᵀ(I − J_k Σ J_kᵀ)⁻¹e_k (an inlier) is twice the drop of the least-squares cost when
  // edge k is left out and the rest solved again, and a_k = e_kᵀ(I + J_k Σ J_kᵀ)⁻¹e_k (an
  // outlier, at the optimum without it) twice the rise when it is put back, to first order; on
  // this graph (noise 0.05 on radius 10) the problem is nearly linear about its optimum, so the
  // re-solves agree closely.
  auto g = pgo::make_sphere_graph(small_sphere()).graph;
  pgo::optimize_pose_graph(g, tight());
  const int m = static_cast<int>(g.edges.size());
  std::vector<char> candidate(m, 0);
  for (int k = 0; k < m; ++k) candidate[k] = pgo::is_odometry_edge(g.edges[k]) ? 0 : 1;
  // The problem of graph h with every candidate's weight 1 but edge `out`'s 0 (none: −1).
  std::vector<pgo::pose_graph_detail::WeightedLoss> weights(m);
  auto residuals_at = [&](const io::PoseGraph<3>& h, int out,
                          double insertion_limit = std::numeric_limits<double>::infinity()) {
    std::vector<::ceres::LossFunction*> losses(m, nullptr);
    for (int k = 0; k < m; ++k) {
      weights[k].weight = k == out ? 0.0 : 1.0;
      if (candidate[k]) losses[k] = &weights[k];
    }
    pgo::PoseGraphProblem<3> problem(h, losses);
    return std::make_pair(pgo::pose_graph_detail::leave_one_out_residuals(problem, weights, candidate, insertion_limit),
                          problem.squared_residual(std::max(out, 0)));
  };
  const std::vector<double> d = residuals_at(g, -1).first;
  ASSERT_EQ(static_cast<int>(d.size()), m);
  const double cost = pgo::graph_cost(g);
  const pgo::PoseGraphProblem<3> at_optimum(g);
  int checked = 0;
  for (int k = 0; k < m; ++k) {
    if (!candidate[k]) {
      EXPECT_EQ(d[k], 0.0) << k;  // not a candidate: no value
      continue;
    }
    EXPECT_GE(d[k], at_optimum.squared_residual(k) * (1 - 1e-12)) << k;  // (I − P)⁻¹ ≥ I
    if (k % 7 != 0) continue;                                            // a sample re-solved
    auto without = pgo::without_edges(g, {k});
    pgo::optimize_pose_graph(without, [] {
      auto o = tight();
      o.initialize = false;  // from the optimum with the edge
      return o;
    }());
    const double drop = 2 * (cost - pgo::graph_cost(without));
    EXPECT_NEAR(d[k], drop, 1e-2 * drop + 1e-9) << k;
    // Edge k an outlier, at the optimum of the graph without it: a_k predicts the same change.
    auto g_without_values = g;
    g_without_values.vertices = without.vertices;
    const auto [a, s_k] = residuals_at(g_without_values, k);
    ASSERT_EQ(static_cast<int>(a.size()), m);
    EXPECT_NEAR(a[k], drop, 1e-2 * drop + 1e-9) << k;
    EXPECT_LE(a[k], s_k * (1 + 1e-12)) << k;  // (I + P)⁻¹ ≤ I
    // With a limit below it, an outlier gets the lower bound of its a_k from the diagonal blocks
    // of Σ alone (the exact a_k, by solves, only when that bound is below the limit).
    const double bound = residuals_at(g_without_values, k, 0.0).first[k];
    EXPECT_GT(bound, 0.0) << k;
    EXPECT_LE(bound, a[k] * (1 + 1e-12)) << k;
    EXPECT_EQ(residuals_at(g_without_values, k, bound * (1 + 1e-9)).first[k], a[k]) << k;  // above it: exact
    ++checked;
  }
  EXPECT_GT(checked, 5);

  // The redundancy numbers r_k = d − tr(J_k Σ J_kᵀ) of the edges of weight 1 (the known inliers
  // too) sum to the redundancy of the problem: its residual rows less its free coordinates. A
  // common scale c on the information multiplies every d_k by c and leaves the r_k as they are.
  for (int k = 0; k < m; ++k) weights[k].weight = 1.0;
  std::vector<::ceres::LossFunction*> losses(m, nullptr);
  for (int k = 0; k < m; ++k)
    if (candidate[k]) losses[k] = &weights[k];
  pgo::PoseGraphProblem<3> problem(g, losses);
  std::vector<double> r, r_scaled;
  const std::vector<double> d1 = pgo::pose_graph_detail::leave_one_out_residuals(
      problem, weights, candidate, std::numeric_limits<double>::infinity(), &r);
  const std::vector<double> scale(m, 4.0);
  const std::vector<double> d4 = pgo::pose_graph_detail::leave_one_out_residuals(
      problem, weights, candidate, std::numeric_limits<double>::infinity(), &r_scaled, &scale);
  ASSERT_EQ(static_cast<int>(r.size()), m);
  double total = 0;
  for (int k = 0; k < m; ++k) {
    EXPECT_GT(r[k], 0.0) << k;
    EXPECT_LT(r[k], 6.0) << k;
    EXPECT_NEAR(r_scaled[k], r[k], 1e-9) << k;
    EXPECT_NEAR(d4[k], 4 * d1[k], 1e-9 * (1 + d1[k])) << k;
    total += r[k];
  }
  const int free_poses = static_cast<int>(g.vertices.size()) - problem.fixed();
  EXPECT_NEAR(total, 6.0 * (m - free_poses), 1e-6);
}

TEST(Gnc, StudentisedDeletionTestLeavesOutAFalseLoopClosureThatBendsLooseOdometryCheaply) {
  // Odometry whose information claims √20 times the standard deviation of its noise (as on
  // parking-garage, where the odometry is weighted far more loosely than it fits) and loop
  // closures at face value; one false loop closure between two columns of the sphere (joined by
  // the loose odometry alone), the true relative pose moved by 0.58 along x. At the outlier-free
  // optimum it has s far above c², but the map bends to fit it for a deletion residual d below
  // c²: truncated least squares prefers the bent map, GNC keeps the edge and the TLS form of the
  // deletion test does not change it. Its studentised form (the odometry's information scaled by
  // its variance component) finds it. A second, gross false loop closure makes the least-squares
  // solve of step 1 exceed the threshold (without one the run ends there, before any test).
  const pgo::SphereOptions o = four_ring_sphere();
  auto syn = pgo::make_sphere_graph(o);
  auto clean = syn.graph;
  for (auto& e : clean.edges)
    if (pgo::is_odometry_edge(e)) e.information *= 0.05;
  auto corrupt = clean;
  const int i = 5, j = 30;  // ring 0 at longitude 5, ring 2 at longitude 6
  io::G2oEdge<3> bent;
  bent.from = i;
  bent.to = j;
  Eigen::Matrix<double, 6, 1> offset;
  offset << 0.58, 0, 0, 0, 0, 0;
  bent.measurement =
      pgo::PoseTraits<3>::pose((syn.ground_truth[i].inverse() * syn.ground_truth[j]) * SE3d::exp(offset));
  bent.information = clean.edges.back().information;
  const int false_edge = static_cast<int>(corrupt.edges.size());
  corrupt.edges.push_back(bent);
  const std::vector<int> gross = add_false_loop_closures(corrupt, 1, o.radius, 7);
  const std::vector<int> injected{false_edge, gross[0]};

  pgo::optimize_pose_graph(clean, tight());
  const double c2 = pgo::chi_square_quantile(0.99, 6);
  {
    // The premise: far outside the threshold at the outlier-free optimum.
    auto at_clean = corrupt;
    at_clean.vertices = clean.vertices;
    EXPECT_GT(pgo::PoseGraphProblem<3>(at_clean).squared_residual(false_edge), 3 * c2);
  }

  auto g = corrupt;
  const auto s = pgo::optimize_pose_graph(g, tight(pgo::RobustKind::kGnc));
  EXPECT_TRUE(s.converged) << s.termination;
  EXPECT_EQ(s.outliers, injected);
  EXPECT_GE(s.studentised_deletions, 1);
  EXPECT_EQ(s.deletions, s.studentised_deletions);  // the TLS form alone left it in
  const auto [dt, dr] = max_pose_difference(clean, g);
  EXPECT_LT(dt, 1e-6);
  EXPECT_LT(dr, 1e-7);
  EXPECT_NEAR(s.inlier_cost, pgo::graph_cost(clean), 1e-10 * s.inlier_cost);

  // The control: a snooping level so small that its limit is the largest the test allows
  // (χ²₆ at 1 − 1e-10), above this edge's studentised residual: the false loop closure stays in,
  // inside the threshold, and the map stays bent.
  auto h = corrupt;
  auto no_snooping = tight(pgo::RobustKind::kGnc);
  no_snooping.gnc.snooping_level = 1e-300;
  const auto u = pgo::optimize_pose_graph(h, no_snooping);
  EXPECT_TRUE(u.converged) << u.termination;
  EXPECT_EQ(u.outliers, std::vector<int>{gross[0]});
  EXPECT_EQ(u.studentised_deletions, 0);
  EXPECT_LE(pgo::PoseGraphProblem<3>(h).squared_residual(false_edge), c2);
  EXPECT_GT(max_pose_difference(clean, h).first, 0.05);
  EXPECT_GT(u.inlier_cost, s.inlier_cost);
}

TEST(Gnc, StudentisedDeletionTestKeepsATrueLoopClosureThatTheMapFitsAtFaceValueWithoutIt) {
  // Loop closures whose information claims 10 times the standard deviation of their noise (as
  // parking-garage's loop closures fit far tighter than their information says), and one true
  // loop closure with a heavier-tailed error: its measurement moved by 25 standard deviations of
  // the noise along x, 2.5 of the deviation its information claims. Its studentised residual
  // t = d / σ̂² is above the snooping limit (105.6 against 41.1: the loop closures' variance
  // component is 1/9.8), but without it the map fits it within c² at face value (s = 7.7 against
  // 16.8): an error its information allows, not a false edge, so it stays in and no true edge is
  // reported. Before this rule the test left it out (and the map was off). A gross false loop
  // closure makes step 1 exceed the threshold, so that the tests run at all.
  const pgo::SphereOptions o = four_ring_sphere();
  auto syn = pgo::make_sphere_graph(o);
  auto clean = syn.graph;
  int heavy = -1;
  for (int k = 0; k < static_cast<int>(clean.edges.size()); ++k) {
    auto& e = clean.edges[k];
    if (pgo::is_odometry_edge(e)) continue;
    e.information *= 0.01;
    if (heavy < 0 && e.from == 5) heavy = k;
  }
  ASSERT_GE(heavy, 0);
  Eigen::Matrix<double, 6, 1> offset;
  offset << 25 * o.sigma_translation, 0, 0, 0, 0, 0;
  auto& h = clean.edges[heavy];
  h.measurement = pgo::PoseTraits<3>::pose(pgo::PoseTraits<3>::group(h.measurement) * SE3d::exp(offset));
  auto corrupt = clean;
  const std::vector<int> gross = add_false_loop_closures(corrupt, 1, o.radius, 7);

  pgo::optimize_pose_graph(clean, tight());
  const double c2 = pgo::chi_square_quantile(0.99, 6);
  // The premise: inside c² at the optimum with every true edge, and inside it without the edge too.
  EXPECT_LT(pgo::PoseGraphProblem<3>(clean).squared_residual(heavy), c2);
  {
    auto without = clean;
    without.edges.erase(without.edges.begin() + heavy);
    pgo::optimize_pose_graph(without, tight());
    auto at_without = clean;
    at_without.vertices = without.vertices;
    EXPECT_LT(pgo::PoseGraphProblem<3>(at_without).squared_residual(heavy), c2);
  }

  auto g = corrupt;
  std::ostringstream log;
  auto opt = tight(pgo::RobustKind::kGnc);
  opt.gnc_log = &log;
  const auto s = pgo::optimize_pose_graph(g, opt);
  EXPECT_TRUE(s.converged) << s.termination;
  EXPECT_EQ(s.outliers, gross);
  EXPECT_EQ(s.studentised_deletions, 0);
  // The studentised test did flag it (t above its limit), and kept it.
  EXPECT_NE(log.str().find("deletion test (studentised): edge " + std::to_string(heavy) + ","), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("kept: without it the map fits edge " + std::to_string(heavy) + " "), std::string::npos)
      << log.str();
  const auto [dt, dr] = max_pose_difference(clean, g);
  EXPECT_LT(dt, 1e-6);
  EXPECT_LT(dr, 1e-7);
}

TEST(Gnc, AllEdgesCandidatesWhenNoneAreKnownInliers) {
  // With known_inliers = none the odometry can be rejected too; on a clean graph nothing is.
  auto g = pgo::make_sphere_graph(small_sphere()).graph;
  pgo::PoseGraphOptions gnc;
  gnc.robust = pgo::RobustKind::kGnc;
  gnc.known_inliers = pgo::KnownInliers::kNone;
  const auto s = pgo::optimize_pose_graph(g, gnc);
  EXPECT_EQ(s.known_inliers, 0);
  EXPECT_TRUE(s.outliers.empty());
  EXPECT_NE(s.init.find("chordal"), std::string::npos);
  // An edge index out of range is an error naming it.
  gnc.known_inlier_edges = {100000};
  test::expect_invalid_argument([&] { pgo::optimize_pose_graph(g, gnc); }, "known inlier edge 100000");
}

TEST(Gnc, StepCapReachedIsNotConverged) {
  const auto o = small_sphere();
  auto g = pgo::make_sphere_graph(o).graph;
  add_false_loop_closures(g, 20, o.radius, 3);
  pgo::PoseGraphOptions gnc;
  gnc.robust = pgo::RobustKind::kGnc;
  gnc.gnc.max_iterations = 2;
  const auto s = pgo::optimize_pose_graph(g, gnc);
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(s.iteration_cap_reached);
  EXPECT_EQ(s.gnc_iterations, 2);
  EXPECT_NE(s.termination.find("iteration cap (2 steps)"), std::string::npos) << s.termination;
}

TEST(MEstimators, HuberAndCauchyReduceTheDamageAndReportTheEdgesAboveTheThreshold) {
  const auto o = small_sphere();
  auto clean = pgo::make_sphere_graph(o).graph;
  auto corrupt = clean;
  const std::vector<int> injected = add_false_loop_closures(corrupt, 8, o.radius, 11);
  pgo::optimize_pose_graph(clean, {});
  auto plain = corrupt;
  pgo::optimize_pose_graph(plain, {});
  const double plain_error = max_pose_difference(clean, plain).first;
  for (auto kind : {pgo::RobustKind::kHuber, pgo::RobustKind::kCauchy}) {
    auto g = corrupt;
    pgo::PoseGraphOptions opt;
    opt.robust = kind;
    const auto s = pgo::optimize_pose_graph(g, opt);
    EXPECT_TRUE(s.converged) << s.termination;
    EXPECT_LT(max_pose_difference(clean, g).first, 0.5 * plain_error) << pgo::robust_kind_name(kind);
    for (int k : injected) EXPECT_NE(std::find(s.outliers.begin(), s.outliers.end(), k), s.outliers.end()) << k;
    const pgo::PoseGraphProblem<3> at_result(g);
    for (int k : s.outliers) EXPECT_GT(at_result.squared_residual(k), s.threshold_squared) << k;
    EXPECT_LT(s.robust_cost, s.final_cost);
    EXPECT_EQ(s.threshold_squared, pgo::chi_square_quantile(0.99, 6));
  }
  // An explicit threshold c is used as c².
  auto g = corrupt;
  pgo::PoseGraphOptions opt;
  opt.robust = pgo::RobustKind::kCauchy;
  opt.robust_threshold = 2.0;
  EXPECT_EQ(pgo::optimize_pose_graph(g, opt).threshold_squared, 4.0);
}

// ---- graphs as they come ----

TEST(EdgesOnly, BothStartsReachTheOptimumOfTheFullFile) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto full = syn.graph;
  const auto reference = pgo::optimize_pose_graph(full, tight());
  std::istringstream in(edges_only_text(syn.graph));
  const io::G2oFile f = io::parse_g2o(in, "edges.g2o");
  ASSERT_EQ(f.dimension, 3);
  ASSERT_FALSE(f.graph3.vertex_values_given);
  for (auto init : {pgo::InitKind::kChordal, pgo::InitKind::kOdometry}) {
    auto g = f.graph3;
    auto opt = tight();
    opt.init = init;
    const auto s = pgo::optimize_pose_graph(g, opt);
    EXPECT_TRUE(s.converged) << s.termination;
    EXPECT_EQ(s.init, init == pgo::InitKind::kChordal ? "chordal" : "odometry (spanning tree)");
    EXPECT_NEAR(s.final_cost, reference.final_cost, 1e-10 * reference.final_cost);
    // The anchor is vertex 0 (the smallest id) at the identity: the poses relative to it agree.
    EXPECT_EQ(g.vertices[0].pose.t, Eigen::Vector3d::Zero());
    const SE3d A = pgo::PoseTraits<3>::group(full.vertices[0].pose).inverse();
    double dt = 0;
    for (size_t k = 0; k < g.vertices.size(); ++k)
      dt = std::max(
          dt, ((A * pgo::PoseTraits<3>::group(full.vertices[k].pose)).translation() - g.vertices[k].pose.t).norm());
    EXPECT_LT(dt, 1e-8);
  }
}

TEST(EdgesOnly, SpanningTreeStartIsTheDeadReckoningOfTheOdometry) {
  // Exact odometry, a wildly wrong loop closure: the 0-1 search reaches every vertex along the
  // odometry chain, not through the loop closure.
  auto o = small_sphere();
  o.sigma_rotation = o.sigma_translation = 1e-12;
  auto syn = pgo::make_sphere_graph(o);
  add_false_loop_closures(syn.graph, 5, o.radius, 5);
  std::istringstream in(edges_only_text(syn.graph));
  auto g = io::parse_g2o(in, "edges.g2o").graph3;
  pgo::spanning_tree_initialization(g);
  const SE3d A = syn.ground_truth[0].inverse();
  for (size_t k = 0; k < g.vertices.size(); ++k)
    EXPECT_LT((pgo::PoseTraits<3>::group(g.vertices[k].pose).minus(A * syn.ground_truth[k])).norm(), 1e-9) << k;
}

TEST(Components, SeveralComponentsAreAClearError) {
  // Two separate chains: 0-1-2 and 10-11.
  std::istringstream in(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 10 11 1 0 0 1 0 0 1 0 1\n");
  auto g = io::parse_g2o(in, "two.g2o").graph2;
  const auto c = pgo::connected_components(g);
  ASSERT_EQ(c.count(), 2);
  EXPECT_EQ(c.size, (std::vector<int>{3, 2}));
  for (auto init : {pgo::InitKind::kChordal, pgo::InitKind::kOdometry}) {
    pgo::PoseGraphOptions opt;
    opt.init = init;
    test::expect_invalid_argument([&] { pgo::optimize_pose_graph(g, opt); },
                                  "2 connected components (vertex 0's has 3 poses; vertex 10's has 2 poses)");
  }
}

TEST(IterationCap, ReachedIsReportedAndNotConverged) {
  auto g = pgo::make_sphere_graph(small_sphere()).graph;
  pgo::PoseGraphOptions opt;
  opt.init = pgo::InitKind::kOdometry;
  opt.solver.max_iterations = 1;
  const auto s = pgo::optimize_pose_graph(g, opt);
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(s.iteration_cap_reached);
  EXPECT_EQ(s.iterations, 1);
  EXPECT_NE(s.termination.find("iteration cap (1 Levenberg-Marquardt iterations) reached"), std::string::npos)
      << s.termination;
}

TEST(WithoutEdges, DropsTheListedEdgesOnly) {
  auto g = pgo::make_sphere_graph(small_sphere()).graph;
  const auto h = pgo::without_edges(g, {0, 5});
  EXPECT_EQ(h.edges.size(), g.edges.size() - 2);
  EXPECT_EQ(h.edges[0].to, g.edges[1].to);
  EXPECT_EQ(h.vertices.size(), g.vertices.size());
}
