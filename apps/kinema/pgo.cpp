// `kinema pgo`: pose-graph optimisation of a g2o file (or of an embedded synthetic sphere) with
// Ceres and kinema's analytic SE(3)/SE(2) residuals: a front end of kinema::pgo::optimize_pose_graph
// (pgo/pose_graph.hpp; docs/pose-graph.md); Sim(3) graphs (g2o's EXPMAP records) through
// kinema::pgo::optimize_sim3_pose_graph (pgo/sim3_pose_graph.hpp).
//
//   kinema pgo [FILE.g2o] [--init chordal|odometry|certified] [--robust none|huber|cauchy|gnc]
//              [--certify [--certify-tolerance ETA] [--certify-max-rank R]]
//              [--robust-threshold C] [--inlier-probability P] [--known-inliers odometry|none]
//              [--gnc-mu-step F] [--gnc-max-iterations N] [--gnc-snooping-level A] [--gnc-deletion-rounds N]
//              [--gnc-insertion-rounds N] [--max-iterations N]
//              [--output OUT.g2o [--drop-outliers]] [--covariance COV.txt] [--plot OUT.png] [--threads N]
//              [--write-initial INIT.g2o] [--json SUMMARY.json] [--rings N] [--per-ring N]
//              [--sigma-rotation S] [--sigma-translation S]
//              [--initial-trust-radius R] [--quiet] [--ceres-report]
// Exit status: 0 converged, 1 plot failed, 2 bad input, 3 not converged (iteration cap reached).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common.hpp"
#include "pgo_certify.hpp"
#include "kinema/io/g2o.hpp"
#include "kinema/io/g2o_sim3.hpp"
#include "kinema/pgo/covariance.hpp"
#include "kinema/pgo/openmp_teams.hpp"
#include "kinema/pgo/pose_graph.hpp"
#include "kinema/pgo/sim3_pose_graph.hpp"
#include "kinema/pgo/synthetic.hpp"

#ifndef KINEMA_PLOT_SCRIPT
#define KINEMA_PLOT_SCRIPT "plot_pgo.py"
#endif

