// Certified pose-graph optimisation (pgo/certify.hpp, docs/certified-pose-graph.md): the Stiefel
// manifold and the lifted residuals against central differences, the data matrix against the
// cost, certification of synthetic 3-D and 2-D graphs, SE-Sync's reference optima on the small
// shared graphs (shared_data.hpp: skipped when absent, unless required), and bad input.
#include <ceres/dynamic_autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/certify.hpp"
#include "kinema/pgo/pose_graph.hpp"
#include "kinema/pgo/synthetic.hpp"
#include "shared_data.hpp"
#include "test_support.hpp"

using namespace kinema;
using pgo::certify_detail::StiefelManifold;

namespace {

std::filesystem::path data_file(const char* name) { return test::shared_data_dir() / "posegraph" / name; }

Eigen::MatrixXd random_stiefel(int d, int r, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd M(r, d);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < d; ++j) M(i, j) = n(rng);
  return StiefelManifold::polar(M);
}

pgo::SphereOptions small_sphere() {
  pgo::SphereOptions o;
  o.rings = 5;
  o.per_ring = 12;
  o.radius = 10;
  return o;
}

// A 2-D grid walk with loop closures and noise (fixed seed).
io::PoseGraph<2> make_grid_2d(double sigma) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, sigma);
  const int w = 6, h = 5, n = w * h;
  std::vector<SE2d> truth(n);
  for (int k = 0; k < n; ++k) {
    const int row = k / w, col = row % 2 == 0 ? k % w : w - 1 - k % w;
    truth[k] = SE2d::from_xytheta(col, row, 0.3 * k);
  }
  io::PoseGraph<2> g;
  for (int k = 0; k < n; ++k) {
    io::G2oVertex<2> v;
    v.id = k;
    g.vertices.push_back(v);  // identity poses: the chordal start does the work
  }
  g.reindex();
  auto add = [&](int i, int j) {
    const SE2d Z = truth[i].inverse() * truth[j] * SE2d::from_xytheta(noise(rng), noise(rng), noise(rng));
    io::G2oEdge<2> e;
    e.from = i;
    e.to = j;
    e.measurement = pgo::PoseTraits<2>::pose(Z);
    e.information = Eigen::Vector3d(100, 50, 400).asDiagonal();
    g.edges.push_back(e);
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1);
  for (int k = w; k < n; ++k) {
    const int row = k / w, col = row % 2 == 0 ? k % w : w - 1 - k % w;
    const int below = (row - 1) * w + ((row - 1) % 2 == 0 ? col : w - 1 - col);
    if (below != k - 1) add(below, k);
  }
  return g;
}

}  // namespace

TEST(Stiefel, PlusStaysOnTheManifoldAndMinusInvertsIt) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1);
  for (int d : {2, 3})
    for (int r = d; r <= d + 3; ++r) {
      const StiefelManifold M(d, r);
      EXPECT_EQ(M.TangentSize(), r * d - d * (d + 1) / 2);
      for (int trial = 0; trial < 200; ++trial) {
        const Eigen::MatrixXd Y = random_stiefel(d, r, rng);
        const Eigen::MatrixXd B = M.tangent_basis(Y.data());
        // An orthonormal basis of tangent vectors: Yᵀξ skew.
        EXPECT_LT((B.transpose() * B - Eigen::MatrixXd::Identity(B.cols(), B.cols())).norm(), 1e-12);
        for (int k = 0; k < B.cols(); ++k) {
          const Eigen::Map<const Eigen::MatrixXd> xi(B.col(k).data(), r, d);
          const Eigen::MatrixXd S = Y.transpose() * xi;
          EXPECT_LT((S + S.transpose()).norm(), 1e-12);
        }
        const double scale = trial < 10 ? 1e-9 : 0.5;  // tiny steps and ordinary ones
        Eigen::VectorXd delta(M.TangentSize());
        for (int k = 0; k < delta.size(); ++k) delta(k) = scale * n(rng);
        Eigen::MatrixXd Z(r, d);
        ASSERT_TRUE(M.Plus(Y.data(), delta.data(), Z.data()));
        EXPECT_LT((Z.transpose() * Z - Eigen::MatrixXd::Identity(d, d)).norm(), 1e-12);
        Eigen::VectorXd back(M.TangentSize());
        ASSERT_TRUE(M.Minus(Z.data(), Y.data(), back.data()));
        EXPECT_LT((back - delta).norm(), 1e-9 * std::max(1.0, delta.norm())) << "d " << d << " r " << r;
      }
    }
}

