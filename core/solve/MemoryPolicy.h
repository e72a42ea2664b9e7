#pragma once
// Transparent huge pages for the heap. The solvers' working sets (CHOLMOD's factors,
// the reduction map, the Gauss-Seidel system: 100-400 MB on armadillo and bunny) are
// touched once each and then read at random, so with 4 KB pages a run spends its time
// in page faults (expensive in this VM: pvm_irq_enable) and TLB misses. glibc's malloc
// asks the kernel for huge pages (madvise MADV_HUGEPAGE on what it maps) only when the
// tunable glibc.malloc.hugetlb=1 is set, and tunables are read at process start, so a
// program that wants it restarts itself once with the tunable added. The memory holds
// the same bytes either way: results are bit for bit the same.
#include <optional>
#include <string>

namespace quadcage {

// GLIBC_TUNABLES with glibc.malloc.hugetlb=1 added to `current` (the variable's value,
// null when unset), or nothing when `current` already sets glibc.malloc.hugetlb (the
// user's choice, and the mark of a restarted process).
std::optional<std::string> tunablesWithHugePages(const char* current);

// Re-executes this program (/proc/self/exe, the same arguments and environment) with
// tunablesWithHugePages(GLIBC_TUNABLES), once, before anything else runs. Returns (and
// the program goes on with ordinary pages) when there is nothing to add, when
// QUADCAGE_HUGE_PAGES=0, when the kernel's transparent huge pages are off ("never"),
// outside Linux/glibc, or when the exec fails. The restart runs /proc/self/exe itself,
// so under valgrind or another wrapper that follows the program set QUADCAGE_HUGE_PAGES=0.
void restartWithHugePageMalloc(char** argv);

}  // namespace quadcage