namespace kinema::cli {
namespace {

// Exit status: 0 converged; 1 the plot failed; 2 bad input or options; 3 not converged (an
// iteration cap was reached; the outputs are written all the same).
constexpr int kNotConverged = 3;

struct PgoArgs {
  std::string file;
  std::string init = "chordal";
  std::string robust = "none";
  double robust_threshold = 0;
  double inlier_probability = 0.99;
  std::string known_inliers = "odometry";
  double gnc_mu_step = 1.4;
  double gnc_snooping_level = pgo::GncOptions{}.snooping_level;
  int gnc_deletion_rounds = pgo::GncOptions{}.deletion_rounds;
  int gnc_insertion_rounds = pgo::GncOptions{}.insertion_rounds;
  int gnc_max_iterations = 100;
  bool gnc_least_squares_first = false;
  bool drop_outliers = false;
  int max_iterations = 100;
  std::string output, plot, write_initial, json, covariance;
  int threads = 1;
  double trust_radius = 1e12;
  bool quiet = false;
  bool ceres_report = false;
  int rings = 20, per_ring = 50;
  double sigma_rotation = kinema::pgo::SphereOptions{}.sigma_rotation;
  double sigma_translation = kinema::pgo::SphereOptions{}.sigma_translation;
  CertifyArgs certify;  // --certify, --init certified (docs/certified-pose-graph.md)
};

// The plotting script: $KINEMA_PLOT_SCRIPT, else the one beside the sources (build tree), else
// an installed copy.
std::string plot_script() { return find_script("KINEMA_PLOT_SCRIPT", KINEMA_PLOT_SCRIPT, "plot_pgo.py"); }

template <int D>
void write_positions(std::ostream& os, const char* label, const kinema::io::PoseGraph<D>& g) {
  os.precision(10);
  for (const auto& v : g.vertices) {
    os << label;
    for (int k = 0; k < D; ++k) os << ',' << v.pose.t(k);
    os << '\n';
  }
}

template <int D>
int plot(const PgoArgs& a, const kinema::io::PoseGraph<D>& initial, const kinema::io::PoseGraph<D>& optimized,
         const std::string& title) {
  const std::filesystem::path csv = std::filesystem::path(a.plot).replace_extension(".trajectories.csv");
  {
    std::ofstream os(csv);
    if (!os) {
      std::cerr << "kinema pgo: cannot write " << csv << " for the plot\n";
      return 1;
    }
    os << "# kinema pgo trajectories: label,x,y" << (D == 3 ? ",z" : "") << '\n';
    write_positions(os, "initial", initial);
    write_positions(os, "optimized", optimized);
  }
  const char* py = std::getenv("KINEMA_PYTHON");
  const std::string cmd = shell_quote(py ? py : "python3") + " " + shell_quote(plot_script()) + " " +
                          shell_quote(csv.string()) + " " + shell_quote(a.plot) + " " + shell_quote(title);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "kinema pgo: plotting failed (" << cmd << " returned " << rc
              << "); it needs Python 3 with matplotlib: set KINEMA_PYTHON to such an interpreter. "
              << "The trajectories are in " << csv << "\n";
    return 1;
  }
  std::cout << "plot: " << a.plot << " (data " << csv.string() << ")\n";
  return 0;
}

// A short list of the outlier edges: "i→j (line L)".
template <int D>
std::string outlier_list(const kinema::io::PoseGraph<D>& g, const std::vector<int>& outliers, size_t at_most) {
  std::string out;
  for (size_t n = 0; n < outliers.size() && n < at_most; ++n) {
    const auto& e = g.edges[outliers[n]];
    out += (n ? ", " : "") + std::to_string(e.from) + "->" + std::to_string(e.to);
    if (e.line > 0) out += " (line " + std::to_string(e.line) + ")";
  }
  if (outliers.size() > at_most) out += ", ... (all in --json)";
  return out;
}

// The first lines of the summary, the same for SE(2)/SE(3) and Sim(3) graphs: sizes, the
// information matrices' whitening, the start and the costs.
template <class Summary>
void print_summary_head(const Summary& s, const std::string& init, double init_seconds) {
  const auto& w = s.whitening;
  std::printf("\nsummary\n");
  std::printf("  poses / edges / fixed   %d / %d / %d\n", s.poses, s.edges, s.fixed);
  std::printf(
      "  information matrices    %d: %d repaired (%d indefinite, %d asymmetric), %d rank-deficient,"
      " smallest eigenvalue %.3e\n",
      w.matrices, w.repaired, w.indefinite, w.asymmetric, w.rank_deficient, w.min_eigenvalue);
  std::printf("  initialisation          %s (%.4f s)\n", init.c_str(), init_seconds);
  std::printf("  initial cost            %.10e\n", s.initial_cost);
  std::printf("  final cost              %.10e\n", s.final_cost);
}

template <int D>
int run(PgoArgs& a, kinema::io::PoseGraph<D> g, const std::string& name, Clock::time_point t_start) {
  namespace pgo = kinema::pgo;
  pgo::PoseGraphOptions opt;
  const pgo::InitChoice start = pgo::parse_init_choice(a.init);
  const bool certified_start = a.certify.certify || start.certified;
  opt.init = certified_start ? pgo::InitKind::kChordal : start.kind;
  opt.robust = pgo::parse_robust_kind(a.robust);
  opt.robust_threshold = a.robust_threshold;
  opt.inlier_probability = a.inlier_probability;
  opt.known_inliers = pgo::parse_known_inliers(a.known_inliers);
  opt.gnc.mu_step = a.gnc_mu_step;
  opt.gnc.snooping_level = a.gnc_snooping_level;
  opt.gnc.deletion_rounds = a.gnc_deletion_rounds;
  opt.gnc.insertion_rounds = a.gnc_insertion_rounds;
  opt.gnc.max_iterations = a.gnc_max_iterations;
  opt.gnc.least_squares_first = a.gnc_least_squares_first;
  opt.solver.max_iterations = a.max_iterations;
  opt.solver.threads = a.threads;
  opt.solver.initial_trust_region_radius = a.trust_radius;
  // A line per Levenberg-Marquardt iteration; with GNC (tens of solves), a line per GNC step instead.
  opt.solver.log = a.quiet || opt.robust == pgo::RobustKind::kGnc ? nullptr : &std::cout;
  opt.gnc_log = a.quiet ? nullptr : &std::cout;
  std::string report;
  if (a.ceres_report) opt.solver.full_report = &report;

  const bool values_given = g.vertex_values_given;
  const auto t_init = Clock::now();
  std::optional<CertifyOutcome> cert;
  if (certified_start) {
    a.certify.report = a.certify.certify;
    cert = certify_graph(g, a.certify, a.threads);
  }
  const std::string init = cert ? std::string(cert->certified ? "certified" : "relaxation (not certified)")
                                : pgo::initialize_pose_graph(g, opt.init, pgo::known_inlier_mask(g, opt));
  const double init_seconds = seconds_since(t_init);
  opt.initialize = false;
  if (!a.write_initial.empty()) kinema::io::write_g2o(a.write_initial, g);
  const kinema::io::PoseGraph<D> initial = a.plot.empty() ? kinema::io::PoseGraph<D>{} : g;

  std::cout << "kinema pgo: " << name << " (" << D << "-D), " << g.vertices.size() << " poses, " << g.edges.size()
            << " edges" << (values_given ? "" : " (edges only)") << ", initialisation: " << init
            << ", robust: " << pgo::robust_kind_name(opt.robust) << "\n";
  const pgo::PoseGraphSummary s = pgo::optimize_pose_graph(g, opt);
  if (a.ceres_report) std::cout << "\n" << report;
  const double total = seconds_since(t_start);

  print_summary_head(s, init, init_seconds);
  if (opt.robust != pgo::RobustKind::kNone) {
    std::printf("  robust cost             %s, threshold c^2 = %.6g on r'Wr (%d edges known inliers)\n",
                pgo::robust_kind_name(opt.robust), s.threshold_squared, s.known_inliers);
    std::printf("  robust / inlier cost    %.10e / %.10e\n", s.robust_cost, s.inlier_cost);
    if (opt.robust == pgo::RobustKind::kGnc)
      std::printf(
          "  GNC steps               %d (final mu %.4g), TLS descent %d rounds (%d edges changed), deletion test %d "
          "left out (%d studentised), insertion test %d put back, chordal restart %s, %d solves\n",
          s.gnc_iterations, s.gnc_final_mu, s.polish_rounds, s.polish_changes, s.deletions, s.studentised_deletions,
          s.insertions, s.chordal_restart ? "kept" : "not kept", s.solves);
    std::printf("  outliers                %zu of %d edges%s%s\n", s.outliers.size(), s.edges,
                s.outliers.empty() ? "" : ": ", outlier_list(g, s.outliers, 20).c_str());
  }
  std::printf("  iterations              %d (%d successful)\n", s.iterations, s.successful_steps);
  std::printf("  solve time              %.4f s (CPU %.4f s)\n", s.solve_seconds, s.solve_cpu_seconds);
  std::printf("  total time              %.4f s\n", total);
  if (cert) {
    const double refined = chordal_cost_of(g);
    std::printf("  chordal cost            %.10e %s, %.10e refined\n", cert->chordal_cost,
                cert->certified ? "certified" : "(not certified)", refined);
    std::printf("  least-squares cost      %.10e at the %s start, %.10e refined\n", s.initial_cost,
                cert->certified ? "certified" : "relaxation's", s.final_cost);
  }
  std::printf("  termination             %s%s\n",
              s.converged ? "converged: " : "NOT CONVERGED: ", s.termination.c_str());

  if (!a.json.empty()) {
    std::ofstream js(a.json);
    js.precision(17);
    js << "{\"name\": \"" << name << "\", \"dimension\": " << D << ", \"init\": \"" << init
       << "\", \"poses\": " << s.poses << ", \"edges\": " << s.edges << ", \"initial_cost\": " << s.initial_cost
       << ", \"final_cost\": " << s.final_cost << ", \"iterations\": " << s.iterations
       << ", \"init_seconds\": " << init_seconds << ", \"setup_seconds\": " << s.setup_seconds
       << ", \"solve_seconds\": " << s.solve_seconds << ", \"solve_cpu_seconds\": " << s.solve_cpu_seconds
       << ", \"total_seconds\": " << total << ", \"repaired\": " << s.whitening.repaired
       << ", \"converged\": " << (s.converged ? "true" : "false")
       << ", \"iteration_cap_reached\": " << (s.iteration_cap_reached ? "true" : "false") << ", \"robust\": \""
       << pgo::robust_kind_name(opt.robust) << "\", \"threshold_squared\": " << s.threshold_squared
       << ", \"robust_cost\": " << s.robust_cost << ", \"inlier_cost\": " << s.inlier_cost
       << ", \"solves\": " << s.solves << ", \"gnc_iterations\": " << s.gnc_iterations
       << ", \"gnc_final_mu\": " << s.gnc_final_mu << ", \"polish_rounds\": " << s.polish_rounds
       << ", \"polish_changes\": " << s.polish_changes << ", \"deletions\": " << s.deletions
       << ", \"studentised_deletions\": " << s.studentised_deletions << ", \"insertions\": " << s.insertions
       << ", \"chordal_restart\": " << (s.chordal_restart ? "true" : "false")
       << ", \"known_inliers\": " << s.known_inliers << ", \"outliers\": [";
    for (size_t n = 0; n < s.outliers.size(); ++n) {
      const auto& e = g.edges[s.outliers[n]];
      js << (n ? ", " : "") << "{\"edge\": " << s.outliers[n] << ", \"from\": " << e.from << ", \"to\": " << e.to
         << ", \"line\": " << e.line << "}";
    }
    js << "]";
    if (cert) js << ", \"certificate\": " << cert->json;
    js << "}\n";
  }
  if (!a.output.empty()) {
    if (a.drop_outliers)
      kinema::io::write_g2o(a.output, pgo::without_edges(g, s.outliers));
    else
      kinema::io::write_g2o(a.output, g);
    std::cout << "output: " << a.output
              << (a.drop_outliers ? " (without the " + std::to_string(s.outliers.size()) + " outlier edges)" : "")
              << "\n";
  }
  if (!a.covariance.empty()) {
    // The marginals at the optimum of the edges kept: a robust run's outliers are left out
    // (pgo/covariance.hpp).
    const auto t_cov = Clock::now();
    pgo::CovarianceOptions co;
    co.excluded_edges = s.outliers;
    co.threads = a.threads;
    const auto cov = pgo::marginal_covariances(g, co);
    std::ofstream os(a.covariance);
    if (!os) throw std::runtime_error("cannot write " + a.covariance);
    pgo::write_covariances(os, cov);
    if (!os) throw std::runtime_error("writing " + a.covariance + " failed");
    std::printf("covariance: %s (%zu poses, %.4f s)\n", a.covariance.c_str(), cov.size(), seconds_since(t_cov));
  }
  int rc = s.converged ? 0 : kNotConverged;
  if (!a.plot.empty()) {
    const int prc = plot(a, initial, g, name + " (" + init + " start)");
    if (prc != 0 && rc == 0) rc = prc;
  }
  if (rc == kNotConverged)
    std::cerr << "kinema pgo: not converged (" << s.termination << "); exit status " << kNotConverged << "\n";
  return rc;
}

// A Sim(3) graph (g2o's VERTEX_SIM3:EXPMAP / EDGE_SIM3:EXPMAP; docs/pose-graph.md, "Sim(3)
// graphs"): least squares from the file's values (or the spanning tree of a file of edges only);
// no chordal start and no robust cost.
int run_sim3(const PgoArgs& a, bool init_given, kinema::io::Sim3PoseGraph g, const std::string& name,
             Clock::time_point t_start) {
  namespace pgo = kinema::pgo;
  if (a.robust != "none")
    throw std::invalid_argument("--robust " + a.robust +
                                ": the robust costs are implemented for SE(3) and SE(2) graphs, not for Sim(3) graphs");
  if (init_given && a.init != "odometry")
    throw std::invalid_argument("--init " + a.init +
                                ": the chordal relaxation has no scale unknown; a Sim(3) graph starts from its "
                                "odometry (--init odometry, the default for Sim(3) graphs)");
  pgo::SolverOptions so;
  so.max_iterations = a.max_iterations;
  so.threads = a.threads;
  so.initial_trust_region_radius = a.trust_radius;
  so.log = a.quiet ? nullptr : &std::cout;
  std::string report;
  if (a.ceres_report) so.full_report = &report;

  const bool values_given = g.vertex_values_given;
  const auto t_init = Clock::now();
  const std::string init = pgo::initialize_sim3_pose_graph(g);
  const double init_seconds = seconds_since(t_init);
  if (!a.write_initial.empty()) kinema::io::write_g2o_sim3(a.write_initial, g);
  const kinema::io::Sim3PoseGraph initial = a.plot.empty() ? kinema::io::Sim3PoseGraph{} : g;

  std::cout << "kinema pgo: " << name << " (Sim(3)), " << g.vertices.size() << " poses, " << g.edges.size() << " edges"
            << (values_given ? "" : " (edges only)") << ", initialisation: " << init << ", robust: none\n";
  const pgo::Sim3PoseGraphSummary s = pgo::optimize_sim3_pose_graph(g, so, /*initialize=*/false);
  if (a.ceres_report) std::cout << "\n" << report;
  const double total = seconds_since(t_start);

  print_summary_head(s, init, init_seconds);
  std::printf("  iterations              %d (%d successful)\n", s.iterations, s.successful_steps);
  std::printf("  solve time              %.4f s (CPU %.4f s)\n", s.solve_seconds, s.solve_cpu_seconds);
  std::printf("  total time              %.4f s\n", total);
  std::printf("  termination             %s%s\n",
              s.converged ? "converged: " : "NOT CONVERGED: ", s.termination.c_str());

  if (!a.json.empty()) {
    std::ofstream js(a.json);
    js.precision(17);
    js << "{\"name\": \"" << name << "\", \"dimension\": 3, \"group\": \"Sim3\", \"init\": \"" << init
       << "\", \"poses\": " << s.poses << ", \"edges\": " << s.edges << ", \"initial_cost\": " << s.initial_cost
       << ", \"final_cost\": " << s.final_cost << ", \"iterations\": " << s.iterations
       << ", \"init_seconds\": " << init_seconds << ", \"setup_seconds\": " << s.setup_seconds
       << ", \"solve_seconds\": " << s.solve_seconds << ", \"solve_cpu_seconds\": " << s.solve_cpu_seconds
       << ", \"total_seconds\": " << total << ", \"repaired\": " << s.whitening.repaired
       << ", \"converged\": " << (s.converged ? "true" : "false")
       << ", \"iteration_cap_reached\": " << (s.iteration_cap_reached ? "true" : "false")
       << ", \"robust\": \"none\", \"outliers\": []}\n";
  }
  if (!a.output.empty()) {
    kinema::io::write_g2o_sim3(a.output, g);
    std::cout << "output: " << a.output << "\n";
  }
  int rc = s.converged ? 0 : kNotConverged;
  if (!a.plot.empty()) {
    // The plot draws positions: the translations of the similarities.
    auto positions = [](const kinema::io::Sim3PoseGraph& sg) {
      kinema::io::PoseGraph<3> p;
      for (const auto& v : sg.vertices)
        p.vertices.push_back({v.id, {v.pose.translation(), Eigen::Quaterniond::Identity()}});
      return p;
    };
    const int prc = plot(a, positions(initial), positions(g), name + " (Sim(3), " + init + " start)");
    if (prc != 0 && rc == 0) rc = prc;
  }
  if (rc == kNotConverged)
    std::cerr << "kinema pgo: not converged (" << s.termination << "); exit status " << kNotConverged << "\n";
  return rc;
}

}  // namespace

