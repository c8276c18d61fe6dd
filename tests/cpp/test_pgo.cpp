// Pose-graph optimisation: synthetic sphere, chordal initialisation (3-D and 2-D), anchors/FIX,
// errors for disconnected graphs, and the small shared data sets (shared_data.hpp: skipped when
// absent, unless required).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/chordal.hpp"
#include "kinema/pgo/openmp_teams.hpp"
#include "kinema/pgo/solver.hpp"
#include "kinema/pgo/synthetic.hpp"
#include "shared_data.hpp"
#include "test_support.hpp"

using namespace kinema;

namespace {

std::filesystem::path data_file(const char* name) { return test::shared_data_dir() / "posegraph" / name; }

pgo::SphereOptions small_sphere() {
  pgo::SphereOptions o;
  o.rings = 6;
  o.per_ring = 16;
  o.radius = 10;
  return o;
}

double max_position_error(const io::PoseGraph<3>& g, const std::vector<SE3d>& truth) {
  double e = 0;
  for (size_t k = 0; k < truth.size(); ++k) e = std::max(e, (g.vertices[k].pose.t - truth[k].translation()).norm());
  return e;
}

// A 2-D graph: a grid walk with loop closures; exact measurements when sigma = 0.
io::PoseGraph<2> make_grid_2d(double sigma, std::vector<SE2d>* truth_out) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, sigma > 0 ? sigma : 1);
  std::vector<SE2d> truth;
  const int W = 6, H = 5;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const int cc = (r % 2 == 0) ? c : W - 1 - c;  // boustrophedon
      truth.push_back(SE2d::from_xytheta(2.0 * cc, 2.0 * r, 0.3 * r + 0.1 * c));
    }
  io::PoseGraph<2> g;
  auto add = [&](int i, int j) {
    SE2d Z = truth[i].inverse() * truth[j];
    if (sigma > 0) Z = Z * SE2d::exp(Eigen::Vector3d(n(rng), n(rng), n(rng)));
    io::G2oEdge<2> e;
    e.from = i;
    e.to = j;
    e.measurement = pgo::PoseTraits<2>::pose(Z);
    e.information = Eigen::Matrix3d::Identity() * (sigma > 0 ? 1 / (sigma * sigma) : 1.0);
    g.edges.push_back(e);
  };
  const int N = W * H;
  for (int k = 0; k + 1 < N; ++k) add(k, k + 1);
  for (int r = 1; r < H; ++r)
    for (int c = 0; c < W; ++c) add((r - 1) * W + c, r * W + (W - 1 - c));  // neighbours across rows
  // Vertex values: a poor guess (all at the origin), except the anchor.
  for (int k = 0; k < N; ++k) g.vertices.push_back({10 + 3 * k, pgo::PoseTraits<2>::pose(k == 0 ? truth[0] : SE2d())});
  for (auto& e : g.edges) {  // non-contiguous ids
    e.from = 10 + 3 * e.from;
    e.to = 10 + 3 * e.to;
  }
  g.reindex();
  if (truth_out) *truth_out = truth;
  return g;
}

}  // namespace

TEST(Synthetic, SphereIsReproducibleAndShaped) {
  const auto a = pgo::make_sphere_graph(small_sphere());
  const auto b = pgo::make_sphere_graph(small_sphere());
  const int n = 6 * 16;
  ASSERT_EQ(static_cast<int>(a.graph.vertices.size()), n);
  EXPECT_EQ(static_cast<int>(a.graph.edges.size()), (n - 1) + (n - 16));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(a.graph.vertices[k].pose.t, b.graph.vertices[k].pose.t);
    EXPECT_NEAR(a.ground_truth[k].translation().norm(), 10.0, 1e-12);
  }
  // Dead reckoning drifts away from the truth.
  EXPECT_GT(max_position_error(a.graph, a.ground_truth), 0.3);
}

