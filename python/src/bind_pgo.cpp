// The module kinema._kinema_pgo: pose-graph optimisation (include/kinema/pgo/) for
// kinema.PoseGraph (python/kinema/pgo.py). The graph travels as NumPy arrays, becomes a
// kinema::io::PoseGraph here and goes through the same kinema::pgo::optimize_pose_graph and
// marginal_covariances as `kinema pgo`, with the GIL released; with Spectra (KINEMA_HAVE_SPECTRA),
// also kinema::pgo::certify_pose_graph (docs/certified-pose-graph.md) for PoseGraph.certify() and
// optimize(init="certified"). A module of its own, built only with Ceres and against Ceres's
// Eigen (python/CMakeLists.txt says why).
//
// Pose parameters: 3-D (n, 7) tx ty tz qx qy qz qw; 2-D (n, 3) x y θ. Information matrices
// (m, d, d) in kinema's tangent order (ρ, θ), g2o's. Python checks shapes, ids and positive
// definiteness first (with messages in its own terms); the checks here are the library's.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinema/io/g2o.hpp"
#include "kinema/pgo/covariance.hpp"
#include "kinema/pgo/openmp_teams.hpp"
#include "kinema/pgo/pose_graph.hpp"
#ifdef KINEMA_HAVE_SPECTRA
#include "kinema/pgo/certify.hpp"
#endif

namespace nb = nanobind;
using namespace nb::literals;

namespace kinema::python {
namespace {

using Doubles = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using Ints = nb::ndarray<const std::int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using NpArray = nb::ndarray<nb::numpy, double>;
using NpIndex = nb::ndarray<nb::numpy, std::int64_t>;

template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& v, std::initializer_list<std::size_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(heap->data(), shape.size(), shape.begin(), owner);
}

constexpr int params_of(int dimension) { return dimension == 3 ? 7 : 3; }
constexpr int dof_of(int dimension) { return dimension == 3 ? 6 : 3; }

int to_id(std::int64_t v, const char* what) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw std::invalid_argument(std::string(what) + " " + std::to_string(v) + " does not fit a 32-bit vertex id");
  return static_cast<int>(v);
}

void require_shape(const Doubles& a, std::size_t rows, std::size_t cols, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + ")");
}

template <int D>
io::G2oPose<D> pose_from(const double* p);
template <>
io::G2oPose<3> pose_from<3>(const double* p) {
  io::G2oPose<3> out;
  out.t = Eigen::Vector3d(p[0], p[1], p[2]);
  out.q = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).normalized();
  return out;
}
template <>
io::G2oPose<2> pose_from<2>(const double* p) {
  io::G2oPose<2> out;
  out.t = Eigen::Vector2d(p[0], p[1]);
  out.theta = p[2];
  return out;
}
void pose_to(const io::G2oPose<3>& pose, double* p) {
  p[0] = pose.t.x(), p[1] = pose.t.y(), p[2] = pose.t.z();
  p[3] = pose.q.x(), p[4] = pose.q.y(), p[5] = pose.q.z(), p[6] = pose.q.w();
}
void pose_to(const io::G2oPose<2>& pose, double* p) { p[0] = pose.t.x(), p[1] = pose.t.y(), p[2] = pose.theta; }

