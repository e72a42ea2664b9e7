#include "solve/MemoryPolicy.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#define QUADCAGE_CAN_RESTART 1
#endif

namespace quadcage {

namespace {
constexpr const char* kHugeTunable = "glibc.malloc.hugetlb";

// The kernel hands out transparent huge pages on madvise (or always).
bool transparentHugePagesAvailable() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  if (!in) return false;
  const std::string modes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return modes.find("[never]") == std::string::npos;
}
}  // namespace

std::optional<std::string> tunablesWithHugePages(const char* current) {
  const std::string setting = std::string(kHugeTunable) + "=1";
  if (!current || !*current) return setting;
  // Tunables are name=value pairs separated by ':'.
  const std::string tunables(current);
  for (size_t start = 0; start <= tunables.size();) {
    size_t end = tunables.find(':', start);
    if (end == std::string::npos) end = tunables.size();
    const std::string pair = tunables.substr(start, end - start);
    if (pair.compare(0, std::strlen(kHugeTunable) + 1, std::string(kHugeTunable) + "=") == 0) return std::nullopt;
    start = end + 1;
  }
  return tunables + ":" + setting;
}

void restartWithHugePageMalloc(char** argv) {
#ifdef QUADCAGE_CAN_RESTART
  const char* optOut = std::getenv("QUADCAGE_HUGE_PAGES");
  if (optOut && std::strcmp(optOut, "0") == 0) return;
  const std::optional<std::string> tunables = tunablesWithHugePages(std::getenv("GLIBC_TUNABLES"));
  if (!tunables || !transparentHugePagesAvailable()) return;
  if (setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed: go on in this process (the variable stays set, harmlessly).
#else
  (void)argv;
#endif
}

}  // namespace quadcage
