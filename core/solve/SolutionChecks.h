#pragma once
// Checks the MIQ map and the local map make on every mixed-integer solution (one copy).
#include <string>
#include <vector>

#include "solve/MixedIntegerSolver.h"

namespace quadcage {

// Integer pivots the elimination could not make integral (rows with fractional
// coefficients; parity relations such as 2a + 3b = c it handles with auxiliary
// integers) may come out fractional for some weights: such a map is not seamless and
// is not kept. True when every variable of `integers` is within 1e-6 of an integer (or
// the solver guaranteed it).
bool integralSolution(const MixedIntegerResult& solved, const std::vector<int>& integers);

// `solved` when it succeeded; else throws std::runtime_error
// "<what>: mixed-integer solve failed: <message>".
MixedIntegerResult requireSolved(MixedIntegerResult solved, const std::string& what);

}  // namespace quadcage