Command add_pgo(CLI::App& app) {
  auto args = std::make_shared<PgoArgs>();
  PgoArgs& a = *args;
  CLI::App* pgo = app.add_subcommand("pgo", "Pose-graph optimisation (g2o file, or a synthetic sphere without FILE)");
  pgo->add_option(
      "FILE", a.file,
      "g2o file (VERTEX_SE3:QUAT/EDGE_SE3:QUAT, VERTEX_SE2/EDGE_SE2, or VERTEX_SIM3:EXPMAP/EDGE_SIM3:EXPMAP)");
  pgo->add_option("--init", a.init,
                  "initial guess: chordal relaxation, odometry (the file's values; for a file of edges only, "
                  "their composition along a spanning tree), or certified (the certified optimum of the chordal "
                  "cost, as --certify without its report)")
      ->check(CLI::IsMember({"chordal", "odometry", "certified"}))
      ->capture_default_str();
  pgo->add_option("--robust", a.robust,
                  "robust cost: none, huber, cauchy, or gnc (graduated non-convexity, truncated least squares)")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "gnc"}))
      ->capture_default_str();
  pgo->add_option("--robust-threshold", a.robust_threshold,
                  "threshold c on the Mahalanobis distance sqrt(r'Wr) of an edge (default: sqrt of the chi-square "
                  "quantile of --inlier-probability, residual dimension 6 in 3-D, 3 in 2-D)")
      ->check(CLI::PositiveNumber);
  pgo->add_option("--inlier-probability", a.inlier_probability, "the chi-square quantile of the default threshold")
      ->check(CLI::Range(1e-9, 1 - 1e-9))
      ->capture_default_str();
  pgo->add_option("--known-inliers", a.known_inliers,
                  "edges never treated as outliers: odometry (consecutive ids) or none")
      ->check(CLI::IsMember({"odometry", "none"}))
      ->capture_default_str();
  pgo->add_option("--gnc-snooping-level", a.gnc_snooping_level,
                  "GNC: family-wise level of the deletion test's studentised form (the chance that it leaves out an "
                  "inlier when the information matrices are right up to a common scale)")
      ->check(CLI::Range(1e-12, 0.5))
      ->capture_default_str();
  pgo->add_option("--gnc-deletion-rounds", a.gnc_deletion_rounds,
                  "GNC: inliers the deletion test may leave out at most, one per round (0: no test)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  pgo->add_option("--gnc-insertion-rounds", a.gnc_insertion_rounds,
                  "GNC: outliers the insertion test may put back at most, one per round (0: no test)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  pgo->add_option("--gnc-mu-step", a.gnc_mu_step, "GNC: factor of mu per step")
      ->check(CLI::Range(1.0 + 1e-9, 1e9))
      ->capture_default_str();
  pgo->add_option("--gnc-max-iterations", a.gnc_max_iterations, "GNC: steps at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_flag("--gnc-least-squares-first", a.gnc_least_squares_first,
                "GNC: start mu from a least-squares solve over all edges (as Yang et al. and GTSAM) rather than "
                "from the initial values");
  pgo->add_option("--max-iterations", a.max_iterations, "Levenberg-Marquardt iterations at most (per solve)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_option("--output", a.output, "write the optimised graph (g2o)");
  pgo->add_flag("--drop-outliers", a.drop_outliers, "--output: leave out the edges found to be outliers");
  pgo->add_option("--covariance", a.covariance,
                  "write the marginal covariance of every pose at the optimum (text: id, then the row-major 6x6 "
                  "(2-D: 3x3) matrix in the right-perturbation tangent (rho, theta); anchors zero; a robust run "
                  "leaves its outliers out)");
  pgo->add_option("--plot", a.plot, "draw initial and optimised trajectories (PNG, via matplotlib)");
  pgo->add_option("--threads", a.threads, "threads for Ceres")->check(CLI::PositiveNumber)->capture_default_str();
  pgo->add_option("--write-initial", a.write_initial, "write the initial estimate (after --init) as g2o");
  pgo->add_option("--json", a.json, "write the summary as JSON");
  pgo->add_option("--rings", a.rings, "synthetic sphere: number of rings")->capture_default_str();
  pgo->add_option("--per-ring", a.per_ring, "synthetic sphere: poses per ring")->capture_default_str();
  pgo->add_option("--sigma-rotation", a.sigma_rotation, "synthetic sphere: rotation noise per axis [rad]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_option("--sigma-translation", a.sigma_translation, "synthetic sphere: translation noise per axis")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_option("--initial-trust-radius", a.trust_radius, "Levenberg-Marquardt: initial trust-region radius")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_flag("--certify", a.certify.certify,
                "solve SE-Sync's relaxation of the chordal cost, certify its global optimality (a line per staircase "
                "level), then refine the least-squares cost from it");
  pgo->add_option("--certify-tolerance", a.certify.tolerance,
                  "certificate: accept lambda_min(Q - Lambda) >= -ETA (SE-Sync's min_eig_num_tol)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  pgo->add_option("--certify-max-rank", a.certify.max_rank, "certificate: the largest rank of the Riemannian staircase")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  pgo->add_flag("--quiet", a.quiet, "no per-iteration lines");
  pgo->add_flag("--ceres-report", a.ceres_report, "print Ceres's full solver report");
  return {pgo, [args, pgo] {
            PgoArgs& a = *args;
            // CHOLMOD's OpenMP teams: dynamic, at most --threads (pgo/openmp_teams.hpp).
            const kinema::pgo::ScopedOpenMPTeams teams(a.threads);
            const auto t_start = Clock::now();
            try {
              if (a.file.empty()) {
                kinema::pgo::SphereOptions so;
                so.rings = a.rings;
                so.per_ring = a.per_ring;
                so.sigma_rotation = a.sigma_rotation;
                so.sigma_translation = a.sigma_translation;
                auto syn = kinema::pgo::make_sphere_graph(so);
                std::ostringstream name;
                name << "synthetic sphere (" << so.rings << " rings x " << so.per_ring << ", sigma "
                     << so.sigma_rotation << " rad / " << so.sigma_translation << ", seed " << so.seed << ")";
                return run<3>(a, std::move(syn.graph), name.str(), t_start);
              }
              const std::string name = std::filesystem::path(a.file).filename().string();
              if (kinema::io::is_g2o_sim3_file(a.file))
                return run_sim3(a, pgo->count("--init") > 0, kinema::io::read_g2o_sim3(a.file), name, t_start);
              kinema::io::G2oFile f = kinema::io::read_g2o(a.file);
              if (f.dimension == 3) return run<3>(a, std::move(f.graph3), name, t_start);
              return run<2>(a, std::move(f.graph2), name, t_start);
            } catch (const std::exception& e) {
              std::cerr << "kinema pgo: error: " << e.what() << "\n";
              return 2;
            }
          }};
}

}  // namespace kinema::cli
