#pragma once
// How many threads the dense kernels under the solvers use: CHOLMOD's supernodal
// factorisation calls BLAS (Debian's OpenBLAS, pthreads) and Eigen's dense products
// follow OpenMP. On the 2D-mesh systems here the supernodes are small, and both
// thread pools busy-wait: on a loaded 2-core machine camelhead's map took 7.2 s (4.6 s
// of it system time) with the defaults and 3.3 s with one thread for each. So both
// run on one thread unless the user sets OPENBLAS_NUM_THREADS (BLAS) or
// QUADCAGE_DENSE_THREADS (Eigen) explicitly, and OpenMP teams (CHOLMOD's own and
// ours) are dynamic unless OMP_DYNAMIC is set.
namespace quadcage {

struct DenseThreads {
  int blas = 0;   // threads OpenBLAS was set to (0: no OpenBLAS found, or left to the user)
  int eigen = 0;  // Eigen::nbThreads() after the policy
  bool dynamicTeams = false;  // OpenMP teams shrink to the idle cores (OMP_DYNAMIC unless the user set it)
};

// Applies the policy once per process (later calls return the first result); called by
// SparseCholesky and the mixed-integer solver before they work.
DenseThreads applyDenseThreadPolicy();

// While alive, every OpenMP parallel region this thread opens runs inactive (one
// thread, max-active-levels 0). For CHOLMOD's numeric factorisation: its supernodal
// loops open a team per supernode (num_threads fixed at its build), and on the small
// local-remeshing systems starting those teams costs more than the loops (with dynamic
// teams libgomp reads the affinity and the load average for each, and wakes workers by
// futex: 11k system calls in one 2.8k-face local operation on armadillo, 5k left
// inactive: a region still ends on a futex wake). So within the scope, and outside any
// region, ThreadPolicy.cpp's GOMP_parallel runs a region's body directly on this thread
// (no team at all: no futex, no team allocation); in a region, it is left inactive. The
// loops only gather and scatter, so the factor is bit for bit the same.
// (SparseCholesky::setSimplicial avoids them all.)
class SerialOpenMpRegions {
 public:
  SerialOpenMpRegions();
  ~SerialOpenMpRegions();
  SerialOpenMpRegions(const SerialOpenMpRegions&) = delete;
  SerialOpenMpRegions& operator=(const SerialOpenMpRegions&) = delete;

 private:
  int levels_;
};

}  // namespace quadcage
