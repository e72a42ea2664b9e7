#include "solve/SolutionChecks.h"

#include <cmath>
#include <stdexcept>

namespace quadcage {

bool integralSolution(const MixedIntegerResult& solved, const std::vector<int>& integers) {
  if (solved.integersNotGuaranteed == 0) return true;
  for (int i : integers)
    if (std::fabs(solved.x[i] - std::round(solved.x[i])) > 1e-6) return false;
  return true;
}

MixedIntegerResult requireSolved(MixedIntegerResult solved, const std::string& what) {
  if (!solved.success) throw std::runtime_error(what + ": mixed-integer solve failed: " + solved.message);
  return solved;
}

}  // namespace quadcage