// The polar factor through MᵀM's eigendecomposition (d = 2, 3) is the SVD's U Vᵀ: on random
// matrices, near-orthonormal ones (the retraction's Y + ξ, tiny and ordinary ξ), and
// ill-conditioned and rank-deficient ones (which take the SVD).
TEST(Stiefel, PolarFactorMatchesTheSvds) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (int d : {2, 3})
    for (int r = d; r <= d + 3; ++r)
      for (int trial = 0; trial < 400; ++trial) {
        Eigen::MatrixXd M(r, d);
        for (int i = 0; i < r; ++i)
          for (int j = 0; j < d; ++j) M(i, j) = n(rng);
        if (trial % 4 == 1) M = random_stiefel(d, r, rng) + (trial % 8 == 1 ? 1e-9 : 0.3) * M;
        if (trial % 4 == 2) M.col(0) *= 1e-2;         // κ ≈ 1e2: the SVD
        if (trial % 4 == 3) M.col(d - 1) = M.col(0);  // rank-deficient: the SVD
        const Eigen::MatrixXd P = StiefelManifold::polar(M), S = StiefelManifold::polar_svd(M);
        if (trial % 4 != 3) {
          EXPECT_LT((P - S).norm(), 1e-12) << "d " << d << " r " << r << " trial " << trial;
        }
        EXPECT_LT((P.transpose() * P - Eigen::MatrixXd::Identity(d, d)).norm(), 1e-14);
      }
}

TEST(Stiefel, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(2);
  for (int d : {2, 3})
    for (int r = d; r <= d + 2; ++r) {
      const StiefelManifold M(d, r);
      const int a = M.AmbientSize(), t = M.TangentSize();
      const Eigen::MatrixXd Y = random_stiefel(d, r, rng);
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(a, t), Jm(t, a);
      ASSERT_TRUE(M.PlusJacobian(Y.data(), J.data()));
      ASSERT_TRUE(M.MinusJacobian(Y.data(), Jm.data()));
      const double h = 1e-6;
      for (int k = 0; k < t; ++k) {
        Eigen::VectorXd dp = Eigen::VectorXd::Zero(t), dm = Eigen::VectorXd::Zero(t);
        dp(k) = h;
        dm(k) = -h;
        Eigen::MatrixXd Zp(r, d), Zm(r, d);
        M.Plus(Y.data(), dp.data(), Zp.data());
        M.Plus(Y.data(), dm.data(), Zm.data());
        const Eigen::MatrixXd col = (Zp - Zm) / (2 * h);
        EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(col.data(), a) - J.col(k)).norm(), 1e-8);
      }
      EXPECT_LT((Jm * J - Eigen::MatrixXd::Identity(t, t)).norm(), 1e-12);
    }
}

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// cf's residuals and its Jacobian for each parameter block (row-major, Ceres's layout) at p.
bool evaluate(const ::ceres::CostFunction& cf, const std::vector<const double*>& p, Eigen::VectorXd& residuals,
              std::vector<RowMajorMatrix>& jacobians) {
  const auto& sizes = cf.parameter_block_sizes();
  residuals.resize(cf.num_residuals());
  jacobians.resize(sizes.size());
  std::vector<double*> pointers;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jacobians[b].resize(cf.num_residuals(), sizes[b]);
    pointers.push_back(jacobians[b].data());
  }
  return cf.Evaluate(p.data(), residuals.data(), pointers.data());
}

