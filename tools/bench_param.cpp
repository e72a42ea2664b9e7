// Per-stage timing of the MIQ parametrization on one mesh (what `quadcage param` runs:
// field stage with feature alignment, then the map stage with the fold repair):
//   bench_param MESH [--faces N] [--rounds R] [--relaxed-rounds R] [--repeat K] [options]
// Prints the field stage once, then per repetition the map stages (wall seconds, and
// the process CPU seconds of the whole map stage: on a loaded machine the wall clock
// says little), the solver's own counters for the first and the kept solve, and the
// result: integers, flips of the relaxed map, before and after stiffening (per round)
// and after the fold repair, energies, residuals.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "mesh/MeshIO.h"
#include "quality/ConeTurning.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "solve/MemoryPolicy.h"

namespace {

using namespace quadcage;

int usage() {
  std::fprintf(stderr,
               "usage: bench_param MESH [--faces N] [--rounds R] [--relaxed-rounds R] [--repeat K] [--features]\n"
               "                        [--keep-integers] [--local | --thesis] [--rounding single|multiple|direct]\n"
               "                        [--rigid] [--list-folds] [--cancel-pairs D] [--separate-in-stiffening | --separate-per-pass]\n"
               "                        [--cancel-margin M] [--max-separations K] [--rate C] [--fold-stiffening] [--patience K] [--separation-refactor] [--regularization R]\n"
               "                        [--narrow-supernodes] [--no-cone-repair] [--cone-solves K] [--cone-candidates K]\n"
               "  --no-cone-repair: no repair of cones a full turn short (MiqOptions::repairConeTurning)\n"
               "  --separation-refactor: separation rows by a new elimination and factorisation (not on the kept factor)\n"
               "  --narrow-supernodes: CHOLMOD's default supernode amalgamation (MixedIntegerOptions::wideSupernodes off)\n"
               "  --keep-integers: stiffening rounds keep the integers (one linear solve each)\n"
               "  --fold-stiffening: rounds raise the weights of folded faces and their neighbours only\n"
               "                     (StiffeningRule::FoldNeighbourhood)\n"
               "  --patience K: stop the rounds after K in a row without fewer flips (MiqOptions::stiffeningPatience)\n"
               "  --local: CoMISo's local updates (Gauss-Seidel, PCG, full) instead of the integer block\n"
               "  --thesis: local updates with Bommes' parametrization set (no Gauss-Seidel, CG <= 20)\n"
               "  --rigid: move the mesh rigidly first (the map must not change)\n"
               "  --list-folds: print every folded or degenerate triangle of the final map\n"
               "  --cancel-pairs D: opposite interior singularity pairs closer than D target edge lengths are\n"
               "                    cancelled (field/PairCancellation.h; as quadcage param --cancel-pairs D;\n"
               "                    default defaultPairCancellationDistance, 0 off)\n"
               "  --global-cancel: the cancellation re-solves every face (default: the faces near the pairs)\n"
               "  --cancel-margin M: the local re-solve's faces: the balls grown by M target edge lengths\n"
               "                     (PairCancellationOptions::marginEdgeLengths)\n");
  return 2;
}

void printSolver(const char* label, const MixedIntegerResult& r) {
  std::printf("  %-6s %.3f s: eliminate %.3f, reduce %.3f, analyse %.3f, factorise %.3f (%d full), integer block %.3f, "
              "round %.3f (%d steps, %d local, %d cg / %d it)\n",
              label, r.seconds, r.secondsElimination, r.secondsReduction, r.secondsAnalysis, r.secondsFactorization,
              r.fullSolves, r.secondsIntegerBlock, r.secondsRounding, r.roundingSteps, r.localSolves, r.cgSolves,
              r.cgIterations);
}

}  // namespace

