// Mixed-integer solver timing per rounding strategy on a 2D grid Laplacian with soft
// anchors and many integer variables. Counters report the work done per solve.
#include "solve/MixedIntegerSolver.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

using quadcage::MixedIntegerOptions;
using quadcage::MixedIntegerProblem;
using quadcage::MixedIntegerResult;
using quadcage::IntegerUpdate;
using quadcage::RoundingStrategy;

enum class Settings { CoMISo, Thesis, IntegerBlock };

// side x side grid, every integerStride-th node an integer; anchorWeight sets how far
// the influence of one rounding reaches (small = global, like a parametrization).
MixedIntegerProblem gridProblem(int side, int integerStride, double anchorWeight) {
  const int n = side * side;
  std::vector<Eigen::Triplet<double>> triplets;
  MixedIntegerProblem problem;
  problem.b = Eigen::VectorXd::Zero(n);
  auto edge = [&](int a, int b) {
    triplets.emplace_back(a, a, 1.0);
    triplets.emplace_back(b, b, 1.0);
    triplets.emplace_back(a, b, -1.0);
    triplets.emplace_back(b, a, -1.0);
  };
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const int v = r * side + c;
      if (c + 1 < side) edge(v, v + 1);
      if (r + 1 < side) edge(v, v + side);
      triplets.emplace_back(v, v, anchorWeight);
      problem.b[v] = anchorWeight * (20.0 * std::sin(0.05 * r) * std::cos(0.03 * c) + 0.21 * r);
    }
  for (int v = integerStride / 2; v < n; v += integerStride) problem.integerVariables.push_back(v);
  problem.A.resize(n, n);
  problem.A.setFromTriplets(triplets.begin(), triplets.end());
  return problem;
}

void solveGrid(benchmark::State& state, RoundingStrategy strategy, Settings settings) {
  const MixedIntegerProblem problem = gridProblem(int(state.range(0)), 10, state.range(1) * 1e-3);
  MixedIntegerOptions options;
  options.rounding = strategy;
  if (settings == Settings::Thesis) {  // Bommes' thesis: no Gauss-Seidel, CG <= 20
    options.maxGaussSeidelUpdates = 0;
    options.maxCgIterations = 20;
  }
  if (settings == Settings::IntegerBlock) options.update = IntegerUpdate::IntegerBlock;  // exact updates
  MixedIntegerResult result;
  for (auto _ : state) {
    result = quadcage::solveMixedInteger(problem, options);
    // The whole struct: GCC may route a lone double through a general register in
    // DoNotOptimize's "+m,r" constraint and return garbage (benchmark 1.7).
    benchmark::DoNotOptimize(result);
  }
  state.counters["integers"] = double(problem.integerVariables.size());
  state.counters["steps"] = result.roundingSteps;
  state.counters["local"] = result.localSolves;
  state.counters["cg"] = result.cgSolves;
  state.counters["cgIter"] = result.cgIterations;
  state.counters["full"] = result.fullSolves;
  state.counters["gsUpdates"] = double(result.gaussSeidelUpdates);
  state.counters["energyGap"] = result.energy - result.relaxedEnergy;
}

// Args: grid side, anchor weight in thousandths.
#define QUADCAGE_GRID_ARGS ->Args({100, 50})->Args({100, 1})->Args({200, 50})->Unit(benchmark::kMillisecond)
BENCHMARK_CAPTURE(solveGrid, single, RoundingStrategy::GreedySingle, Settings::CoMISo) QUADCAGE_GRID_ARGS;
BENCHMARK_CAPTURE(solveGrid, multiple, RoundingStrategy::GreedyMultiple, Settings::CoMISo) QUADCAGE_GRID_ARGS;
BENCHMARK_CAPTURE(solveGrid, direct, RoundingStrategy::Direct, Settings::CoMISo) QUADCAGE_GRID_ARGS;
BENCHMARK_CAPTURE(solveGrid, multipleParam, RoundingStrategy::GreedyMultiple, Settings::Thesis) QUADCAGE_GRID_ARGS;
BENCHMARK_CAPTURE(solveGrid, singleBlock, RoundingStrategy::GreedySingle, Settings::IntegerBlock) QUADCAGE_GRID_ARGS;
BENCHMARK_CAPTURE(solveGrid, multipleBlock, RoundingStrategy::GreedyMultiple, Settings::IntegerBlock) QUADCAGE_GRID_ARGS;

}  // namespace

BENCHMARK_MAIN();