// The graph of the arrays. values_given false: the vertices are the edges' ids, ascending, at the
// identity (a graph of edges only, as io::read_g2o makes it).
template <int D>
io::PoseGraph<D> graph_from(const Ints& ids, const Doubles& poses, bool values_given, const Ints& from, const Ints& to,
                            const Doubles& measurements, const Doubles& information, const Ints& fixed) {
  constexpr int P = params_of(D), d = dof_of(D);
  io::PoseGraph<D> g;
  const std::size_t n = ids.shape(0), m = from.shape(0);
  if (to.shape(0) != m) throw std::invalid_argument("edges: as many 'to' ids as 'from' ids");
  require_shape(poses, n, P, "poses");
  require_shape(measurements, m, P, "measurements");
  if (information.ndim() != 3 || information.shape(0) != m || information.shape(1) != std::size_t(d) ||
      information.shape(2) != std::size_t(d))
    throw std::invalid_argument("information: expected shape (" + std::to_string(m) + ", " + std::to_string(d) + ", " +
                                std::to_string(d) + ")");
  for (std::size_t k = 0; k < n; ++k)
    g.vertices.push_back({to_id(ids.data()[k], "vertex id"), pose_from<D>(poses.data() + P * k)});
  for (std::size_t k = 0; k < m; ++k) {
    io::G2oEdge<D> e;
    e.from = to_id(from.data()[k], "edge id");
    e.to = to_id(to.data()[k], "edge id");
    e.measurement = pose_from<D>(measurements.data() + P * k);
    e.information = Eigen::Map<const Eigen::Matrix<double, d, d, Eigen::RowMajor>>(information.data() + d * d * k);
    g.edges.push_back(e);
  }
  if (!values_given) {
    std::set<int> seen;
    for (const auto& e : g.edges) seen.insert(e.from), seen.insert(e.to);
    for (int id : seen) g.vertices.push_back({id, io::G2oPose<D>{}});
    g.vertex_values_given = false;
  }
  g.reindex();
  for (std::size_t k = 0; k < fixed.shape(0); ++k) {
    const int id = to_id(fixed.data()[k], "fixed id");
    if (!g.index_of.count(id))
      throw std::invalid_argument("fixed vertex " + std::to_string(id) + " is not in the graph");
    g.fixed.insert(id);
  }
  for (std::size_t k = 0; k < m; ++k) {
    const auto& e = g.edges[k];
    for (int id : {e.from, e.to})
      if (!g.index_of.count(id))
        throw std::invalid_argument("edge " + std::to_string(k) + " (" + std::to_string(e.from) + " -> " +
                                    std::to_string(e.to) + "): vertex " + std::to_string(id) + " is not in the graph");
  }
  return g;
}

template <int D>
nb::tuple g2o_arrays(const io::PoseGraph<D>& g) {
  constexpr int P = params_of(D), d = dof_of(D);
  const std::size_t n = g.vertices.size(), m = g.edges.size();
  std::vector<std::int64_t> ids(n), from(m), to(m), fixed(g.fixed.begin(), g.fixed.end());
  std::vector<double> poses(n * P), meas(m * P), info(m * d * d);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = g.vertices[k].id;
    pose_to(g.vertices[k].pose, poses.data() + P * k);
  }
  for (std::size_t k = 0; k < m; ++k) {
    from[k] = g.edges[k].from;
    to[k] = g.edges[k].to;
    pose_to(g.edges[k].measurement, meas.data() + P * k);
    Eigen::Map<Eigen::Matrix<double, d, d, Eigen::RowMajor>>(info.data() + d * d * k) = g.edges[k].information;
  }
  const std::size_t nf = fixed.size();
  return nb::make_tuple(
      D, to_numpy(std::move(ids), {n}), to_numpy(std::move(poses), {n, std::size_t(P)}), g.vertex_values_given,
      to_numpy(std::move(from), {m}), to_numpy(std::move(to), {m}), to_numpy(std::move(meas), {m, std::size_t(P)}),
      to_numpy(std::move(info), {m, std::size_t(d), std::size_t(d)}), to_numpy(std::move(fixed), {nf}));
}

// A prior on pose i (measurement Z, information Ω) is an edge from a vertex held at the identity,
// r = Log(Z⁻¹ · I⁻¹ · T_i) = Log(Z⁻¹ T_i): a hidden vertex below every id (two below the
// smallest, so that no prior is an odometry edge), fixed, and one edge per prior, appended to g.
// With priors the hidden vertex is the anchor (no user pose is held unless fixed). Returns the
// indices of the prior edges (known inliers for the robust costs).
template <int D>
std::vector<int> add_priors(io::PoseGraph<D>& g, const Ints& prior_ids, const Doubles& prior_poses,
                            const Doubles& prior_information) {
  constexpr int P = params_of(D), d = dof_of(D);
  const std::size_t np = prior_ids.shape(0);
  std::vector<int> edges;
  if (np == 0) return edges;
  require_shape(prior_poses, np, P, "prior poses");
  if (prior_information.ndim() != 3 || prior_information.shape(0) != np)
    throw std::invalid_argument("prior information: expected shape (" + std::to_string(np) + ", d, d)");
  long long lowest = g.vertices.empty() ? 0 : g.vertices.front().id;
  for (const auto& v : g.vertices) lowest = std::min<long long>(lowest, v.id);
  const int hidden = to_id(lowest - 2, "the prior's hidden vertex id");
  g.vertices.push_back({hidden, io::G2oPose<D>{}});
  g.fixed.insert(hidden);
  g.reindex();
  for (std::size_t k = 0; k < np; ++k) {
    io::G2oEdge<D> e;
    e.from = hidden;
    e.to = to_id(prior_ids.data()[k], "prior id");
    if (!g.index_of.count(e.to))
      throw std::invalid_argument("prior " + std::to_string(k) + ": vertex " + std::to_string(e.to) +
                                  " is not in the graph");
    e.measurement = pose_from<D>(prior_poses.data() + P * k);
    e.information =
        Eigen::Map<const Eigen::Matrix<double, d, d, Eigen::RowMajor>>(prior_information.data() + d * d * k);
    edges.push_back(static_cast<int>(g.edges.size()));
    g.edges.push_back(e);
  }
  return edges;
}

