// `kinema pgo --certify` and `--init certified`: the certified solve of the chordal cost
// (kinema::pgo::certify_pose_graph, docs/certified-pose-graph.md), its report and its JSON object.
// Needs Spectra (libspectra-dev); a program built without it says so.
#pragma once

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "kinema/io/g2o.hpp"
#ifdef KINEMA_HAVE_SPECTRA
#include "kinema/pgo/certify.hpp"
#endif

namespace kinema::cli {

struct CertifyArgs {
  bool certify = false;     // --certify
  double tolerance = 1e-4;  // --certify-tolerance
  int max_rank = 10;        // --certify-max-rank
  bool report = false;      // print the staircase and the verdict (--certify; not --init certified alone)
};

// What the certified solve left for the rest of the run: the JSON object and the chordal cost.
struct CertifyOutcome {
  std::string json;
  double chordal_cost = 0;
  bool certified = false;
};

inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

// Solves the relaxation of g and writes the rounded (certified or not) poses into g.
template <int D>
CertifyOutcome certify_graph(io::PoseGraph<D>& g, const CertifyArgs& a, int threads) {
#ifdef KINEMA_HAVE_SPECTRA
  namespace pgo = kinema::pgo;
  pgo::CertifyOptions opt;
  opt.eigenvalue_tolerance = a.tolerance;
  opt.max_rank = a.max_rank;
  opt.threads = threads;
  opt.log = a.report ? &std::cout : nullptr;  // a line per level, --quiet or not (few lines)
  if (a.report)
    std::printf("certify: SE-Sync's relaxation of the chordal cost (certificate: lambda_min(Q - Lambda) >= -%.3g)\n",
                a.tolerance);
  const pgo::CertifySummary s = pgo::certify_pose_graph(g, opt);
  if (a.report) {
    // The rigorous bound f(R̂) − f* ≤ f(R̂) − (weak-duality lower bound); SE-Sync's f(R̂) − F(Y)
    // (which rounding can make slightly negative) is in the JSON summary.
    if (s.certified)
      std::printf("certified globally optimal for the chordal cost (suboptimality <= %.3e)\n",
                  s.rounded_cost - s.dual_lower_bound);
    else
      std::printf("not certified (lambda_min = %.6e at rank %d)\n", s.lambda_min, s.rank);
    std::printf("  chordal cost            %.16e (relaxation %.16e)\n", s.rounded_cost, s.relaxation_cost);
    if (s.certified) std::printf("  lower bound on f*       %.16e (weak duality)\n", s.dual_lower_bound);
    std::printf("  certify time            %.4f s (init %.4f, solves %.4f, certificates %.4f)\n\n", s.total_seconds,
                s.init_seconds, s.solve_seconds, s.certificate_seconds);
  }
  CertifyOutcome out;
  out.chordal_cost = s.rounded_cost;
  out.certified = s.certified;
  std::ostringstream js;
  js << "{\"certified\": " << (s.certified ? "true" : "false") << ", \"rank\": " << s.rank
     << ", \"lambda_min\": " << json_number(s.lambda_min)
     << ", \"eigenvalue_tolerance\": " << json_number(s.eigenvalue_tolerance)
     << ", \"relaxation_cost\": " << json_number(s.relaxation_cost)
     << ", \"chordal_cost\": " << json_number(s.rounded_cost)
     << ", \"suboptimality_bound\": " << json_number(s.suboptimality_bound)
     << ", \"dual_lower_bound\": " << json_number(s.dual_lower_bound)
     << ", \"init_seconds\": " << json_number(s.init_seconds) << ", \"solve_seconds\": " << json_number(s.solve_seconds)
     << ", \"certificate_seconds\": " << json_number(s.certificate_seconds)
     << ", \"total_seconds\": " << json_number(s.total_seconds) << ", \"levels\": [";
  for (size_t k = 0; k < s.levels.size(); ++k) {
    const auto& l = s.levels[k];
    js << (k ? ", " : "") << "{\"rank\": " << l.rank << ", \"cost\": " << json_number(l.cost)
       << ", \"lambda_min\": " << json_number(l.lambda_min) << ", \"certified\": " << (l.certified ? "true" : "false")
       << ", \"iterations\": " << l.iterations << ", \"newton_steps\": " << l.newton_steps
       << ", \"seconds\": " << json_number(l.seconds) << "}";
  }
  js << "]}";
  out.json = js.str();
  return out;
#else
  (void)g, (void)a, (void)threads;
  throw std::invalid_argument("this kinema program was built without Spectra (libspectra-dev): no --certify");
#endif
}

// SE-Sync's chordal cost at g's poses (for the refined solution).
template <int D>
double chordal_cost_of(const io::PoseGraph<D>& g) {
#ifdef KINEMA_HAVE_SPECTRA
  return kinema::pgo::chordal_cost(g);
#else
  (void)g;
  return 0;
#endif
}

}  // namespace kinema::cli
