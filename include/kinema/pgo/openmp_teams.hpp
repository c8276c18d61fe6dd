// The OpenMP teams of CHOLMOD's factorisations inside Ceres's solves (docs/pose-graph.md,
// "Threads and CHOLMOD's OpenMP teams"), for the code that runs them: `kinema pgo` and the Python
// package. CHOLMOD (SuiteSparse 5) opens its parallel regions with a team size fixed when it was
// compiled (Debian's build: 4 threads, whatever the machine; omp_set_num_threads does not change
// it). On 2 busy cores those threads mostly spin at barriers: on sphere2500, 20 % of a profile of
// `kinema pgo`, and `PoseGraph.optimize(init="certified")` took 0.61 s against 0.41 s with dynamic
// teams. Dynamic teams let the OpenMP runtime give such a region only the cores that are idle
// (libgomp: the online CPUs less the load average), at most `threads`.
//
// The settings are the calling thread's (OpenMP's dyn-var and nthreads-var): a ScopedOpenMPTeams
// sets them for its lifetime and puts back what it found, so a caller's other threads, and its
// own settings afterwards, are untouched. Without KINEMA_HAVE_OPENMP it does nothing.
#pragma once

#ifdef KINEMA_HAVE_OPENMP
#include <omp.h>
#endif

namespace kinema::pgo {

class ScopedOpenMPTeams {
 public:
  explicit ScopedOpenMPTeams(int threads) {
#ifdef KINEMA_HAVE_OPENMP
    dynamic_ = omp_get_dynamic();
    max_threads_ = omp_get_max_threads();
    omp_set_dynamic(1);
    omp_set_num_threads(threads < 1 ? 1 : threads);
#else
    (void)threads;
#endif
  }
  ~ScopedOpenMPTeams() {
#ifdef KINEMA_HAVE_OPENMP
    omp_set_dynamic(dynamic_);
    omp_set_num_threads(max_threads_);
#endif
  }
  ScopedOpenMPTeams(const ScopedOpenMPTeams&) = delete;
  ScopedOpenMPTeams& operator=(const ScopedOpenMPTeams&) = delete;

 private:
  int dynamic_ = 0, max_threads_ = 1;
};

}  // namespace kinema::pgo