int main(int argc, char** argv) {
  restartWithHugePageMalloc(argv);  // as quadcage does (QUADCAGE_HUGE_PAGES=0: ordinary pages)
  if (argc < 2) return usage();
  const std::string path = argv[1];
  MiqOptions options;
  int repeat = 1;
  bool features = false;
  bool rigid = false;
  bool listFolds = false;
  double cancelDistance = defaultPairCancellationDistance;  // as quadcage remesh / param
  bool globalCancel = false;
  double cancelMargin = PairCancellationOptions{}.marginEdgeLengths;
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    auto next = [&]() -> const char* { return k + 1 < argc ? argv[++k] : nullptr; };
    const char* value = nullptr;
    if (arg == "--faces" && (value = next())) options.targetFaces = std::atoi(value);
    else if (arg == "--rounds" && (value = next())) options.stiffeningRounds = std::atoi(value);
    else if (arg == "--relaxed-rounds" && (value = next())) options.relaxedStiffeningRounds = std::atoi(value);
    else if (arg == "--repeat" && (value = next())) repeat = std::max(1, std::atoi(value));
    else if (arg == "--features") features = true;
    else if (arg == "--rigid") rigid = true;
    else if (arg == "--list-folds") listFolds = true;
    else if (arg == "--cancel-pairs" && (value = next())) cancelDistance = std::atof(value);
    else if (arg == "--global-cancel") globalCancel = true;
    else if (arg == "--cancel-margin" && (value = next())) cancelMargin = std::atof(value);
    else if (arg == "--no-relaxed-separation") options.separateOnRelaxedMap = false;
    else if (arg == "--separate-in-stiffening") options.separationSchedule = SeparationSchedule::InStiffening;
    else if (arg == "--separate-per-pass") options.separationSchedule = SeparationSchedule::PerPass;
    else if (arg == "--max-separations" && (value = next())) options.maxSeparations = std::atoi(value);
    else if (arg == "--rate" && (value = next())) options.stiffeningRate = std::atof(value);
    else if (arg == "--separation-refactor") options.separationsOnKeptFactor = false;
    else if (arg == "--regularization" && (value = next())) options.mixedInteger.regularization = std::atof(value);
    else if (arg == "--narrow-supernodes") options.mixedInteger.wideSupernodes = false;
    else if (arg == "--no-cone-repair") options.repairConeTurning = false;
    else if (arg == "--cone-solves" && (value = next())) options.coneTurning.maxSolves = std::atoi(value);
    else if (arg == "--cone-batch" && (value = next())) options.coneTurning.conesPerSolve = std::atoi(value);
    else if (arg == "--cone-candidates" && (value = next())) options.coneTurning.candidatesPerCone = std::atoi(value);
    else if (arg == "--keep-integers") options.stiffeningSolve = StiffeningSolve::KeepIntegers;
    else if (arg == "--fold-stiffening") options.stiffeningRule = StiffeningRule::FoldNeighbourhood;
    else if (arg == "--patience" && (value = next())) options.stiffeningPatience = std::atoi(value);
    else if (arg == "--local") options.mixedInteger = MixedIntegerOptions{};  // CoMISo defaults
    else if (arg == "--thesis") {  // Bommes' thesis parametrization set: CG only
      options.mixedInteger = MixedIntegerOptions{};
      options.mixedInteger.maxGaussSeidelUpdates = 0;
      options.mixedInteger.maxCgIterations = 20;
    } else if (arg == "--rounding" && (value = next())) {
      const std::string v = value;
      options.mixedInteger.rounding = v == "single" ? RoundingStrategy::GreedySingle
                                      : v == "direct" ? RoundingStrategy::Direct
                                                      : RoundingStrategy::GreedyMultiple;
    } else {
      return usage();
    }
  }
  try {
    TriMeshLoad load = loadTriMesh(path);
    if (rigid) {
      const Vec3 axis(0.36, 0.48, 0.8);
      const double c = std::cos(1.1), sn = std::sin(1.1);
      for (auto v : load.mesh.vertices()) {
        Vec3 p = load.mesh.point(v);
        load.mesh.set_point(v, p * c + cross(axis, p) * sn + axis * dot(axis, p) * (1 - c) + Vec3(3, -2, 5));
      }
    }
    FieldStageOptions fieldOptions;
    fieldOptions.constraints.alignToFeatures = true;  // as `quadcage param`
    FieldStage stage = runFieldStage(load.mesh, fieldOptions);
    std::printf("%s: %zu faces, %zu singularities\n", path.c_str(), size_t(load.mesh.n_faces()),
                stage.singularVertices.size());
    std::printf("field stage: geometry %.3f, constraints %.3f, field %.3f, cut %.3f s\n", stage.secondsGeometry,
                stage.secondsConstraints, stage.secondsField, stage.secondsCut);
    std::printf("  field: setup %.3f, assembly %.3f, indices %.3f s; %d integers, %d reals\n", stage.field.secondsSetup,
                stage.field.secondsAssembly, stage.field.secondsIndices, stage.field.integerVariables,
                stage.field.realVariables);
    printSolver("field", stage.field.solver);
    std::printf("  field rounding: %lld Gauss-Seidel updates, %d free integers\n", stage.field.solver.gaussSeidelUpdates,
                stage.field.solver.freeIntegers);
    if (cancelDistance > 0) {
      PairCancellationOptions cancel;
      cancel.distance = cancelDistance;
      cancel.localSolve = !globalCancel;
      cancel.marginEdgeLengths = cancelMargin;
      const PairCancellationResult& c = cancelCloseSingularPairs(load.mesh, stage, fieldOptions, options, cancel);
      std::printf("cancelled %zu pairs closer than %.2f h (%zu vertices targeted 0, %s solve; %d same-sign, %d anchored "
                  "close pairs left)%s%s: %d -> %d singularities, re-solve %.3f s\n",
                  c.plan.pairs.size(), cancelDistance, c.plan.zeroTargets.size(), globalCancel ? "global" : "local",
                  c.plan.closeSameSignPairs, c.plan.closeAnchoredPairs, c.applied || c.plan.pairs.empty() ? "" : " NOT APPLIED: ",
                  c.message.c_str(), c.singularitiesBefore, c.singularitiesAfter, c.seconds);
    }
    for (int r = 0; r < repeat; ++r) {
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpuStart = std::clock();
      MapStage mapStage = runMapStage(load.mesh, stage, options, features);
      const MiqResult& map = mapStage.miq;
      if (listFolds) {
        std::vector<char> singular(load.mesh.n_vertices(), 0);
        for (int v : stage.singularVertices) singular[size_t(v)] = 1;
        for (auto f : load.mesh.faces()) {
          if (uvSignedArea(load.mesh, map.map, f) > 0) continue;
          std::printf("  folded face %d area %.3g:", f.idx(), uvSignedArea(load.mesh, map.map, f));
          for (auto h : f.halfedges())
            std::printf(" v%d%s (%.3f, %.3f)", h.to().idx(), singular[size_t(h.to().idx())] ? "*" : "",
                        map.map.cornerUv[size_t(h.idx())][0], map.map.cornerUv[size_t(h.idx())][1]);
          std::printf("\n");
        }
      }
      if (features) {  // aligned edges off their iso-line (exact test), in the map as returned
        int off = 0, total = 0;
        for (auto e : load.mesh.edges()) {
          if (!stage.constraints.featureEdge[size_t(e.idx())]) continue;
          ++total;
          for (auto h : {e.h0(), e.h1()}) {
            if (h.is_boundary()) continue;
            const Uv& a = map.map.cornerUv[size_t(h.prev().idx())];
            const Uv& b = map.map.cornerUv[size_t(h.idx())];
            bool on = false;
            for (int c = 0; c < 2; ++c) on = on || (a[c] == b[c] && a[c] == std::round(a[c]));
            if (!on) ++off;
          }
        }
        std::printf("  feature edges: %d, sides off their iso-line: %d\n", total, off);
      }
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
      MapQuality quality = measureMapQuality(load.mesh, map.map, stage.singularVertices);
      std::printf("param %.3f s (cpu %.3f s): combing %.3f, assembly %.3f, solve %.3f, stiffening %.3f (%d rounds, %d re-rounded)\n",
                  total, cpu, map.seconds.combing, map.seconds.assembly, map.seconds.solve, map.seconds.stiffening,
                  map.stiffeningRoundsUsed, map.stiffeningReroundings);
      std::string firstMaps, stiffenings;
      char buffer[64];
      for (size_t p = 0; p < map.seconds.passSetup.size(); ++p) {
        std::snprintf(buffer, sizeof buffer, " %.3f+%.3f", map.seconds.passSetup[p],
                      p < map.seconds.passSolve.size() ? map.seconds.passSolve[p] : 0.0);
        firstMaps += buffer;
      }
      for (double t : map.seconds.passStiffening) {
        std::snprintf(buffer, sizeof buffer, " %.3f", t);
        stiffenings += buffer;
      }
      std::printf("  first integer maps (setup+solve):%s s; stiffenings:%s s\n", firstMaps.c_str(), stiffenings.c_str());
      std::printf("  stiffen + assemble (all rounds) %.3f s\n", map.seconds.stiffenWeights);
      std::printf("  kept solve: max constraint residual %.2g, integers not guaranteed %d, %s\n",
                  map.solver.maxConstraintResidual, map.solver.integersNotGuaranteed, map.solver.message.c_str());
      printSolver("first", map.firstSolver);
      printSolver("kept", map.solver);
      std::printf("  %d instances, %d seam segments, %d integers (%d free after elimination)\n", map.instances,
                  map.seamSegments, map.integerVariables, map.firstSolver.freeIntegers);
      std::string rounds;
      for (int flips : map.stiffeningFlips) rounds += " " + std::to_string(flips);
      int miqFlips = map.flippedBeforeStiffening;
      for (int flips : map.stiffeningFlips) miqFlips = std::min(miqFlips, flips);
      std::printf("  relaxed map: %d flips at unit weights, %d stiffening rounds on it; %d fractional solves replaced; "
                  "%d singular pairs separated (%d passes refused)\n",
                  map.flippedRelaxed, map.relaxedStiffeningRoundsUsed, map.rejectedSolves, map.separatedSingularPairs, map.refusedSeparations);
      std::printf("  flips %d before stiffening, %d after (per round:%s), %d after the foldover repair (%.3f s); "
                  "quality: %d flipped, %d degenerate\n",
                  map.flippedBeforeStiffening, miqFlips, rounds.c_str(), map.flipped, mapStage.repair.seconds,
                  quality.flipped, quality.degenerate);
      // Cones the map does not turn around by their index (quality/ConeTurning.h).
      const ConeTurning turning =
          measureConeTurning(load.mesh, map.map, stage.singularVertices, stage.field.indices.index4);
      std::printf("  cones the map does not turn around by their index: %zu of %d\n", turning.wrongTurning.size(),
                  turning.cones);
      {
        // Of those, the ones its relaxed (continuous) map of the same constraints turns
        // wrong already (no integers make them right: the field), and each one's
        // nearest other cone (same sign or not, in h).
        const CutMeshTopology topo = cutMeshTopology(load.mesh, stage.cut);
        const Eigen::VectorXd& rx = map.solver.relaxedX;
        IntegerGridMap relaxed;
        relaxed.scale = map.map.scale;
        relaxed.cornerUv.assign(load.mesh.n_halfedges(), Uv{0, 0});
        for (auto hh : load.mesh.halfedges())
          if (!hh.is_boundary() && topo.cornerInstance[hh.idx()] >= 0 && rx.size() > 2 * topo.cornerInstance[hh.idx()] + 1)
            relaxed.cornerUv[hh.idx()] = {rx[2 * topo.cornerInstance[hh.idx()]], rx[2 * topo.cornerInstance[hh.idx()] + 1]};
        const std::vector<int> relaxedWrong =
            measureConeTurning(load.mesh, relaxed, stage.singularVertices, stage.field.indices.index4).wrongTurning;
        int alsoRelaxed = 0, sameSignNear = 0;
        const std::vector<int>& index4 = stage.field.indices.index4;
        for (int c : turning.wrongTurning) {
          if (std::find(relaxedWrong.begin(), relaxedWrong.end(), c) != relaxedWrong.end()) ++alsoRelaxed;
          double nearest = 1e300;
          int nearestIndex = 0;
          for (int o : stage.singularVertices) {
            if (o == c) continue;
            const double d = (load.mesh.point(load.mesh.vertex_handle(unsigned(o))) -
                              load.mesh.point(load.mesh.vertex_handle(unsigned(c)))).norm();
            if (d < nearest) { nearest = d; nearestIndex = index4[size_t(o)]; }
          }
          if (nearestIndex * index4[size_t(c)] > 0) ++sameSignNear;
        }
        std::printf("  of them %d wrong in the relaxed map too (%zu cones wrong there); %d with a same-sign nearest cone\n",
                    alsoRelaxed, relaxedWrong.size(), sameSignNear);
      }
      const ConeTurningRepairResult& ct = map.coneTurning;
      std::printf("  cone turning repair: %d wrong before, %d repaired, %d refused, %d after; flips %d -> %d; %d solves (%d kept), %.3f s\n",
                  ct.wrongBefore, ct.repaired, ct.refused, ct.wrongAfter, ct.flipsBefore, ct.flipsAfter, ct.solves,
                  ct.acceptedSolves, ct.seconds);
      const MapUntangleResult& u = mapStage.repair.untangle;
      std::printf("  untangler: %d -> %d folds, %d rounds, %d eps updates, %d Newton steps, %d movable vertices, %d groups undone for a changed turning, %.3f s\n",
                  u.flippedBefore, u.flippedAfter, u.rounds, u.outerIterations, u.newtonSteps, u.movableVertices, u.rejectedTurning, u.seconds);
      std::printf("  energy %.15g before stiffening, %.15g after; seamless %.2g, integer %.2g\n",
                  map.energyBeforeStiffening, map.energy, quality.seamlessResidual, quality.integerResidual);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_param: %s\n", error.what());
    return 1;
  }
  return 0;
}