// The edge residual written out entry by entry on any scalar, for ceres::Jet automatic
// differentiation: [√κ (Y_j − Y_i R̃); √τ (t_j − t_i − Y_i t̃)], parameters [vec(Y); t].
struct LiftedEdgeResidual {
  Eigen::MatrixXd R;
  Eigen::VectorXd t;
  double kappa, tau;
  int r;
  template <typename T>
  bool operator()(T const* const* p, T* res) const {
    const int d = static_cast<int>(R.rows()), rd = r * d;
    for (int k = 0; k < d; ++k)
      for (int a = 0; a < r; ++a) {
        T yr = T(0);
        for (int l = 0; l < d; ++l) yr += p[0][l * r + a] * R(l, k);
        res[k * r + a] = std::sqrt(kappa) * (p[1][k * r + a] - yr);
      }
    for (int a = 0; a < r; ++a) {
      T yt = T(0);
      for (int l = 0; l < d; ++l) yt += p[0][l * r + a] * t(l);
      res[rd + a] = std::sqrt(tau) * (p[1][rd + a] - p[0][rd + a] - yt);
    }
    return true;
  }
};

}  // namespace

// The edge residual's squared norm is the lifted cost κ ‖Y_j − Y_i R̃‖² + τ ‖t_j − t_i − Y_i t̃‖², and
// its Jacobians match central differences and ceres::Jet automatic differentiation.
TEST(CertifyResiduals, ResidualIsTheLiftedCostAndJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int d : {2, 3})
    for (int r = d; r <= d + 2; ++r) {
      const Eigen::MatrixXd R = random_stiefel(d, d, rng);
      Eigen::VectorXd tm(d);
      for (int k = 0; k < d; ++k) tm(k) = n(rng);
      const double kappa = 2.5, tau = 7.0;
      const pgo::certify_detail::LiftedEdgeCost cf(R, tm, kappa, tau, r);
      const auto& sizes = cf.parameter_block_sizes();
      ASSERT_EQ(sizes.size(), 2u);
      std::vector<Eigen::VectorXd> x(sizes.size());
      std::vector<const double*> p;
      for (size_t b = 0; b < sizes.size(); ++b) {
        ASSERT_EQ(sizes[b], r * d + r);
        x[b].resize(sizes[b]);
        for (int k = 0; k < sizes[b]; ++k) x[b](k) = n(rng);
        p.push_back(x[b].data());
      }
      const int m = cf.num_residuals();
      std::vector<RowMajorMatrix> J;
      Eigen::VectorXd res;
      ASSERT_TRUE(evaluate(cf, p, res, J));
      const Eigen::Map<const Eigen::MatrixXd> Yi(x[0].data(), r, d), Yj(x[1].data(), r, d);
      const Eigen::VectorXd ti = x[0].tail(r), tj = x[1].tail(r);
      const double lifted = kappa * (Yj - Yi * R).squaredNorm() + tau * (tj - ti - Yi * tm).squaredNorm();
      EXPECT_NEAR(res.squaredNorm(), lifted, 1e-12 * lifted);
      for (size_t b = 0; b < sizes.size(); ++b)
        for (int k = 0; k < sizes[b]; ++k) {
          const double h = 1e-6, keep = x[b](k);
          Eigen::VectorXd rp(m), rm(m);
          x[b](k) = keep + h;
          cf.Evaluate(p.data(), rp.data(), nullptr);
          x[b](k) = keep - h;
          cf.Evaluate(p.data(), rm.data(), nullptr);
          x[b](k) = keep;
          EXPECT_LT(((rp - rm) / (2 * h) - J[b].col(k)).norm(), 1e-7);
        }
      ::ceres::DynamicAutoDiffCostFunction<LiftedEdgeResidual, 4> autodiff(
          new LiftedEdgeResidual{R, tm, kappa, tau, r});
      autodiff.AddParameterBlock(r * d + r);
      autodiff.AddParameterBlock(r * d + r);
      autodiff.SetNumResiduals(m);
      std::vector<RowMajorMatrix> Ja;
      Eigen::VectorXd resa;
      ASSERT_TRUE(evaluate(autodiff, p, resa, Ja));
      EXPECT_LT((resa - res).norm(), 1e-14 * (1 + res.norm()));
      for (size_t b = 0; b < sizes.size(); ++b)
        EXPECT_LT((Ja[b] - J[b]).norm(), 1e-14 * (1 + J[b].norm())) << "block " << b << ", d " << d << ", r " << r;
    }
}

