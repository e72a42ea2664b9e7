// Smooth direct parametrization (seed 000): time per Newton iteration and where it goes
// (assembly, factorization, solve, line search), iterations and energy per stage.
//
//   bench_smooth                                   Google Benchmark: one Newton step on kitten, spot, fandisk
//                                                  with CHOLMOD and with Eigen's SimplicialLLT
//   bench_smooth --report [--faces N] [--eigen] [--csv file] [--stage name,it,sd,angle,length,transl,sing,dir]...
//                [--ramp w0] [--field w] [--finish] [--miq] [--save-map f | --load-map f] [--parallel-min N] [--dipole-max N] [--lagged N] [--align W] [--features] a.obj ...
//                                                  a whole schedule, per stage and per phase; --finish: then
//                                                  the exact finish (nearest and greedy rounding), extraction
//                                                  and the quad quality report; --miq: the MIQ path's report
//                                                  on the same mesh and face count, side by side
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh/MeshIO.h"
#include "param/SmoothFinish.h"
#include "param/SmoothParametrizer.h"
#include "quality/QuadMeshQuality.h"
#include "session/QuadExtractionStage.h"
#include "session/Pipeline.h"

namespace {

using namespace quadcage;

std::string samplePath(const std::string& name) {
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "samples" / name).string();
}

void printTerms(const char* label, const SmoothTerms& t) {
  std::printf("    %-6s total %.6g  sd %.6g  angle %.4g  length %.4g  transl %.4g  sing %.4g  dir %.4g  align %.4g\n",
              label, t.total(), t.dirichlet, t.angle, t.length, t.translation, t.singularity, t.direction, t.alignment);
}

const char* csvPath = nullptr;
double rampStart = 0;  // > 0: seamless weights from rampStart up by x sqrt(10) to 100 before the default stages
double fieldWeight = 0;
bool eigenSolver = false;
bool runFinish = false, runMiq = false;
int parallelMin = -1;  // --parallel-min N: SmoothOptions::parallelMinElements
double alignWeight = -1;  // --align W: SmoothOptions::alignmentWeight
bool features = false;    // --features: sharp edges aligned and iso-lines in the finish
int laggedMax = -1;    // --lagged N: SmoothOptions::maxLaggedIterations (0: exact Newton)
int dipoleMax = -1;    // --dipole-max N: SmoothFinishOptions::dipoleMaxCutEdges
const char* saveMapPath = nullptr;
const char* loadMapPath = nullptr;

// One row of the side-by-side quality comparison.
void printQuality(const char* label, const QuadMeshQuality& q, const QuadExtractionStage& quads, int flippedBefore,
                  int flippedAfter, double seconds) {
  std::printf("  %-16s faces %6d  non-quads %3d  irregular %4d  manifold %d  genus %d/%d  angle dev mean %.2f p95 %.2f "
              "max %.1f  scaled J min %.3f mean %.3f  Hausdorff %.5f  rms %.5f  clean %d  flipped %d -> %d  %.2f s\n",
              label, q.topology.faces, q.nonQuads, q.irregularVertices, q.topology.manifold ? 1 : 0, q.topology.genus,
              q.referenceTopology.genus, q.angleDeviationMean, q.angleDeviationP95, q.angleDeviationMax,
              q.scaledJacobianMin, q.scaledJacobianMean, q.hausdorff, q.rms, quads.report.clean() ? 1 : 0, flippedBefore,
              flippedAfter, seconds);
}
std::vector<SmoothStage> customStages;  // --stage name,iterations,sd,angle,length,translation,singularity,direction  // > 0: the smooth cross field of the field stage as direction targets on every face