struct OptimizeArgs {
  std::string init, robust, known_inliers;
  double robust_threshold = 0, inlier_probability = 0.99;
  int max_iterations = 100, threads = 1;
  bool covariance = false;
};

template <int D>
nb::tuple optimize(io::PoseGraph<D> g, const Ints& prior_ids, const Doubles& prior_poses,
                   const Doubles& prior_information, const OptimizeArgs& a) {
  constexpr int P = params_of(D), d = dof_of(D);
  namespace pgo = kinema::pgo;
  pgo::PoseGraphOptions opt;
  // "certified": the certified optimum of the chordal cost as the start (as `kinema pgo --init
  // certified`), then the ordinary solve from it.
  const pgo::InitChoice start = pgo::parse_init_choice(a.init);
  opt.init = start.kind;
#ifndef KINEMA_HAVE_SPECTRA
  if (start.certified)
    throw std::invalid_argument("init=\"certified\": kinema was built without Spectra (libspectra-dev)");
#endif
  opt.robust = pgo::parse_robust_kind(a.robust);
  opt.known_inliers = pgo::parse_known_inliers(a.known_inliers);
  opt.robust_threshold = a.robust_threshold;
  opt.inlier_probability = a.inlier_probability;
  if (a.max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  if (a.threads < 1) throw std::invalid_argument("threads must be >= 1");
  opt.solver.max_iterations = a.max_iterations;
  opt.solver.threads = a.threads;
  const std::size_t n_user = g.vertices.size(), m_user = g.edges.size();
  opt.known_inlier_edges = add_priors(g, prior_ids, prior_poses, prior_information);
  pgo::PoseGraphSummary s;
  std::vector<pgo::PoseCovariance<D>> cov;
  {
    nb::gil_scoped_release release;
    const pgo::ScopedOpenMPTeams teams(a.threads);  // CHOLMOD's OpenMP teams (pgo/openmp_teams.hpp)
#ifdef KINEMA_HAVE_SPECTRA
    std::optional<pgo::CertifySummary> cert;
    if (start.certified) {
      pgo::CertifyOptions co;
      co.threads = a.threads;
      cert = pgo::certify_pose_graph(g, co);
      opt.initialize = false;
    }
#endif
    s = pgo::optimize_pose_graph(g, opt);
#ifdef KINEMA_HAVE_SPECTRA
    if (cert) {
      s.init = cert->certified ? "certified" : "relaxation (not certified)";
      s.init_seconds = cert->total_seconds;
    }
#endif
    if (a.covariance) {
      pgo::CovarianceOptions co;
      co.excluded_edges = s.outliers;
      co.threads = a.threads;
      for (std::size_t k = 0; k < n_user; ++k) co.ids.push_back(g.vertices[k].id);
      cov = pgo::marginal_covariances(g, co);
    }
  }
  std::vector<double> poses(n_user * P);
  for (std::size_t k = 0; k < n_user; ++k) pose_to(g.vertices[k].pose, poses.data() + P * k);
  nb::dict summary;
  summary["init"] = s.init;
  summary["initial_cost"] = s.initial_cost;
  summary["final_cost"] = s.final_cost;
  summary["robust_cost"] = s.robust_cost;
  summary["inlier_cost"] = s.inlier_cost;
  summary["threshold_squared"] = s.threshold_squared;
  summary["iterations"] = s.iterations;
  summary["successful_steps"] = s.successful_steps;
  summary["solves"] = s.solves;
  summary["gnc_iterations"] = s.gnc_iterations;
  summary["gnc_final_mu"] = s.gnc_final_mu;
  summary["polish_rounds"] = s.polish_rounds;
  summary["polish_changes"] = s.polish_changes;
  summary["deletions"] = s.deletions;
  summary["studentised_deletions"] = s.studentised_deletions;
  summary["insertions"] = s.insertions;
  summary["chordal_restart"] = s.chordal_restart;
  summary["known_inliers"] = s.known_inliers;
  summary["converged"] = s.converged;
  summary["iteration_cap_reached"] = s.iteration_cap_reached;
  summary["termination"] = s.termination;
  summary["init_seconds"] = s.init_seconds;
  summary["solve_seconds"] = s.solve_seconds;
  summary["repaired_information"] = s.whitening.repaired;
  std::vector<std::int64_t> outliers;
  for (int k : s.outliers)
    if (static_cast<std::size_t>(k) < m_user) outliers.push_back(k);  // priors are known inliers
  summary["outliers"] = outliers;
  std::optional<NpArray> covariances;
  if (a.covariance) {
    std::vector<double> c(n_user * d * d);
    for (std::size_t k = 0; k < n_user; ++k)
      Eigen::Map<Eigen::Matrix<double, d, d, Eigen::RowMajor>>(c.data() + d * d * k) = cov[k].covariance;
    covariances = to_numpy(std::move(c), {n_user, std::size_t(d), std::size_t(d)});
  }
  return nb::make_tuple(to_numpy(std::move(poses), {n_user, std::size_t(P)}), summary, covariances);
}

#ifdef KINEMA_HAVE_SPECTRA
// kinema::pgo::certify_pose_graph on the graph (priors as in optimize): (poses of the user's
// vertices, rounded; the certificate as a dict with the fields of `kinema pgo --certify --json`).
template <int D>
nb::tuple certify(io::PoseGraph<D> g, const Ints& prior_ids, const Doubles& prior_poses,
                  const Doubles& prior_information, double tolerance, int max_rank, int threads) {
  constexpr int P = params_of(D);
  namespace pgo = kinema::pgo;
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  pgo::CertifyOptions opt;
  opt.eigenvalue_tolerance = tolerance;
  opt.max_rank = max_rank;
  opt.threads = threads;
  const std::size_t n_user = g.vertices.size();
  add_priors(g, prior_ids, prior_poses, prior_information);
  pgo::CertifySummary s;
  {
    nb::gil_scoped_release release;
    const pgo::ScopedOpenMPTeams teams(threads);
    s = pgo::certify_pose_graph(g, opt);
  }
  std::vector<double> poses(n_user * P);
  for (std::size_t k = 0; k < n_user; ++k) pose_to(g.vertices[k].pose, poses.data() + P * k);
  nb::dict c;
  c["certified"] = s.certified;
  c["rank"] = s.rank;
  c["lambda_min"] = s.lambda_min;
  c["eigenvalue_tolerance"] = s.eigenvalue_tolerance;
  c["relaxation_cost"] = s.relaxation_cost;
  c["chordal_cost"] = s.rounded_cost;
  c["suboptimality_bound"] = s.suboptimality_bound;
  c["dual_lower_bound"] = s.dual_lower_bound;
  c["init_seconds"] = s.init_seconds;
  c["solve_seconds"] = s.solve_seconds;
  c["certificate_seconds"] = s.certificate_seconds;
  c["total_seconds"] = s.total_seconds;
  nb::list levels;
  for (const auto& l : s.levels) {
    nb::dict d;
    d["rank"] = l.rank;
    d["cost"] = l.cost;
    d["lambda_min"] = l.lambda_min;
    d["certified"] = l.certified;
    d["iterations"] = l.iterations;
    d["newton_steps"] = l.newton_steps;
    d["seconds"] = l.seconds;
    levels.append(d);
  }
  c["levels"] = levels;
  return nb::make_tuple(to_numpy(std::move(poses), {n_user, std::size_t(P)}), c);
}
#endif

}  // namespace

}  // namespace kinema::python