TEST(CertifyData, CostOfTheDataMatrixIsTheChordalCost) {
  // tr(Q RᵀR) with the translations eliminated equals f(R, t) at the optimal t, and f at any other
  // t is larger.
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto& g = syn.graph;
  const auto ms = pgo::certify_detail::measurements(g);
  const int n = static_cast<int>(g.vertices.size());
  const pgo::certify_detail::DataMatrix<3> data(n, 0, ms);
  Eigen::MatrixXd X(3 * n, 3);
  for (int v = 0; v < n; ++v)
    X.middleRows(3 * v, 3) = pgo::PoseTraits<3>::rotation_matrix(g.vertices[v].pose).transpose();
  const Eigen::MatrixXd T = data.optimal_translations(X);
  auto h = g;
  for (int v = 1; v < n; ++v) h.vertices[v].pose.t = T.row(data.translation_index(v)).transpose();
  h.vertices[0].pose.t.setZero();
  const double f = data.cost(X);
  EXPECT_NEAR(pgo::chordal_cost(h), f, 1e-9 * f);
  EXPECT_GT(pgo::chordal_cost(g), f);  // the dead reckoning's translations are not the optimal ones
}

TEST(Certify, SyntheticSphereIsCertifiedAtRankThree) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto g = syn.graph;
  const pgo::CertifySummary s = pgo::certify_pose_graph(g);
  ASSERT_TRUE(s.certified) << "lambda_min " << s.lambda_min;
  EXPECT_EQ(s.rank, 3);
  EXPECT_GE(s.lambda_min, -s.eigenvalue_tolerance);
  EXPECT_GE(s.suboptimality_bound, -1e-9 * s.rounded_cost);
  EXPECT_LT(s.suboptimality_bound, 1e-8 * s.rounded_cost);
  EXPECT_NEAR(pgo::chordal_cost(g), s.rounded_cost, 1e-9 * s.rounded_cost);
  // Weak duality: a lower bound below the rounded cost, and close to it.
  EXPECT_LE(s.dual_lower_bound, s.rounded_cost);
  EXPECT_GT(s.dual_lower_bound, s.rounded_cost * (1 - 1e-6));
  // The anchor (vertex 0) keeps its pose.
  EXPECT_LT((g.vertices[0].pose.t - syn.graph.vertices[0].pose.t).norm(), 1e-12);
  // No other start reaches a lower chordal cost: a local solve of the geodesic cost from the
  // dead reckoning and from the chordal start both end at or above f*.
  for (auto init : {pgo::InitKind::kOdometry, pgo::InitKind::kChordal}) {
    auto h = syn.graph;
    pgo::PoseGraphOptions opt;
    opt.init = init;
    pgo::optimize_pose_graph(h, opt);
    EXPECT_GE(pgo::chordal_cost(h), s.rounded_cost * (1 - 1e-9));
  }
}

TEST(Certify, TwoDimensionalGridIsCertified) {
  auto g = make_grid_2d(0.05);
  const pgo::CertifySummary s = pgo::certify_pose_graph(g);
  ASSERT_TRUE(s.certified) << "lambda_min " << s.lambda_min;
  EXPECT_EQ(s.dimension, 2);
  EXPECT_GE(s.suboptimality_bound, -1e-9 * s.rounded_cost);
  EXPECT_LT(s.suboptimality_bound, 1e-8 * s.rounded_cost);
  EXPECT_NEAR(pgo::chordal_cost(g), s.rounded_cost, 1e-9 * s.rounded_cost);
}