int report(const std::vector<std::string>& files, int faces) {
  for (const std::string& file : files) {
    TriMesh mesh = loadTriMesh(file).mesh;
    SmoothOptions options;
    options.targetFaces = faces;
    if (eigenSolver) options.linearSolver = SmoothOptions::LinearSolver::EigenSimplicial;
    if (parallelMin >= 0) options.parallelMinElements = parallelMin;
    if (laggedMax >= 0) options.maxLaggedIterations = laggedMax;
    if (alignWeight >= 0) options.alignmentWeight = alignWeight;
    if (features) options.featureEdges = detectFeatureEdges(mesh, computeSurfaceGeometry(mesh), {});
    if (fieldWeight > 0) {
      FieldStage field = runFieldStage(mesh, {});
      options.directionAngle = field.field.field.theta;
      options.stages = defaultSmoothSchedule();
      for (auto& st : options.stages) st.weights.direction = fieldWeight;
      std::printf("  guided by the cross field (%zu singularities), direction weight %g\n", field.singularVertices.size(),
                  fieldWeight);
    }
    if (!customStages.empty()) options.stages = customStages;
    if (rampStart > 0) {
      std::vector<SmoothStage> stages = defaultSmoothSchedule();
      std::vector<SmoothStage> ramp{stages[0]};
      for (double w = rampStart; w < 100; w *= std::sqrt(10.0))
        ramp.push_back(SmoothStage{"ramp " + std::to_string(w), SmoothWeights{1, w, w, 0, 0, 0}, 200});
      ramp.insert(ramp.end(), stages.begin() + 3, stages.end());
      options.stages = ramp;
    }
    SmoothParametrizer p(mesh, options);
    SmoothResiduals before = p.residuals();
    int lastStage = -1;
    while (!loadMapPath && p.step())
      if (p.stage() != lastStage) {
        lastStage = p.stage();
        SmoothResiduals rs = p.residuals();
        std::printf("  entering stage %d: %d singular vertices, angle residual %.3g deg\n", lastStage,
                    rs.singularVertices, rs.maxAngleDegrees);
      }
    SmoothResult r = p.result();
    // --save-map / --load-map: the schedule's corner uv, one "u v" line per halfedge, so
    // that the finish can be iterated on without re-running the schedule.
    if (loadMapPath) {
      FILE* in = std::fopen(loadMapPath, "r");
      if (!in) return 2;
      for (auto& uv : r.map.cornerUv)
        if (std::fscanf(in, "%lf %lf", &uv[0], &uv[1]) != 2) return 2;
      std::fclose(in);
    }
    if (saveMapPath) {
      FILE* out = std::fopen(saveMapPath, "w");
      for (const auto& uv : r.map.cornerUv) std::fprintf(out, "%.17g %.17g\n", uv[0], uv[1]);
      std::fclose(out);
    }
    std::printf("%s: V %zu F %zu, target %d quads, h %.4g, instances %d (%d variables), cut edges %d\n", file.c_str(),
                mesh.n_vertices(), mesh.n_faces(), faces, r.edgeLength, r.instances, 2 * r.instances, r.cutEdges);
    double sa = 0, sf = 0, ss = 0, sl = 0;
    int steps = 0, factorizations = 0, pcgIterations = 0;
    for (const auto& it : r.history) {
      factorizations += it.refactored ? 1 : 0;
      pcgIterations += it.pcgIterations;
      sa += it.secondsAssembly;
      sf += it.secondsFactorization;
      ss += it.secondsSolve;
      sl += it.secondsLineSearch;
      ++steps;
    }
    for (size_t s = 0; s < r.stages.size(); ++s) {
      const auto& st = r.stages[s];
      std::printf("  stage %zu %-14s %3d iterations%s\n", s, st.name.c_str(), st.iterations,
                  st.converged ? "" : " (iteration limit)");
      printTerms("start", st.startTerms);
      printTerms("end", st.endTerms);
      printTerms("raw", st.endRaw);
    }
    const double total = sa + sf + ss + sl;
    std::printf("  %d Newton iterations, %.3f s (%.2f ms per iteration): assembly %.0f%%, factorization %.0f%%, "
                "solve %.0f%%, line search %.0f%%\n",
                steps, r.seconds, 1e3 * r.seconds / std::max(1, steps), 100 * sa / total, 100 * sf / total,
                100 * ss / total, 100 * sl / total);
    if (csvPath) {
      FILE* out = std::fopen(csvPath, "w");
      std::fprintf(out, "stage,iteration,energy,sd,angle,length,translation,singularity,direction,gradient,decrement,"
                        "bound,alpha,halvings,mindet,flipped,mu,assembly,factorization,solve,linesearch\n");
      for (const auto& it : r.history)
        std::fprintf(out, "%d,%d,%.12g,%.12g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%d,%.3g,%.6f,%.6f,%.6f,%.6f\n",
                     it.stage, it.iteration, it.energy, it.terms.dirichlet, it.terms.angle, it.terms.length,
                     it.terms.translation, it.terms.singularity, it.terms.direction, it.gradientNorm, it.decrement,
                     it.stepBound, it.alpha, it.halvings, it.minDet, it.flipped, it.regularization, it.secondsAssembly,
                     it.secondsFactorization, it.secondsSolve, it.secondsLineSearch);
      std::fclose(out);
    }
    std::printf("  max flipped over all iterates %d, min det J %.3g\n", r.maxFlipped, r.minDet);
    std::printf("  %d factorizations in %d iterations, %d lagged-factor CG iterations (%.2f per lagged iteration)\n",
                factorizations, steps, pcgIterations,
                static_cast<double>(pcgIterations) / std::max(1, steps - factorizations));
    // Iterations per stage on one line, and the per-iteration split in milliseconds.
    std::printf("  iterations per stage:");
    for (const auto& st : r.stages) std::printf(" %d", st.iterations);
    std::printf("\n  ms per iteration: assembly %.2f, factorization %.2f, solve %.2f, line search %.2f, total %.2f\n",
                1e3 * sa / std::max(1, steps), 1e3 * sf / std::max(1, steps), 1e3 * ss / std::max(1, steps),
                1e3 * sl / std::max(1, steps), 1e3 * (sa + sf + ss + sl) / std::max(1, steps));
    if (runFinish) {
      for (FinishRounding rounding : {FinishRounding::Nearest, FinishRounding::Greedy}) {
        SmoothFinishOptions fo;
        fo.rounding = rounding;
        fo.featureEdges = options.featureEdges;
        if (dipoleMax >= 0) fo.dipoleMaxCutEdges = fo.dipoleRetryMaxCutEdges = dipoleMax;
        SmoothFinishResult f = finishSmoothMap(mesh, p.cut(), r.map, fo);
        if (!f.success) {
          std::printf("  finish failed: %s\n", f.message.c_str());
          continue;
        }
        std::printf("  finish %s: %zu cones, %d segments, %d free integers, rounding translation %.3g cone %.3g, max uv "
                    "change %.3g, seamless %.2g integer %.2g, energy %.4g, %.3f s\n",
                    rounding == FinishRounding::Nearest ? "nearest" : "greedy", f.singularVertices.size(), f.seamSegments,
                    f.freeIntegers, f.translationRounding, f.coneRounding, f.maxUvChange, f.seamlessResidual,
                    f.integerResidual, f.energy, f.seconds);
        std::printf("  cones %d before dipole cancellation (index sum %d), %d dipoles cancelled, %zu cones after (index sum "
                    "%d), %d pairs separated in %d passes\n",
                    f.conesBeforeCancellation, f.indexSum4Before, f.cancelledDipoles, f.singularVertices.size(),
                    f.indexSum4, f.separatedConePairs, f.separationPasses);
        {
          // Where the folds are: at cones, and cones adjacent to cones (dipoles).
          std::vector<char> cone(mesh.n_vertices(), 0);
          for (int v : f.singularVertices) cone[v] = 1;
          int atCone = 0, folded = 0, adjacentCones = 0;
          for (auto fh : mesh.faces())
            if (uvSignedArea(mesh, f.map, fh) <= 0) {
              ++folded;
              for (auto v : fh.vertices())
                if (cone[v.idx()]) {
                  ++atCone;
                  break;
                }
            }
          for (auto e : mesh.edges())
            if (cone[e.v0().idx()] && cone[e.v1().idx()]) ++adjacentCones;
          std::printf("  folds %d (%d touching a cone), %d mesh edges between two cones\n", folded, atCone, adjacentCones);
        }
        QuadExtractionStage quads = runQuadExtraction(mesh, f.map);
        QuadMeshQuality q = measureQuadMeshQuality(quads.quads, &mesh, {});
        printQuality(rounding == FinishRounding::Nearest ? "smooth nearest" : "smooth greedy", q, quads,
                     f.flippedBeforeRepair, f.flipped, r.seconds + f.seconds);
      }
    }
    if (runMiq) {
      auto t = std::chrono::steady_clock::now();
      FieldStageOptions fieldOptions;
      fieldOptions.constraints.alignToFeatures = true;
      FieldStage field = runFieldStage(mesh, fieldOptions);
      MiqOptions miq;
      miq.targetFaces = faces;
      MapStage map = runMapStage(mesh, field, miq, false);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      QuadExtractionStage quads = runQuadExtraction(mesh, map.miq.map);
      QuadMeshQuality q = measureQuadMeshQuality(quads.quads, &mesh, {});
      std::printf("  miq: %zu singularities\n", field.singularVertices.size());
      printQuality("miq", q, quads, map.miq.flippedBeforeStiffening, map.miq.flipped, seconds);
    }
    std::printf("  residuals before: angle %.3g deg, length %.3g, translation %.3g, singular %.3g (%d singular, sum 4I %d)\n",
                before.maxAngleDegrees, before.maxLengthRatio, before.maxTranslation, before.maxSingularity,
                before.singularVertices, before.indexSum4);
    std::printf("  residuals after:  angle %.3g deg, length %.3g, translation %.3g, singular %.3g (%d singular, sum 4I %d)\n",
                r.residuals.maxAngleDegrees, r.residuals.maxLengthRatio, r.residuals.maxTranslation,
                r.residuals.maxSingularity, r.residuals.singularVertices, r.residuals.indexSum4);
  }
  return 0;
}

