#include "solve/ThreadPolicy.h"

#include <dlfcn.h>
#include <omp.h>

#include <Eigen/Core>
#include <cstdlib>
#include <mutex>

namespace quadcage {
namespace {
thread_local int serialScopes = 0;  // SerialOpenMpRegions alive on this thread
}  // namespace
}  // namespace quadcage

// libgomp's entry for `#pragma omp parallel` (the only one CHOLMOD calls), interposed: a
// definition in the executable takes precedence over libgomp's for every library. In a
// SerialOpenMpRegions scope outside any region, the region's body runs right here as an
// orphaned construct (thread 0 of 1, as in an inactive team, so its loops cover the
// whole range: the same arithmetic in the same order), without libgomp's team start
// and end: an inactive team still ends on a futex wake (a system call), 500k of them in
// one bench_param run on armadillo @2000. Everything else goes to libgomp's.
extern "C" void GOMP_parallel(void (*body)(void*), void* data, unsigned threads, unsigned flags) {
  if (quadcage::serialScopes > 0 && omp_get_level() == 0) {
    body(data);
    return;
  }
  using Parallel = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Parallel libgomp = [] {
    void* found = dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0");
    if (!found) found = dlsym(RTLD_NEXT, "GOMP_parallel");
    return reinterpret_cast<Parallel>(found);
  }();
  if (libgomp) libgomp(body, data, threads, flags);
  else body(data);  // no OpenMP runtime behind us: one thread
}

namespace quadcage {

namespace {
int positiveEnv(const char* name) {
  const char* value = std::getenv(name);
  if (!value) return 0;
  const int n = std::atoi(value);
  return n > 0 ? n : 0;
}
}  // namespace

DenseThreads applyDenseThreadPolicy() {
  static DenseThreads applied;
  static std::once_flag once;
  std::call_once(once, [] {
    // OpenBLAS is reached through libblas.so.3 (Debian's alternatives), so look the
    // setter up at run time instead of linking it: another BLAS simply has none.
    if (!std::getenv("OPENBLAS_NUM_THREADS")) {
      using SetThreads = void (*)(int);
      if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
        set(1);
        applied.blas = 1;
      }
    }
    // CHOLMOD's supernodal loops ask OpenMP for 4 threads (CHOLMOD_OMP_NUM_THREADS,
    // fixed at its build) whatever the machine has. Dynamic teams let libgomp shrink
    // every team to the cores not already busy (it reads the load average), which also
    // covers our own parallel loops.
    if (!std::getenv("OMP_DYNAMIC")) omp_set_dynamic(1);
    applied.dynamicTeams = omp_get_dynamic() != 0;
    const int eigen = positiveEnv("QUADCAGE_DENSE_THREADS");
    Eigen::setNbThreads(eigen > 0 ? eigen : 1);
    applied.eigen = Eigen::nbThreads();
  });
  return applied;
}

SerialOpenMpRegions::SerialOpenMpRegions() : levels_(omp_get_max_active_levels()) {
  omp_set_max_active_levels(0);
  ++serialScopes;
}
SerialOpenMpRegions::~SerialOpenMpRegions() {
  --serialScopes;
  omp_set_max_active_levels(levels_);
}

}  // namespace quadcage