// The loose Levenberg-Marquardt solve with Newton steps after it, and Levenberg-Marquardt alone
// (without Newton steps it goes on to the fallback tolerance, 1e-5, and then to 1e-9): the same
// certified optimum.
TEST(Certify, NewtonStepsAndLevenbergMarquardtAloneReachTheSameOptimum) {
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto a = syn.graph, b = syn.graph;
  const pgo::CertifySummary with = pgo::certify_pose_graph(a);
  pgo::CertifyOptions opt;
  opt.newton_steps = 0;
  opt.fallback_function_tolerance = 1e-9;
  const pgo::CertifySummary alone = pgo::certify_pose_graph(b, opt);
  ASSERT_TRUE(with.certified && alone.certified);
  EXPECT_GT(with.levels[0].newton_steps, 0);
  EXPECT_EQ(alone.levels[0].newton_steps, 0);
  EXPECT_GT(alone.levels[0].iterations, with.levels[0].iterations);
  EXPECT_NEAR(alone.relaxation_cost, with.relaxation_cost, 1e-8 * with.relaxation_cost);
  EXPECT_NEAR(alone.rounded_cost, with.rounded_cost, 1e-8 * with.rounded_cost);
}

// One Levenberg-Marquardt iteration before the Newton steps (the default) and Levenberg-Marquardt
// to its relative-decrease tolerance first: the same certified optimum, in 3-D and 2-D.
TEST(Certify, OneIterationOrManyBeforeNewtonReachTheSameOptimum) {
  const auto check = [](auto g) {
    auto a = g, b = g;
    const pgo::CertifySummary one = pgo::certify_pose_graph(a);
    pgo::CertifyOptions opt;
    opt.iterations_before_newton = opt.max_iterations;
    const pgo::CertifySummary many = pgo::certify_pose_graph(b, opt);
    ASSERT_TRUE(one.certified && many.certified);
    ASSERT_EQ(one.levels.size(), 1u);
    EXPECT_EQ(one.levels[0].iterations, 1);  // the Newton steps converged from there
    EXPECT_GT(one.levels[0].newton_steps, 0);
    EXPECT_GE(many.levels[0].iterations, one.levels[0].iterations);
    EXPECT_NEAR(one.relaxation_cost, many.relaxation_cost, 1e-9 * many.relaxation_cost);
    EXPECT_NEAR(one.rounded_cost, many.rounded_cost, 1e-9 * many.rounded_cost);
    for (size_t v = 0; v < a.vertices.size(); ++v)
      EXPECT_LT((a.vertices[v].pose.t - b.vertices[v].pose.t).norm(), 1e-6) << "vertex " << v;
  };
  check(pgo::make_sphere_graph(small_sphere()).graph);
  check(make_grid_2d(0.05));
}

// The sparse Cholesky factorisation the certificate's test relies on: a matrix that is not
// positive definite fails, one that is succeeds, in CHOLMOD's simplicial and supernodal
// factorisations (CHOLMOD's simplicial LDLᵀ, its default, accepts some indefinite matrices).
TEST(CertifyCholesky, ReportsIndefiniteMatricesInBothFactorisations) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  // Symmetric band matrices: bandwidth 1 (few flops per nonzero of L: simplicial) and 150
  // (dense blocks: supernodal).
  for (const int band : {1, 150}) {
    const int n = 300;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = std::max(0, i - band); j <= i; ++j) A(i, j) = A(j, i) = normal(rng);
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues()(0);
    const double spread = A.norm();
    for (const double offset : {-1e-6, 1e-6}) {  // shifted to λ_min ∓ 1e-6·‖A‖
      const Eigen::MatrixXd S = A - (lambda_min + offset * spread) * Eigen::MatrixXd::Identity(n, n);
      const Eigen::SparseMatrix<double> sparse = S.sparseView();
      const pgo::cholesky_detail::SparseLLT llt(sparse);
      EXPECT_EQ(llt.info() == Eigen::Success, offset < 0) << "band " << band << ", offset " << offset;
#ifdef KINEMA_HAVE_CHOLMOD
      EXPECT_EQ(llt.supernodal(), band > 1) << "band " << band;
#endif
    }
  }
}

