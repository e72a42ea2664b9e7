// The smooth path end to end (issue 6 items 5 and the tests): the Newton schedule on
// the samples (flip-free, monotone, residuals before the finish), the exact
// integer-grid finish (seamless and integral to 1e-9), and the extracted cage (pure
// quads, manifold, genus kept, irregular vertices exactly at the finished map's cones).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/QuadExtractionStage.h"
#include "session/SmoothMapStage.h"

using namespace quadcage;

namespace {

// The cube surface with one axis-aligned chart per side (the map of
// QuadExtraction.CubeCornersAreValenceThreeThroughEverySector), cut along the cube's
// edges; every chart instance moved by `noise` (consistently for its corners).
struct CubeMap {
  TriMesh mesh;
  CutGraph cut;
  IntegerGridMap exact, noisy;
};

CubeMap makeNoisyCubeMap(int n, double noise) {
  CubeMap c;
  c.mesh = quadcage::test::makeCubeSurface(n, false);
  const TriMesh& mesh = c.mesh;
  std::vector<int> side(mesh.n_faces());
  c.exact.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  c.noisy = c.exact;
  for (auto f : mesh.faces()) {
    Vec3 normal = mesh.calc_face_normal(f);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
    side[f.idx()] = 2 * axis + (normal[axis] > 0 ? 1 : 0);
    Vec3 N(0, 0, 0);
    N[axis] = normal[axis] > 0 ? 1 : -1;
    Vec3 t1(0, 0, 0);
    t1[(axis + 1) % 3] = 1;
    Vec3 t2 = N % t1;
    for (auto h : f.halfedges()) {
      const Vec3& p = mesh.point(h.to());
      c.exact.cornerUv[h.idx()] = {n * dot(p, t1), n * dot(p, t2)};
      // Deterministic per (vertex, side): one value per cut-mesh instance.
      const double k = h.to().idx() * 12.9898 + side[f.idx()] * 78.233;
      c.noisy.cornerUv[h.idx()] = {c.exact.cornerUv[h.idx()][0] + noise * std::sin(k),
                                   c.exact.cornerUv[h.idx()][1] + noise * std::cos(1.7 * k)};
    }
  }
  c.cut.edgeKind.assign(mesh.n_edges(), CutKind::None);
  for (auto e : mesh.edges())
    if (side[e.h0().face().idx()] != side[e.h1().face().idx()]) {
      c.cut.edgeKind[e.idx()] = CutKind::Disk;
      ++c.cut.diskCutEdges;
    }
  return c;
}

void expectExactMap(const TriMesh& mesh, const SmoothFinishResult& f, const std::string& what, bool flipFree = true) {
  ASSERT_TRUE(f.success) << what << ": " << f.message;
  EXPECT_LE(f.seamlessResidual, 1e-9) << what;
  EXPECT_LE(f.integerResidual, 1e-9) << what;
  // Independently of the finish's own bookkeeping: core's map quality over every edge.
  MapQuality q = measureMapQuality(mesh, f.map, f.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9) << what;
  EXPECT_LE(q.integerResidual, 1e-9) << what;
  if (flipFree) {
    EXPECT_EQ(q.flipped, 0) << what;
    EXPECT_EQ(f.flipped, 0) << what;
  }
}

// Pure quads, manifold, genus and boundary kept, and the irregular vertices exactly
// the finished map's cones with valence 4 - index.
void expectCleanCage(const TriMesh& mesh, const SmoothFinishResult& f, const std::string& what,
                     QuadMeshQuality* out = nullptr) {
  QuadExtractionStage quads = runQuadExtraction(mesh, f.map);
  QuadMeshQuality q = measureQuadMeshQuality(quads.quads, &mesh, {});
  EXPECT_TRUE(quads.report.clean()) << what;
  EXPECT_GT(q.topology.faces, 0) << what;
  EXPECT_EQ(q.nonQuads, 0) << what;
  EXPECT_TRUE(q.topology.manifold) << what;
  EXPECT_EQ(q.topology.genus, q.referenceTopology.genus) << what;
  EXPECT_EQ(q.topology.boundaryLoops, q.referenceTopology.boundaryLoops) << what;
  std::map<int, int> cone;
  for (size_t i = 0; i < f.singularVertices.size(); ++i) cone[f.singularVertices[i]] = f.singularIndex4[i];
  int irregularAtCones = 0;
  for (auto v : quads.quads.vertices()) {
    if (quads.quads.is_boundary(v)) continue;
    const int valence = static_cast<int>(quads.quads.valence(v));
    const bool atVertex = quads.report.vertexKind[v.idx()] == extract::GridVertexKind::Vertex;
    auto it = atVertex ? cone.find(quads.report.vertexElement[v.idx()]) : cone.end();
    if (it != cone.end()) {
      EXPECT_EQ(valence, 4 - it->second) << what << ": cone " << it->first;
      ++irregularAtCones;
    } else {
      EXPECT_EQ(valence, 4) << what << ": irregular vertex away from the cones";
    }
  }
  EXPECT_EQ(irregularAtCones, static_cast<int>(cone.size())) << what;
  if (out) *out = q;
}

void expectMonotoneAndFlipFree(const SmoothResult& result, const std::string& what) {
  for (size_t i = 0; i < result.history.size(); ++i) {
    const SmoothIteration& it = result.history[i];
    ASSERT_EQ(it.flipped, 0) << what << ": stage " << it.stage << " iteration " << it.iteration;
    ASSERT_GT(it.minDet, 0.0) << what << ": stage " << it.stage << " iteration " << it.iteration;
    const double before = it.iteration == 1 ? result.stages[it.summary].startEnergy : result.history[i - 1].energy;
    EXPECT_LE(it.energy, before * (1 + 1e-12)) << what << ": stage " << it.stage << " iteration " << it.iteration;
  }
  EXPECT_EQ(result.maxFlipped, 0) << what;
  EXPECT_GT(result.minDet, 0.0) << what;
}

}  // namespace