NB_MODULE(_kinema_pgo, m) {
  using namespace kinema::python;
  namespace io = kinema::io;
  m.doc() = "kinema's pose-graph optimiser (use kinema.PoseGraph).";
  m.def(
      "read_g2o",
      [](const std::string& path) {
        io::G2oFile f;
        {
          nb::gil_scoped_release release;
          try {
            f = io::read_g2o(path);
          } catch (const io::ParseError& e) {
            throw std::invalid_argument(e.what());
          }
        }
        return f.dimension == 3 ? g2o_arrays(f.graph3) : g2o_arrays(f.graph2);
      },
      "path"_a, "Reads a g2o file: (dimension, ids, poses, values_given, from, to, measurements, information, fixed).");
  m.def(
      "write_g2o",
      [](const std::string& path, int dimension, const Ints& ids, const Doubles& poses, const Ints& from,
         const Ints& to, const Doubles& measurements, const Doubles& information, const Ints& fixed) {
        if (dimension == 3) {
          const auto g = graph_from<3>(ids, poses, true, from, to, measurements, information, fixed);
          nb::gil_scoped_release release;
          io::write_g2o(path, g);
        } else if (dimension == 2) {
          const auto g = graph_from<2>(ids, poses, true, from, to, measurements, information, fixed);
          nb::gil_scoped_release release;
          io::write_g2o(path, g);
        } else {
          throw std::invalid_argument("dimension must be 2 or 3");
        }
      },
      "path"_a, "dimension"_a, "ids"_a, "poses"_a, "edge_from"_a, "edge_to"_a, "measurements"_a, "information"_a,
      "fixed"_a, "Writes a pose graph as a g2o file.");
  m.def(
      "optimize",
      [](int dimension, const Ints& ids, const Doubles& poses, bool values_given, const Ints& from, const Ints& to,
         const Doubles& measurements, const Doubles& information, const Ints& fixed, const Ints& prior_ids,
         const Doubles& prior_poses, const Doubles& prior_information, const std::string& init,
         const std::string& robust, double robust_threshold, double inlier_probability,
         const std::string& known_inliers, int max_iterations, int threads,
         bool covariance) -> std::tuple<NpArray, nb::dict, std::optional<NpArray>> {
        OptimizeArgs a{init,           robust,  known_inliers, robust_threshold, inlier_probability,
                       max_iterations, threads, covariance};
        nb::tuple t;
        if (dimension == 3)
          t = optimize<3>(graph_from<3>(ids, poses, values_given, from, to, measurements, information, fixed),
                          prior_ids, prior_poses, prior_information, a);
        else if (dimension == 2)
          t = optimize<2>(graph_from<2>(ids, poses, values_given, from, to, measurements, information, fixed),
                          prior_ids, prior_poses, prior_information, a);
        else
          throw std::invalid_argument("dimension must be 2 or 3");
        return {nb::cast<NpArray>(t[0]), nb::cast<nb::dict>(t[1]), nb::cast<std::optional<NpArray>>(t[2])};
      },
      "dimension"_a, "ids"_a, "poses"_a, "values_given"_a, "edge_from"_a, "edge_to"_a, "measurements"_a,
      "information"_a, "fixed"_a, "prior_ids"_a, "prior_poses"_a, "prior_information"_a, "init"_a, "robust"_a,
      "robust_threshold"_a, "inlier_probability"_a, "known_inliers"_a, "max_iterations"_a, "threads"_a, "covariance"_a,
      "Optimises a pose graph (kinema::pgo::optimize_pose_graph): (poses, summary, covariances or None).");
#ifdef KINEMA_HAVE_SPECTRA
  m.attr("has_certify") = true;
  m.def(
      "certify",
      [](int dimension, const Ints& ids, const Doubles& poses, bool values_given, const Ints& from, const Ints& to,
         const Doubles& measurements, const Doubles& information, const Ints& fixed, const Ints& prior_ids,
         const Doubles& prior_poses, const Doubles& prior_information, double tolerance, int max_rank,
         int threads) -> std::tuple<NpArray, nb::dict> {
        nb::tuple t;
        if (dimension == 3)
          t = certify<3>(graph_from<3>(ids, poses, values_given, from, to, measurements, information, fixed), prior_ids,
                         prior_poses, prior_information, tolerance, max_rank, threads);
        else if (dimension == 2)
          t = certify<2>(graph_from<2>(ids, poses, values_given, from, to, measurements, information, fixed), prior_ids,
                         prior_poses, prior_information, tolerance, max_rank, threads);
        else
          throw std::invalid_argument("dimension must be 2 or 3");
        return {nb::cast<NpArray>(t[0]), nb::cast<nb::dict>(t[1])};
      },
      "dimension"_a, "ids"_a, "poses"_a, "values_given"_a, "edge_from"_a, "edge_to"_a, "measurements"_a,
      "information"_a, "fixed"_a, "prior_ids"_a, "prior_poses"_a, "prior_information"_a, "tolerance"_a, "max_rank"_a,
      "threads"_a, "Certifies a pose graph (kinema::pgo::certify_pose_graph): (rounded poses, certificate).");
#else
  m.attr("has_certify") = false;
#endif
}