// The certified solve's systems are analysed in an elimination order computed on the graph's
// vertices (fill_reducing_order, expanded to each vertex's scalars): the factorisation in that
// order solves as the one in CHOLMOD's own order, and fails on the same indefinite matrices; an
// order that is not a permutation falls back to CHOLMOD's own.
TEST(CertifyCholesky, AGivenEliminationOrderFactorisesAsTheDefaultOne) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> pick(0, 199);
  const int nodes = 200, block = 3, n = nodes * block;
  // A random graph (a ring and 300 chords) with a dense 3 × 3 block per vertex and per edge.
  std::vector<std::pair<int, int>> edges;
  for (int v = 0; v < nodes; ++v) edges.emplace_back(v, (v + 1) % nodes);
  for (int k = 0; k < 300; ++k) {
    const int a = pick(rng), b = pick(rng);
    if (a != b) edges.emplace_back(a, b);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [a, b] : edges)
    for (int i = 0; i < block; ++i)
      for (int j = 0; j < block; ++j) {
        const double w = normal(rng);
        A(block * a + i, block * b + j) += w;
        A(block * b + j, block * a + i) += w;
      }
  std::vector<Eigen::Triplet<double>> links;
  for (int v = 0; v < nodes; ++v) links.emplace_back(v, v, 1.0);
  for (const auto& [a, b] : edges) links.emplace_back(std::max(a, b), std::min(a, b), 1.0);
  Eigen::SparseMatrix<double> pattern(nodes, nodes);
  pattern.setFromTriplets(links.begin(), links.end());
  const std::vector<int> node_order = pgo::cholesky_detail::fill_reducing_order(pattern);
  std::vector<int> sorted = node_order, identity(nodes);
  std::sort(sorted.begin(), sorted.end());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
  std::vector<int> order;
  for (const int v : node_order)
    for (int i = 0; i < block; ++i) order.push_back(block * v + i);
  std::vector<int> not_a_permutation = order;
  not_a_permutation[1] = not_a_permutation[0];
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues()(0);
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  for (const double offset : {-1e-6, 1e-6}) {  // shifted to λ_min ∓ 1e-6·‖A‖
    const Eigen::MatrixXd S = A - (lambda_min + offset * A.norm()) * Eigen::MatrixXd::Identity(n, n);
    const Eigen::SparseMatrix<double> sparse = S.sparseView();
    const pgo::cholesky_detail::SparseLLT own(sparse);
    ASSERT_EQ(own.info() == Eigen::Success, offset < 0) << "offset " << offset;
    for (const auto* given : {&order, &not_a_permutation}) {
      pgo::cholesky_detail::SparseLLT llt;
      llt.analyzePattern(sparse, *given);
      llt.factorize(sparse);
      ASSERT_EQ(llt.info() == Eigen::Success, offset < 0) << "offset " << offset;
      if (offset > 0) continue;
      const Eigen::VectorXd x = llt.solve(b), y = own.solve(b);
      EXPECT_LT((x - y).norm(), 1e-6 * y.norm());
      EXPECT_LT((S * x - b).norm(), 1e-9 * S.norm() * x.norm());
    }
  }
}

TEST(Certify, ExactMeasurementsGiveZeroCost) {
  auto g = make_grid_2d(0.0);
  const auto s = pgo::certify_pose_graph(g);
  EXPECT_TRUE(s.certified);
  EXPECT_LT(s.rounded_cost, 1e-16 * g.edges.size() + 1e-18);
}