TEST(Pgo, SphereFromOdometryReachesTheStatisticalOptimum) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  const double before = pgo::graph_cost(syn.graph);
  const double drift = max_position_error(syn.graph, syn.ground_truth);
  const pgo::SolveSummary s = pgo::optimize(syn.graph);
  EXPECT_TRUE(s.converged) << s.termination;
  EXPECT_NEAR(s.initial_cost, before, 1e-9 * before);
  EXPECT_NEAR(s.final_cost, pgo::graph_cost(syn.graph), 1e-9 * s.final_cost);
  // At the optimum ½χ² has mean (residuals − unknowns)/2 and standard deviation sqrt of that.
  const double dof = 6.0 * s.edges - 6.0 * (s.poses - 1);
  EXPECT_NEAR(s.final_cost, dof / 2, 4 * std::sqrt(dof / 2));
  EXPECT_LT(max_position_error(syn.graph, syn.ground_truth), 0.5 * drift);
  EXPECT_EQ(s.fixed, 1);
  EXPECT_EQ(syn.graph.vertices[0].pose.t, syn.ground_truth[0].translation());  // the anchor stays
}

TEST(Chordal, ExactMeasurementsGiveTheTruth3D) {
  auto o = small_sphere();
  o.sigma_rotation = 1e-12;
  o.sigma_translation = 1e-12;
  auto syn = pgo::make_sphere_graph(o);
  // Spoil the guess completely; chordal needs no guess.
  for (size_t k = 1; k < syn.graph.vertices.size(); ++k) syn.graph.vertices[k].pose = io::G2oPose<3>{};
  pgo::chordal_initialization(syn.graph);
  for (size_t k = 0; k < syn.ground_truth.size(); ++k) {
    const SE3d T = pgo::PoseTraits<3>::group(syn.graph.vertices[k].pose);
    EXPECT_LT(T.minus(syn.ground_truth[k]).norm(), 1e-8) << k;
  }
}

TEST(Chordal, NoisySphereStartsNearTheOptimum) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto chordal = syn.graph;
  pgo::chordal_initialization(chordal);
  const double odo = pgo::graph_cost(syn.graph), cho = pgo::graph_cost(chordal);
  EXPECT_LT(cho, 0.05 * odo);
  const auto s1 = pgo::optimize(syn.graph), s2 = pgo::optimize(chordal);
  EXPECT_NEAR(s1.final_cost, s2.final_cost, 1e-4 * s1.final_cost);
  EXPECT_LE(s2.iterations, s1.iterations);
}

TEST(Chordal, ExactMeasurementsGiveTheTruth2DWithNonContiguousIds) {
  std::vector<SE2d> truth;
  auto g = make_grid_2d(0.0, &truth);
  pgo::chordal_initialization(g);
  for (size_t k = 0; k < truth.size(); ++k) {
    const SE2d T = pgo::PoseTraits<2>::group(g.vertices[k].pose);
    EXPECT_LT(T.minus(truth[k]).norm(), 1e-9) << k;
  }
}

TEST(Pgo, TwoDimensionalGridConverges) {
  std::vector<SE2d> truth;
  auto g = make_grid_2d(0.01, &truth);
  pgo::chordal_initialization(g);
  const auto s = pgo::optimize(g);
  EXPECT_TRUE(s.converged) << s.termination;
  const double dof = 3.0 * s.edges - 3.0 * (s.poses - 1);
  EXPECT_NEAR(s.final_cost, dof / 2, 5 * std::sqrt(dof / 2) + 1);
  for (size_t k = 0; k < truth.size(); ++k) EXPECT_LT((g.vertices[k].pose.t - truth[k].translation()).norm(), 0.2) << k;
}

TEST(Pgo, FixedVerticesStayPut) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  syn.graph.fixed = {0, 40};
  const Eigen::Vector3d t40 = syn.graph.vertices[40].pose.t;
  const auto s = pgo::optimize(syn.graph);
  EXPECT_EQ(s.fixed, 2);
  EXPECT_EQ(syn.graph.vertices[40].pose.t, t40);
  auto chordal = pgo::make_sphere_graph(small_sphere()).graph;
  chordal.fixed = {0, 40};
  pgo::chordal_initialization(chordal);
  EXPECT_EQ(chordal.vertices[40].pose.t, t40);
}

TEST(Chordal, DisconnectedGraphIsAnError) {
  auto g = make_grid_2d(0.0, nullptr);
  io::G2oVertex<2> lonely;
  lonely.id = 999;
  g.vertices.push_back(lonely);
  g.reindex();
  test::expect_invalid_argument([&] { pgo::chordal_initialization(g); }, "vertex 999 is not connected");
  test::expect_invalid_argument([&] { pgo::chordal_rotations(g); }, "vertex 999 is not connected");
}