TEST(SmoothFinish, NoisyCubeChartsBecomeTheExactCubeMap) {
  // Seams off by up to 0.05 cells: the finish rounds the quarter turns and translations,
  // finds the 8 corners as cones (holonomy a quarter turn) and puts them on the grid.
  const int n = 3;
  CubeMap c = makeNoisyCubeMap(n, 0.05);
  for (FinishRounding rounding : {FinishRounding::Nearest, FinishRounding::Greedy}) {
    SmoothFinishOptions options;
    options.rounding = rounding;
    SmoothFinishResult f = finishSmoothMap(c.mesh, c.cut, c.noisy, options);
    const std::string what = rounding == FinishRounding::Nearest ? "nearest" : "greedy";
    expectExactMap(c.mesh, f, what);
    EXPECT_EQ(f.singularVertices.size(), 8u) << what;
    for (int k : f.singularIndex4) EXPECT_EQ(k, 1) << what;
    EXPECT_EQ(f.flippedBeforeRepair, 0) << what;
    EXPECT_LE(f.translationRounding, 0.1) << what;
    EXPECT_LE(f.coneRounding, 0.1) << what;
    // Close to the exact charts up to one global shift (the anchor keeps it small).
    EXPECT_LE(f.maxUvChange, 0.15) << what;
    QuadMeshQuality q;
    expectCleanCage(c.mesh, f, what, &q);
    EXPECT_EQ(q.topology.faces, 6 * (2 * n) * (2 * n)) << what;
  }
}

TEST(SmoothFinish, ExactInputIsAFixedPoint) {
  CubeMap c = makeNoisyCubeMap(2, 0.0);
  SmoothFinishResult f = finishSmoothMap(c.mesh, c.cut, c.exact);
  expectExactMap(c.mesh, f, "exact");
  EXPECT_LE(f.maxUvChange, 1e-7);  // the solver's relative diagonal shift (1e-10)
  EXPECT_LE(std::fabs(f.energy), 1e-9);
}