TEST(Certify, StaircaseEscapesATwistedRing) {
  // A ring of 12 planar poses whose measurements are all the identity, started with the rotations
  // wound once around the circle (θ_k = 2πk/12): a critical point of the rank-2 problem (a local
  // minimum of the rotations on the ring), not the optimum. The certificate fails there with a
  // negative eigenvalue; the step along its eigenvector in rank 3 unwinds the ring to the global
  // optimum, cost 0, which is certified.
  const int n = 12;
  io::PoseGraph<2> g;
  for (int k = 0; k < n; ++k) {
    io::G2oVertex<2> v;
    v.id = k;
    v.pose.theta = 2 * 3.14159265358979323846 * k / n;
    g.vertices.push_back(v);
  }
  g.reindex();
  for (int k = 0; k < n; ++k) {
    io::G2oEdge<2> e;
    e.from = k;
    e.to = (k + 1) % n;
    g.edges.push_back(e);
  }
  pgo::CertifyOptions opt;
  opt.chordal_start = false;
  const auto s = pgo::certify_pose_graph(g, opt);
  ASSERT_GE(s.levels.size(), 2u);
  EXPECT_EQ(s.levels[0].rank, 2);
  EXPECT_FALSE(s.levels[0].certified);
  EXPECT_LT(s.levels[0].lambda_min, -opt.eigenvalue_tolerance);
  EXPECT_GT(s.levels[0].cost, 1.0);  // 12 · 2 · ‖R(30°) − I‖²_F-ish: far from 0
  EXPECT_TRUE(s.certified);
  EXPECT_LT(s.rounded_cost, 1e-12);
  for (const auto& v : g.vertices)
    EXPECT_NEAR(std::remainder(v.pose.theta - g.vertices[0].pose.theta, 6.283185307179586), 0, 1e-6);
}

TEST(Certify, RandomStartReachesTheSameOptimum) {
  // From random rotations instead of the chordal start: the staircase ends certified at the
  // same optimum.
  auto syn = pgo::make_sphere_graph(small_sphere());
  auto ref = syn.graph;
  const auto s_ref = pgo::certify_pose_graph(ref);
  auto g = syn.graph;
  std::mt19937_64 rng(9);
  for (auto& v : g.vertices) {
    const Eigen::MatrixXd R = random_stiefel(3, 3, rng);
    Eigen::Matrix3d Rm = R;
    if (Rm.determinant() < 0) Rm.col(2) *= -1;
    pgo::PoseTraits<3>::set_rotation(v.pose, Rm);
  }
  pgo::CertifyOptions opt;
  opt.chordal_start = false;
  const auto s = pgo::certify_pose_graph(g, opt);
  ASSERT_TRUE(s.certified) << "lambda_min " << s.lambda_min << " at rank " << s.rank;
  EXPECT_NEAR(s.rounded_cost, s_ref.rounded_cost, 1e-7 * s_ref.rounded_cost);
}

// SE-Sync's objective as its reference implementation builds it from a g2o file: R̃ is Eigen's
// toRotationMatrix() of the printed quaternion q (not normalised; for ‖q‖ = s it is
// s² R(q/s) + (1 − s²) I, not orthonormal), and the connection Laplacian's diagonal blocks are
// κ I_d, which takes ‖R_i R̃‖²_F = d. So its rotation term is κ (2d − 2⟨R_j, R_i R̃⟩), and not
// κ ‖R_j − R_i R̃‖²_F: they differ at first order in 1 − s², unweighted by the residual
// (docs/certified-pose-graph.md, "The g2o quaternions"). Evaluated at g's poses; κ, τ as
// certify_pose_graph derives them; the printed quaternions read again from the file.
double se_sync_objective(const std::filesystem::path& file, const io::PoseGraph<3>& g) {
  std::ifstream in(file);
  std::vector<Eigen::Quaterniond> printed;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string tag;
    int i = 0, j = 0;
    double t[3], q[4];
    if (!(ss >> tag) || tag != "EDGE_SE3:QUAT") continue;
    ss >> i >> j >> t[0] >> t[1] >> t[2] >> q[0] >> q[1] >> q[2] >> q[3];
    printed.emplace_back(q[3], q[0], q[1], q[2]);
  }
  const auto ms = pgo::certify_detail::measurements(g);
  EXPECT_EQ(printed.size(), ms.size());
  double f = 0;
  for (size_t k = 0; k < ms.size() && k < printed.size(); ++k) {
    const auto& m = ms[k];
    const Eigen::Matrix3d Ri = g.vertices[m.i].pose.q.toRotationMatrix();
    const Eigen::Matrix3d Rj = g.vertices[m.j].pose.q.toRotationMatrix();
    const Eigen::Matrix3d Rm = printed[k].toRotationMatrix();  // Eigen's formula, q as printed
    f += m.kappa * (6.0 - 2.0 * (Rj.cwiseProduct(Ri * Rm)).sum()) +
         m.tau * (g.vertices[m.j].pose.t - g.vertices[m.i].pose.t - Ri * m.t).squaredNorm();
  }
  return f;
}