// One Newton step of the seamless stage (weights angle = length = 10) from the tree layout.
void newtonStep(benchmark::State& state, const char* file, SmoothOptions::LinearSolver solver) {
  TriMesh mesh = loadTriMesh(samplePath(file)).mesh;
  SmoothOptions options;
  options.linearSolver = solver;
  options.targetFaces = 2000;
  options.stages = {SmoothStage{"seamless", SmoothWeights{1, 10, 10, 1, 0, 0}, 1 << 30}};
  SmoothParametrizer p(mesh, options);
  p.step();  // pattern analysis, first factorization
  double assembly = 0, factorization = 0, solve = 0, lineSearch = 0;
  int steps = 0;
  for (auto _ : state) {
    if (p.finished()) p.setStage(0);
    p.step();
    const SmoothIteration& it = p.history().back();
    assembly += it.secondsAssembly;
    factorization += it.secondsFactorization;
    solve += it.secondsSolve;
    lineSearch += it.secondsLineSearch;
    ++steps;
  }
  state.counters["faces"] = static_cast<double>(mesh.n_faces());
  state.counters["ms_assembly"] = 1e3 * assembly / steps;
  state.counters["ms_factor"] = 1e3 * factorization / steps;
  state.counters["ms_solve"] = 1e3 * solve / steps;
  state.counters["ms_linesearch"] = 1e3 * lineSearch / steps;
}