namespace {

struct SampleCase {
  const char* file;
  int faces;
  // Thresholds on the schedule's residuals before the finish (the values measured at
  // these face counts with some margin; printed below): seam angle in degrees,
  // translation and cone distance to Z^2 in cells (max norm). Cones are not integral
  // before the finish (a locked seam leaves a cone on a cell centre, 0.5), so no
  // threshold below 0.5 is claimed for them.
  double angleDegrees, translation, singularity;
  // A clean cage (pure quads, every irregular vertex at a cone) is asserted where it
  // holds; elsewhere the folds left and the non-quads there are bounded and printed.
  // (Spot, kitten and fandisk used to leave folds next to adjacent cone pairs the
  // schedule creates one mesh edge apart; the finish now cancels opposite pairs and
  // separates same-sign ones.)
  bool clean;
  int maxFolds, maxNonQuads, maxHoles;
};
// Names the case in test listings (ctest shows the bytes of the struct otherwise).
void PrintTo(const SampleCase& c, std::ostream* os) { *os << c.file << " @" << c.faces; }

}  // namespace

class SmoothSample : public ::testing::TestWithParam<SampleCase> {};

TEST_P(SmoothSample, ScheduleThenFinishGivesAnExactMapAndAManifoldCage) {
  const SampleCase& c = GetParam();
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath(c.file)).mesh;
  SmoothMapStageOptions options;
  options.smooth.targetFaces = c.faces;
  options.smooth.linearSolver = SmoothOptions::LinearSolver::EigenSimplicial;
  SmoothMapStage stage = runSmoothMapStage(mesh, options);
  const SmoothResult& r = stage.smooth;
  const SmoothFinishResult& f = stage.finish;
  std::cout << "[ smooth ] " << c.file << " @" << c.faces << ": " << r.totalIterations << " iterations, "
            << stage.secondsSmooth << " s; before the finish: angle " << r.residuals.maxAngleDegrees << " deg, length "
            << r.residuals.maxLengthRatio << ", translation " << r.residuals.maxTranslation << ", singular "
            << r.residuals.maxSingularity << " (" << r.residuals.singularVertices << " singular); finish: "
            << f.singularVertices.size() << " cones, " << f.seamSegments << " segments, rounding translation "
            << f.translationRounding << " cone " << f.coneRounding << ", max uv change " << f.maxUvChange << ", folded "
            << f.flippedBeforeStiffening << " -> " << f.flippedBeforeRepair << " (stiffening) -> " << f.flipped
            << " (repair), " << stage.secondsFinish << " s\n";
  std::cout << "[ cones ] " << c.file << ": " << f.conesBeforeCancellation << " before dipole cancellation (index sum "
            << f.indexSum4Before << "), " << f.cancelledDipoles << " dipoles cancelled, " << f.singularVertices.size()
            << " after (index sum " << f.indexSum4 << "), " << f.separatedConePairs << " pairs separated\n";
  expectMonotoneAndFlipFree(r, c.file);
  // Cancelling a dipole removes two cones and keeps the index sum; on these closed
  // samples it is 4 chi (Poincare-Hopf) before and after.
  EXPECT_EQ(static_cast<int>(f.singularVertices.size()), f.conesBeforeCancellation - 2 * f.cancelledDipoles) << c.file;
  const int chi4 = 4 * (static_cast<int>(mesh.n_vertices()) - static_cast<int>(mesh.n_edges()) + static_cast<int>(mesh.n_faces()));
  EXPECT_EQ(f.indexSum4Before, chi4) << c.file;
  EXPECT_EQ(f.indexSum4, chi4) << c.file;
  EXPECT_LE(r.residuals.maxAngleDegrees, c.angleDegrees) << c.file;
  EXPECT_LE(r.residuals.maxTranslation, c.translation) << c.file;
  EXPECT_LE(r.residuals.maxSingularity, c.singularity) << c.file;
  expectExactMap(mesh, f, c.file, c.clean);
  if (c.clean) {
    expectCleanCage(mesh, f, c.file);
    return;
  }
  EXPECT_LE(f.flipped, c.maxFolds) << c.file;
  QuadExtractionStage quads = runQuadExtraction(mesh, f.map);
  QuadMeshQuality q = measureQuadMeshQuality(quads.quads, &mesh, {});
  EXPECT_TRUE(q.topology.manifold) << c.file;
  EXPECT_EQ(q.topology.genus, q.referenceTopology.genus) << c.file;
  // Holes: faces the extractor could not build inside the folds.
  EXPECT_LE(q.topology.boundaryLoops - q.referenceTopology.boundaryLoops, c.maxHoles) << c.file;
  EXPECT_NEAR(q.topology.faces, c.faces, 0.15 * c.faces) << c.file;
  EXPECT_LE(q.nonQuads, c.maxNonQuads) << c.file;
  std::printf("[ known ] %s @%d: %d folds left next to cone pairs, %d non-quads, %d holes, %d faces\n", c.file, c.faces,
              f.flipped, q.nonQuads, q.topology.boundaryLoops - q.referenceTopology.boundaryLoops, q.topology.faces);
}