TEST(CertifyData, SmallGrid3DAndTinyGrid3DMatchSeSync) {
  // f* of SE-Sync's reference implementation (commit 9b631b6) on the same files, certified.
  struct Case {
    const char* file;
    double f_star;
  };
  // kinema's own f* (unit quaternions) differs from SE-Sync's objective at first order in the
  // quaternions' rounding (tinyGrid3D: 1.1e-6 relative); SE-Sync's objective evaluated at
  // kinema's certified poses is SE-Sync's f* up to second order, and agrees with the reference
  // to 1e-8 (tinyGrid3D 2.2e-9, smallGrid3D 7e-12 when measured).
  for (const Case c : {Case{"tinyGrid3D.g2o", 18.519386873074339}, Case{"smallGrid3D.g2o", 1025.3980207479665}}) {
    const auto path = data_file(c.file);
    KINEMA_SKIP_WITHOUT_SHARED_DATA(path);
    auto f = io::read_g2o(path.string());
    ASSERT_EQ(f.dimension, 3);
    const auto s = pgo::certify_pose_graph(f.graph3);
    EXPECT_TRUE(s.certified) << c.file << ": lambda_min " << s.lambda_min;
    EXPECT_GE(s.lambda_min, -s.eigenvalue_tolerance) << c.file;
    EXPECT_NEAR(se_sync_objective(path, f.graph3), c.f_star, 1e-8 * c.f_star) << c.file;
    // kinema's own objective (unit quaternions): tinyGrid3D's f* is 1.1e-6 below the reference,
    // the rounding's first-order effect; the same optimum as the poses' direct evaluation.
    EXPECT_NEAR(s.rounded_cost, c.f_star, 2e-6 * c.f_star) << c.file;
    EXPECT_NEAR(s.rounded_cost, pgo::chordal_cost(f.graph3), 1e-10 * c.f_star) << c.file;
    EXPECT_NEAR(s.relaxation_cost, s.rounded_cost, 1e-9 * c.f_star) << c.file;
    EXPECT_LE(s.dual_lower_bound, s.rounded_cost) << c.file;
    EXPECT_GT(s.dual_lower_bound, s.rounded_cost * (1 - 1e-8)) << c.file;
    EXPECT_GE(s.suboptimality_bound, -1e-9 * c.f_star) << c.file;
  }
}

TEST(CertifyBadInput, DisconnectedZeroInformationNaN) {
  auto base = make_grid_2d(0.01);
  {
    auto g = base;
    io::G2oVertex<2> v;
    v.id = 999;
    g.vertices.push_back(v);
    g.reindex();
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g); }, "connected components");
  }
  {
    auto g = base;
    g.edges[3].information.setZero();
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g); }, "not positive definite");
  }
  {
    auto g = base;
    g.edges[2].information(2, 2) = 0;
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g); }, "rotation block");
  }
  {
    auto g = base;
    g.edges[4].measurement.t.x() = std::numeric_limits<double>::quiet_NaN();
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g); }, "non-finite");
  }
  {
    auto g = base;
    g.edges.clear();
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g); }, "no edges");
  }
  {
    auto g = base;
    pgo::CertifyOptions opt;
    opt.eigenvalue_tolerance = -1;
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g, opt); }, "tolerance");
  }
  {
    auto g = base;
    pgo::CertifyOptions opt;
    opt.iterations_before_newton = 0;
    test::expect_invalid_argument([&] { pgo::certify_pose_graph(g, opt); }, "Levenberg-Marquardt iteration");
  }
}