using Solver = SmoothOptions::LinearSolver;
BENCHMARK_CAPTURE(newtonStep, kitten_cholmod, "kitten.obj", Solver::Cholmod)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(newtonStep, kitten_eigen, "kitten.obj", Solver::EigenSimplicial)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(newtonStep, spot_cholmod, "spot.obj", Solver::Cholmod)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(newtonStep, spot_eigen, "spot.obj", Solver::EigenSimplicial)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(newtonStep, fandisk_cholmod, "fandisk.obj", Solver::Cholmod)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(newtonStep, fandisk_eigen, "fandisk.obj", Solver::EigenSimplicial)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--report") == 0) {
    int faces = 2000;
    std::vector<std::string> files;
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--faces") == 0 && i + 1 < argc) faces = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--eigen") == 0) eigenSolver = true;
      else if (std::strcmp(argv[i], "--finish") == 0) runFinish = true;
      else if (std::strcmp(argv[i], "--miq") == 0) runMiq = true;
      else if (std::strcmp(argv[i], "--csv") == 0 && i + 1 < argc) csvPath = argv[++i];
      else if (std::strcmp(argv[i], "--save-map") == 0 && i + 1 < argc) saveMapPath = argv[++i];
      else if (std::strcmp(argv[i], "--parallel-min") == 0 && i + 1 < argc) parallelMin = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--lagged") == 0 && i + 1 < argc) laggedMax = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--align") == 0 && i + 1 < argc) alignWeight = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--features") == 0) features = true;
      else if (std::strcmp(argv[i], "--dipole-max") == 0 && i + 1 < argc) dipoleMax = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--load-map") == 0 && i + 1 < argc) loadMapPath = argv[++i];
      else if (std::strcmp(argv[i], "--stage") == 0 && i + 1 < argc) {
        SmoothStage st;
        char name[64];
        SmoothWeights& w = st.weights;
        if (std::sscanf(argv[++i], "%63[^,],%d,%lf,%lf,%lf,%lf,%lf,%lf", name, &st.maxIterations, &w.dirichlet, &w.angle,
                        &w.length, &w.translation, &w.singularity, &w.direction) != 8)
          return 2;
        st.name = name;
        customStages.push_back(st);
      } else if (std::strcmp(argv[i], "--default-stages") == 0) {
        customStages = defaultSmoothSchedule();
      }
      else if (std::strcmp(argv[i], "--ramp") == 0 && i + 1 < argc) rampStart = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--field") == 0 && i + 1 < argc) fieldWeight = std::atof(argv[++i]);
      else files.push_back(argv[i]);
    }
    if (files.empty()) files = {samplePath("kitten.obj"), samplePath("spot.obj")};
    return report(files, faces);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