INSTANTIATE_TEST_SUITE_P(Samples, SmoothSample,
                         ::testing::Values(SampleCase{"torus.obj", 1000, 0.05, 0.005, 0.5, true, 0, 0, 0},
                                           // Coarse: the schedule leaves one dipole 4-8 cut edges
                                           // apart (cancelled by the wider retry); seams 7.8 deg off.
                                           SampleCase{"torus.obj", 500, 10.0, 0.2, 0.5, true, 0, 0, 0},
                                           SampleCase{"spot.obj", 3000, 1.0, 0.2, 0.5, true, 0, 0, 0},
                                           SampleCase{"kitten.obj", 3000, 0.2, 0.01, 0.5, true, 0, 0, 0},
                                           // Sharp features the schedule does not align to: seams
                                           // 7.8 degrees and 0.46 cells off before the finish.
                                           SampleCase{"fandisk.obj", 3000, 10.0, 0.5, 0.5, true, 0, 0, 0}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           // Two torus cases: the coarse one is named by its face count.
                           return info.param.faces == 500 ? name + "_500" : name;
                         });

// The samples the full-schedule cases above leave out (open camelhead, genus-4
// fertility, bob): the barrier holds at every
// accepted iterate of every stage. The whole schedule on camelhead (22.7k faces) or
// fertility takes minutes, so each of the default stages is cut to a few iterations:
// the invariant is per step, and every stage's weights (seams, translations,
// singularities, tightening) still get their turn.
class SmoothIterates : public ::testing::TestWithParam<const char*> {};

TEST_P(SmoothIterates, EveryStageOfTheScheduleStaysFlipFreeAndMonotone) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath(GetParam())).mesh;
  SmoothOptions options;
  options.targetFaces = 1000;
  options.linearSolver = SmoothOptions::LinearSolver::EigenSimplicial;
  options.stages = defaultSmoothSchedule();
  for (SmoothStage& stage : options.stages) stage.maxIterations = 3;
  SmoothParametrizer parametrizer(mesh, options);
  SmoothResult r = parametrizer.run();
  EXPECT_EQ(r.stages.size(), options.stages.size()) << GetParam();
  EXPECT_GE(r.totalIterations, static_cast<int>(options.stages.size())) << GetParam();
  expectMonotoneAndFlipFree(r, GetParam());
  EXPECT_EQ(r.maxFlipped, 0) << GetParam();
  EXPECT_GT(r.minDet, 0.0) << GetParam();
  std::cout << "[ smooth ] " << GetParam() << ": " << r.totalIterations << " iterations over " << r.stages.size()
            << " stages, min det J " << r.minDet << ", " << r.seconds << " s\n";
}

INSTANTIATE_TEST_SUITE_P(Samples, SmoothIterates,
                         ::testing::Values("camelhead.obj", "fertility.obj", "bob_small.obj"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });
