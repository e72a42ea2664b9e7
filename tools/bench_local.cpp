// Per-stage timing of a local remeshing operation (thesis table 4.2) against the region
// size: bench_local MESH [--faces N] [--regions 2800,5500,11000,22000] [--repeat K]
//                        [--turn ANGLE] [--no-extract] [--complex | --warm] [--grow R]
//                        [--global-extraction] [--perf-fifo CTL] [--centre F] [--supernodal]
// The global pipeline runs once (field with the default constraints, MIQ map for N
// quads, extraction). Then per region size: a disk of faces grown ring by ring around
// one centre face until it holds at least that many faces, and one local operation on
// it: without constraint changes (a reparameterization, as the thesis' tables), or with
// the directions of the centre's 2-ring turned by ANGLE radians (--turn). Printed per
// run: the region, success / grow rounds, the extraction (stitched into the cage of the
// global extraction, session/CageStitching.h, unless --global-extraction), wall seconds of field / cut / param (combing,
// assembly, solve, repair) / extraction / validation / total, flips, residuals, and a
// hash of everything the operation produced (state, last attempt's field and map, cage
// patch) so that a speed-up can be checked to leave the result bit for bit the same.
// --perf-fifo CTL: writes "enable" / "disable" to a perf control fifo around each local
// operation (perf record --control=fifo:CTL -D -1), to profile the local path only.
// --centre F: the regions grow around face F instead of the automatic centre.
// --supernodal: the local solves factor supernodally (as before simplicialFactor).
// --no-absorb: old folds next to the region are not taken in before the first attempt
// (LocalRemeshOptions::absorbFolds); --fold-reach U / --fold-margin U: its grid units.
// --stitch-margin U: the stitched extraction's patch margin (StitchOptions::marginGridUnits).
// --kept-separations: separation rows on the kept solver's factor
// (LocalParamOptions::separationsOnKeptFactor).
// --whole-repair: the fold repair scans the whole mesh (LocalParamOptions::scopedRepair off).
// --separate-first: a folding first map's pairs separated before its stiffening
// (LocalParamOptions::separateBeforeStiffening).
// --stitch-rings: the patch reaches the margin by rings from the mean uv edge length
// (PatchReach::MeanEdgeRings) instead of by uv distance.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "local/LocalRemesh.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/StateDelta.h"

namespace {

using namespace quadcage;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// FNV-1a over the bytes of what a local operation produced.
struct Hash {
  unsigned long long value = 1469598103934665603ull;
  void bytes(const void* data, size_t size) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < size; ++k) value = (value ^ p[k]) * 1099511628211ull;
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    const size_t size = v.size();
    bytes(&size, sizeof size);
    if (size) bytes(v.data(), size * sizeof(T));
  }
};

unsigned long long resultHash(const LocalState& state, const LocalRemeshResult& result) {
  Hash h;
  for (const CrossField* f : {&state.field, &state.combed, &result.field.solve.field, &result.param.combed}) {
    h.vector(f->theta);
    h.vector(f->periodJump);
  }
  h.vector(state.cut.edgeKind);
  h.vector(result.cut.cut.edgeKind);
  h.vector(state.singularVertices);
  h.vector(state.map.cornerUv);
  h.vector(result.param.map.cornerUv);
  h.vector(result.innerFaces);
  const CagePatch& c = result.cagePatch;
  h.vector(c.removedFaces);
  h.vector(c.removedVertices);
  for (const auto& face : c.newFaces) h.vector(face);
  for (const auto& v : c.newVertices) {
    h.bytes(&v.position, sizeof v.position);
    h.bytes(&v.key.u, sizeof v.key.u);
    h.bytes(&v.key.v, sizeof v.key.v);
    h.bytes(&v.key.element, sizeof v.key.element);
    h.vector(v.ball);
  }
  return h.value;
}

// The integers only (jumps, cut, singularities, grown region, cage patch sizes): equal
// when a change moved round-off but no decision.
unsigned long long decisionHash(const LocalState& state, const LocalRemeshResult& result) {
  Hash h;
  for (const CrossField* f : {&state.field, &state.combed, &result.field.solve.field, &result.param.combed})
    h.vector(f->periodJump);
  h.vector(state.cut.edgeKind);
  h.vector(result.cut.cut.edgeKind);
  h.vector(state.singularVertices);
  h.vector(result.innerFaces);
  const size_t sizes[3] = {result.cagePatch.removedFaces.size(), result.cagePatch.newFaces.size(),
                           result.cagePatch.newVertices.size()};
  h.bytes(sizes, sizeof sizes);
  return h.value;
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_local MESH [--faces N] [--regions A,B,...] [--repeat K] [--turn ANGLE] [--no-extract]\n"
               "                   [--complex | --warm] [--grow R] [--centre F] [--supernodal] [--no-absorb]\n"
               "                   [--fold-reach U] [--fold-margin U] [--stitch-margin U] [--stitch-rings]\n"
               "                   [--kept-separations] [--whole-repair] [--separate-first]\n"
               "  --complex: the local field by the Dirichlet complex solve (Knoppel et al.), --warm: MIQ warm-started\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string path = argv[1];
  int targetFaces = 10000, repeat = 1;
  double turn = 0;
  bool extract = true, complexField = false, warmStart = false, stitch = true;
  std::string perfFifo;
  int centreFace = -1;
  bool supernodal = false;
  int growRounds = 3;
  bool absorb = true;
  FoldAbsorptionOptions folds;
  double stitchMargin = StitchOptions{}.marginGridUnits;
  PatchReach stitchReach = StitchOptions{}.reach;
  bool keptSeparations = LocalParamOptions{}.separationsOnKeptFactor;
  bool scopedRepair = LocalParamOptions{}.scopedRepair;
  bool separateFirst = LocalParamOptions{}.separateBeforeStiffening;
  std::vector<int> sizes = {2800, 5500, 11000, 22000};
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    auto next = [&]() -> const char* { return k + 1 < argc ? argv[++k] : nullptr; };
    const char* value = nullptr;
    if (arg == "--faces" && (value = next())) targetFaces = std::atoi(value);
    else if (arg == "--repeat" && (value = next())) repeat = std::max(1, std::atoi(value));
    else if (arg == "--turn" && (value = next())) turn = std::atof(value);
    else if (arg == "--no-extract") extract = false;
    else if (arg == "--complex") complexField = true;
    else if (arg == "--global-extraction") stitch = false;
    else if (arg == "--warm") warmStart = true;
    else if (arg == "--perf-fifo" && (value = next())) perfFifo = value;
    else if (arg == "--centre" && (value = next())) centreFace = std::atoi(value);
    else if (arg == "--supernodal") supernodal = true;
    else if (arg == "--no-absorb") absorb = false;
    else if (arg == "--fold-reach" && (value = next())) folds.reachGridUnits = std::atof(value);
    else if (arg == "--fold-margin" && (value = next())) folds.marginGridUnits = std::atof(value);
    else if (arg == "--grow" && (value = next())) growRounds = std::atoi(value);
    else if (arg == "--stitch-margin" && (value = next())) stitchMargin = std::atof(value);
    else if (arg == "--stitch-rings") stitchReach = PatchReach::MeanEdgeRings;
    else if (arg == "--kept-separations") keptSeparations = true;
    else if (arg == "--whole-repair") scopedRepair = false;
    else if (arg == "--separate-first") separateFirst = true;
    else if (arg == "--regions" && (value = next())) {
      sizes.clear();
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) sizes.push_back(std::atoi(item.c_str()));
    } else return usage();
  }
  try {
    TriMeshLoad load = loadTriMesh(path);
    const TriMesh& mesh = load.mesh;
    auto t = Clock::now();
    FieldStage stage = runFieldStage(mesh, {});
    const double fieldSeconds = since(t);
    MiqOptions miq;
    miq.targetFaces = targetFaces;
    t = Clock::now();
    MapStage map = runMapStage(mesh, stage, miq, false);
    const double mapSeconds = since(t);
    LocalState state = makeLocalState(stage, map);
    t = Clock::now();
    QuadExtractionStage quads = runQuadExtraction(mesh, state.map);
    const double extractSeconds = since(t);
    state.nonQuadFaces = quads.report.stats.nonQuads;
    state.extractionClean = quads.report.clean();
    t = Clock::now();
    const StitchableCage cage = makeStitchableCage(mesh, state.map, quads);
    std::printf("cage index (uv balls of %zu vertices): %.3f s\n", cage.key.size(), since(t));
    std::printf("%s: %zu faces, %zu singularities; global: field stage %.3f s, map %.3f s (%d flipped), extraction "
                "%.3f s (%s, %d non-quads)\n",
                path.c_str(), size_t(mesh.n_faces()), stage.singularVertices.size(), fieldSeconds, mapSeconds,
                map.miq.flipped, extractSeconds, state.extractionClean ? "clean" : "not clean", state.nonQuadFaces);
    // Centre: of the faces by distance to the vertex centroid, the first whose largest
    // region holds no face the global map left flipped (a local operation must give a
    // flip-free region, which it cannot where the global map is folded already).
    Vec3 centroid(0, 0, 0);
    for (auto v : mesh.vertices()) centroid += mesh.point(v) / double(mesh.n_vertices());
    std::vector<std::pair<double, int>> byDistance;
    for (auto f : mesh.faces()) {
      Vec3 c(0, 0, 0);
      for (auto v : f.vertices()) c += mesh.point(v) / 3.0;
      byDistance.push_back({(c - centroid).sqrnorm(), f.idx()});
    }
    std::sort(byDistance.begin(), byDistance.end());
    const int largest = *std::max_element(sizes.begin(), sizes.end());
    auto regionOf = [&](int centerFace, int size) {
      std::vector<int> faces = {centerFace};
      while (static_cast<int>(faces.size()) < size) {
        std::vector<int> grown = growFaces(mesh, faces, 1);
        if (grown.size() == faces.size()) break;
        faces.swap(grown);
      }
      return faces;
    };
    auto flippedIn = [&](const std::vector<int>& faces) {
      int flipped = 0;
      for (int f : faces)
        if (stage.geometry.frames[f].area > 0 && uvSignedArea(mesh, state.map, mesh.face_handle(f)) <= 0) ++flipped;
      return flipped;
    };
    int center = byDistance.front().second;
    for (size_t k = 0; k < byDistance.size(); k += 997)
      if (flippedIn(regionOf(byDistance[k].second, largest)) == 0) {
        center = byDistance[k].second;
        break;
      }
    if (centreFace >= 0 && centreFace < static_cast<int>(mesh.n_faces())) center = centreFace;
    std::printf("centre face %d\n", center);
    std::printf("%7s %5s %5s | %7s %7s %7s (%6s %6s %6s %6s) %7s %7s | %7s | %5s %8s %8s  %s\n", "faces", "ok", "grown",
                "field", "cut", "param", "comb", "asm", "solve", "repair", "extract", "valid", "total", "flips",
                "seam", "integer", "message");
    for (int size : sizes) {
      std::vector<int> faces = regionOf(center, size);
      std::printf("region of %zu faces: %d flipped in the global map\n", faces.size(), flippedIn(faces));
      for (int r = 0; r < repeat; ++r) {
        LocalState work = state;
        LocalRemeshOptions options;
        options.innerFaces = faces;
        options.param.miq = miq;
        options.extract = extract;
        options.maxGrowRounds = growRounds;
        options.absorbFolds = absorb;
        options.folds = folds;
        if (stitch) options.cage = &cage;
        options.stitch.marginGridUnits = stitchMargin;
        options.stitch.reach = stitchReach;
        options.param.separationsOnKeptFactor = keptSeparations;
        options.param.scopedRepair = scopedRepair;
        options.param.separateBeforeStiffening = separateFirst;
        if (complexField) options.field.field.solver = FieldSolverKind::Complex;
        options.field.field.warmStart = warmStart;
        if (supernodal) options.field.simplicialFactor = options.param.simplicialFactor = false;
        if (turn != 0)
          for (int f : growFaces(mesh, {center}, 2))
            options.directions.push_back({f, state.field.theta[f] + turn, ConstraintSource::User});
        auto perf = [&](const char* command) {
          if (perfFifo.empty()) return;
          std::ofstream ctl(perfFifo);
          ctl << command << std::endl;
        };
        perf("enable");
        auto start = Clock::now();
        const std::clock_t cpuStart = std::clock();
        LocalRemeshResult result = localRemesh(mesh, stage.geometry, work, options);
        const double total = since(start);
        const double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
        perf("disable");
        const LocalRemeshTimings& s = result.seconds;
        const LocalParamResult& p = result.param;
        if (!result.attempts.empty()) {
          const LocalRemeshTimings& a = result.attempts.front();
          std::printf("  process CPU %.3f s for the operation (wall %.3f s)\n", cpu, total);
          std::printf("  first attempt: field %.3f, cut %.3f, param %.3f, extraction %.3f, total %.3f; last attempt: field "
                      "solver %.3f s (%d integers, %d reals), map %d unknowns, %d integers (%d free after "
                      "elimination), %d constraints, solver %.3f s\n",
                      a.field, a.cut, a.param, a.extraction, a.total, result.field.solve.solver.seconds,
                      result.field.solve.integerVariables, result.field.solve.realVariables, result.param.variables,
                      result.param.integerVariables, result.param.solver.freeIntegers, result.param.constraints,
                      result.param.solver.seconds);
          const MixedIntegerResult& fs = result.field.solve.solver;
          std::printf("  field solver: %d rounding steps (%d Gauss-Seidel, %d CG, %d full solves, %lld GS updates, %d CG "
                      "iterations); s: elimination %.4f, reduction %.4f, analysis %.4f, factorisation %.4f, rounding %.4f\n",
                      fs.roundingSteps, fs.localSolves, fs.cgSolves, fs.fullSolves, fs.gaussSeidelUpdates, fs.cgIterations,
                      fs.secondsElimination, fs.secondsReduction, fs.secondsAnalysis, fs.secondsFactorization,
                      fs.secondsRounding);
          const CrossFieldResult& fr = result.field.solve;
          std::printf("  field (last attempt): setup %.4f, assembly %.4f, solver %.4f, indices %.4f, total %.4f s\n",
                      fr.secondsSetup, fr.secondsAssembly, fs.seconds, fr.secondsIndices, fr.seconds);
          std::printf("  map: %d relaxed stiffening rounds, %d stiffening rounds, %d flipped before stiffening\n",
                      p.relaxedStiffeningRoundsUsed, p.stiffeningRoundsUsed, p.flippedBeforeStiffening);
          std::printf("  map solves (last attempt): %d solvers built, %d calls, %d factorisations, %d with fixed integers "
                      "(%d on the relaxed factor), %d separated pairs (%d row sets on the kept factor), %d refused; s: calls "
                      "%.4f, factorisations %.4f, "
                      "elimination+reduction+analysis %.4f\n",
                      p.solversBuilt, p.solverCalls, p.solverFactorisations, p.fixedIntegerSolves, p.fixedOnRelaxedFactor,
                      p.separatedSingularPairs, p.separationsOnKeptFactor, p.refusedSeparations, p.secondsSolverCalls,
                      p.secondsSolverFactorisation, p.secondsSolverSetup);
        }
        std::printf("  result hash %016llx, decision hash %016llx\n", resultHash(work, result),
                    decisionHash(work, result));
        if (result.success) {
          // Session bookkeeping as recordSessionEdit does it: the undo delta, the cage
          // patch applied, the cage as the session's quad mesh.
          auto tb = Clock::now();
          StateDelta wholeDelta = makeStateDelta(state, work);  // the whole-mesh diff it replaced
          const double wholeDeltaSeconds = since(tb);
          tb = Clock::now();
          StateDelta delta = makeStateDelta(mesh, state, work, result.innerFaces);
          const double deltaSeconds = since(tb);
          tb = Clock::now();
          LocalState copy = state;  // the session keeps the state before the operation
          const double copySeconds = since(tb);
          StitchableCage edited = cage;
          tb = Clock::now();
          if (stitch) applyCagePatch(mesh, work.map, result.cagePatch, edited);
          const double applySeconds = since(tb);
          tb = Clock::now();
          PolyMesh quadMesh = cagePolyMesh(edited);
          const double polySeconds = since(tb);
          std::printf("  bookkeeping: delta %.4f s (%zu faces, %zu edges, %zu corners; whole-mesh diff %.4f s%s), state "
                      "copy %.4f s, cage patch %.4f s, quad mesh %.4f s (%zu faces)\n",
                      deltaSeconds, delta.where.faces.size(), delta.where.edges.size(), delta.where.halfedges.size(),
                      wholeDeltaSeconds,
                      wholeDelta.where.faces == delta.where.faces && wholeDelta.where.halfedges == delta.where.halfedges
                          ? ", same" : ", DIFFERENT",
                      copySeconds, applySeconds, polySeconds, size_t(quadMesh.n_faces()));
          (void)copy;
        }
        if (stitch && result.success) {
          const CagePatch& c = result.cagePatch;
          std::printf("  extraction: %s%s, changed %d, dirty %d, patch %d triangles (reach %.2f grid units, %d rings, %d "
                      "rounds), -%zu +%zu quads, balls %d reused %d searched; s: patch %.4f, patch extraction %.4f, "
                      "balls+seam %.4f, global %.4f\n",
                      c.global ? "global: " : "stitched", c.fallbackReason.c_str(), c.changedTriangles,
                      c.dirtyTriangles, c.patchTriangles, c.reachGridUnits, c.rings, c.rounds, c.removedFaces.size(),
                      c.newFaces.size(),
                      c.reusedBalls, c.searchedBalls,
                      c.secondsPatch, c.secondsExtraction, c.secondsBalls, c.secondsGlobal);
          for (const std::string& why : c.retries) std::printf("  extraction patch grown: %s\n", why.c_str());
        }
        for (size_t k = 0; k < result.attempts.size(); ++k) {
          const LocalRemeshTimings& a = result.attempts[k];
          std::printf("  attempt %zu map solves: %d solvers built, %d calls, %d factorisations (%d fixings on the relaxed "
                      "factor); s: param %.4f, factorisations %.4f, elimination+reduction+analysis %.4f, repair %.4f\n",
                      k + 1, a.mapSolversBuilt, a.mapSolverCalls, a.mapFactorisations, a.mapFixedOnRelaxedFactor, a.param,
                      a.mapSecondsFactorisation, a.mapSecondsSetup, a.mapSecondsRepair);
        }
        for (size_t k = 0; k < result.failures.size(); ++k)
          std::printf("  attempt %zu failed: %s\n", k + 1, result.failures[k].c_str());
        if (result.absorbedFaces > 0) std::printf("  %d faces added around old folds\n", result.absorbedFaces);
        std::printf("%7zu %5s %5d | %7.3f %7.3f %7.3f (%6.3f %6.3f %6.3f %6.3f) %7.3f %7.3f | %7.3f | %5d %8.1e %8.1e  %s\n",
                    faces.size(), result.success ? "yes" : "no", result.grown, s.field, s.cut, s.param,
                    p.secondsCombing, p.secondsAssembly, p.secondsSolve, p.secondsRepair, s.extraction,
                    s.validation, total, result.validation.flippedInner, result.validation.seamlessResidual,
                    result.validation.integerResidual, result.message.c_str());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_local: %s\n", e.what());
    return 1;
  }
  return 0;
}