// chordal_rotations is the first step of chordal_initialization alone: the same rotations (to
// rounding: the graph stores them as quaternions and angles), the graph left as it was, the
// anchors' rotations as given (its error for a disconnected graph: above).
TEST(Chordal, RotationsAloneAreTheInitialisationsRotations) {
  auto sphere = pgo::make_sphere_graph(small_sphere()).graph;
  sphere.fixed = {0, 40};
  const auto before = sphere;
  const auto R3 = pgo::chordal_rotations(sphere);
  for (size_t k = 0; k < sphere.vertices.size(); ++k)
    EXPECT_EQ(sphere.vertices[k].pose.q.coeffs(), before.vertices[k].pose.q.coeffs());
  pgo::chordal_initialization(sphere);
  ASSERT_EQ(R3.size(), sphere.vertices.size());
  for (size_t k = 0; k < R3.size(); ++k)
    EXPECT_LT((R3[k] - pgo::PoseTraits<3>::rotation_matrix(sphere.vertices[k].pose)).norm(), 1e-14) << k;
  EXPECT_EQ(R3[0], pgo::PoseTraits<3>::rotation_matrix(before.vertices[0].pose));  // the anchors
  EXPECT_EQ(R3[40], pgo::PoseTraits<3>::rotation_matrix(before.vertices[40].pose));

  auto grid = make_grid_2d(0.01, nullptr);
  const auto R2 = pgo::chordal_rotations(grid);
  pgo::chordal_initialization(grid);
  ASSERT_EQ(R2.size(), grid.vertices.size());
  for (size_t k = 0; k < R2.size(); ++k)
    EXPECT_LT((R2[k] - pgo::PoseTraits<2>::rotation_matrix(grid.vertices[k].pose)).norm(), 1e-14) << k;
}

// ScopedOpenMPTeams sets dynamic teams of at most N threads on the calling thread for its
// lifetime and puts back what it found (the Python package wraps every solve in one).
TEST(Pgo, ScopedOpenMPTeamsRestoresTheThreadsSettings) {
#ifdef KINEMA_HAVE_OPENMP
  omp_set_dynamic(0);
  omp_set_num_threads(3);
  {
    const pgo::ScopedOpenMPTeams teams(2);
    EXPECT_EQ(omp_get_dynamic(), 1);
    EXPECT_EQ(omp_get_max_threads(), 2);
    {
      const pgo::ScopedOpenMPTeams inner(1);
      EXPECT_EQ(omp_get_max_threads(), 1);
    }
    EXPECT_EQ(omp_get_dynamic(), 1);
    EXPECT_EQ(omp_get_max_threads(), 2);
  }
  EXPECT_EQ(omp_get_dynamic(), 0);
  EXPECT_EQ(omp_get_max_threads(), 3);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(PgoData, SmallGrid3DBothInitialisations) {
  const auto path = data_file("smallGrid3D.g2o");
  KINEMA_SKIP_WITHOUT_SHARED_DATA(path);
  auto f = io::read_g2o(path.string());
  ASSERT_EQ(f.dimension, 3);
  auto odo = f.graph3, cho = f.graph3;
  pgo::chordal_initialization(cho);
  const auto a = pgo::optimize(odo), b = pgo::optimize(cho);
  EXPECT_TRUE(a.converged) << a.termination;
  EXPECT_TRUE(b.converged) << b.termination;
  EXPECT_NEAR(a.final_cost, b.final_cost, 1e-4 * a.final_cost);
  EXPECT_LT(a.final_cost, a.initial_cost);
}

TEST(PgoData, IntelMatchesGtsam) {
  // GTSAM 4.3.0 (PyPI) on the same file, Levenberg-Marquardt with its default settings from the file's
  // values and a prior on pose 0: initial error 276.998, final error 22.50212 (bench/README.md).
  const auto path = data_file("intel.g2o");
  KINEMA_SKIP_WITHOUT_SHARED_DATA(path);
  auto f = io::read_g2o(path.string());
  ASSERT_EQ(f.dimension, 2);
  const auto s = pgo::optimize(f.graph2);
  EXPECT_NEAR(s.initial_cost, 276.998, 1e-3);
  EXPECT_NEAR(s.final_cost, 22.50212, 1e-4 * 22.50212);
}
