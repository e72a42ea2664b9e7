#include "local/LocalRemesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "local/LocalResiduals.h"
#include "quality/MapQuality.h"

namespace quadcage {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

FieldConstraints changedConstraints(const FieldConstraints& current, const Region& region,
                                    const LocalRemeshOptions& options) {
  FieldConstraints next;
  next.featureEdge = current.featureEdge;
  next.indexTargets = options.replaceStoredIndexTargets ? options.storedIndexTargets : current.indexTargets;
  next.lineEdge = current.lineEdge;
  if (!options.lineEdges.empty()) {
    next.lineEdge.resize(region.edgeRole.size(), 0);
    for (int e : options.lineEdges)
      if (e >= 0 && e < static_cast<int>(next.lineEdge.size())) next.lineEdge[e] = 1;
  }
  std::vector<char> replaced(region.faceRole.size(), 0);
  for (const FaceDirection& d : options.directions)
    if (d.face >= 0 && d.face < static_cast<int>(replaced.size())) replaced[d.face] = 1;
  for (const FaceDirection& d : current.directions) {
    if (replaced[d.face]) continue;
    if (options.clearInnerConstraints && region.faceRole[d.face] == RegionRole::Inner) continue;
    next.directions.push_back(d);
  }
  for (const FaceDirection& d : options.directions)
    if (d.face >= 0 && d.face < static_cast<int>(replaced.size())) next.directions.push_back(d);
  std::stable_sort(next.directions.begin(), next.directions.end(),
                   [](const FaceDirection& a, const FaceDirection& b) { return a.face < b.face; });
  return next;
}

FieldConstraints constraintsForSolve(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                     const FieldConstraints& stored, const LocalState& state,
                                     const LocalRemeshOptions& options) {
  if (options.indexTargets.empty() && !options.keepOtherIndices && !options.keepSingularIndices) return stored;
  FieldConstraints c = stored;
  std::vector<IndexTarget> changes;
  if (options.keepOtherIndices || options.keepSingularIndices) {
    for (int v : region.vertices) {
      if (geometry.boundaryVertex[v] || findIndexTarget(stored.indexTargets, v)) continue;
      int sum = 0;
      for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges())
        sum += acrossSign(h) * state.field.periodJump[h.edge().idx()];
      const int index4 = geometry.baseIndex4[v] - sum;
      const bool mayChange = !options.indexMayChange.empty() && options.indexMayChange[v];
      if (options.keepOtherIndices || (index4 != 0 && !mayChange)) changes.push_back({v, index4});
    }
  }
  changes.insert(changes.end(), options.indexTargets.begin(), options.indexTargets.end());
  c.indexTargets = mergeIndexTargets(stored.indexTargets, changes);
  return c;
}

LocalRemeshResult localRemesh(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                              const LocalRemeshOptions& options) {
  LocalRemeshResult result;
  auto start = Clock::now();
  std::vector<int> faces = options.innerFaces;
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  std::vector<std::string>& failures = result.failures;
  int firstRegionSingularities = -1;
  bool targetsRefused = false;
  // A cancelled operation ends at once: nothing of the attempt is kept, state untouched.
  auto cancelled = [&]() {
    if (!options.cancel || !options.cancel()) return false;
    result.cancelled = true;
    result.success = false;
    result.message = "cancelled";
    result.field = LocalFieldResult{};
    result.cut = LocalCutResult{};
    result.param = LocalParamResult{};
    result.cagePatch = CagePatch{};
    result.quads = QuadExtractionStage{};
    result.seconds.total = since(start);
    return true;
  };
  for (int attempt = 0; attempt <= std::max(0, options.maxGrowRounds); ++attempt) {
    if (cancelled()) return result;
    LocalRemeshTimings t;
    auto t0 = Clock::now();
    if (attempt > 0) faces = growFaces(mesh, faces, options.ringWidth);
    if (options.absorbFolds) {
      static const std::vector<int> none;
      FoldAbsorption a = absorbNearbyFolds(mesh, geometry, state.map, faces,
                                           options.cage ? options.cage->repairedTriangles : none, options.folds);
      faces = std::move(a.faces);
      result.absorbedFaces += a.addedFaces;
    }
    Region region = makeRegion(mesh, faces);
    result.grown = attempt;
    result.regionFaces = static_cast<int>(faces.size());
    result.innerFaces = faces;
    t.region = since(t0);
    LocalState next;
    LocalValidation& check = result.validation;
    check = LocalValidation{};
    try {
      // Field.
      auto t1 = Clock::now();
      next.constraints = changedConstraints(state.constraints, region, options);
      const FieldConstraints solveConstraints = constraintsForSolve(mesh, geometry, region, next.constraints, state, options);
      result.field = computeLocalCrossField(mesh, geometry, region, solveConstraints, state.field, options.field,
                                            &state.singularVertices);
      next.field = result.field.solve.field;
      next.singularVertices = result.field.singularVertices;
      if (attempt == 0) firstRegionSingularities = result.field.regionSingularitiesBefore;
      t.field = since(t1);
      if (cancelled()) return result;
      // Cut graph.
      auto t2 = Clock::now();
      result.cut = computeLocalCutGraph(mesh, geometry, region, state.cut, next.singularVertices);
      next.cut = result.cut.cut;
      for (int e : localCombingConflicts(mesh, region, next.field, next.cut, state.combed)) {
        next.cut.edgeKind[e] = CutKind::Singularity;
        ++next.cut.singularityCutEdges;
        ++result.cut.combingEdges;
      }
      t.cut = since(t2);
      for (int v : next.singularVertices) {
        if (!region.isRegionVertex[v]) continue;
        auto vh = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh);
        bool on = vh.is_boundary();
        for (auto h : vh.outgoing_halfedges()) on = on || next.cut.isCut(h.edge().idx());
        check.cutValid = check.cutValid && on;
      }
      if (cancelled()) return result;
      // Map.
      auto t3 = Clock::now();
      LocalParamOptions param = options.param;
      param.miq.featureEdges = withLineEdges(param.miq.featureEdges, next.constraints);
      // The untangler checks the map's turning at the region's cones against these.
      if (result.field.solve.indices.index4.size() == mesh.n_vertices())
        param.repair.vertexIndex4 = result.field.solve.indices.index4;
      param.repairIntegerTolerance = options.integerTolerance;
      result.param = computeLocalParametrization(mesh, geometry, region, next.field, next.cut, next.singularVertices,
                                                 state.combed, state.map, param);
      t.mapSolversBuilt = result.param.solversBuilt;
      t.mapSolverCalls = result.param.solverCalls;
      t.mapFactorisations = result.param.solverFactorisations;
      t.mapFixedOnRelaxedFactor = result.param.fixedOnRelaxedFactor;
      t.mapSecondsFactorisation = result.param.secondsSolverFactorisation;
      t.mapSecondsSetup = result.param.secondsSolverSetup;
      t.mapSecondsRepair = result.param.secondsRepair;
      next.combed = std::move(result.param.combed);
      next.map = std::move(result.param.map);
      t.param = since(t3);
      if (cancelled()) return result;
      // Validation of the map in the region.
      auto t4 = Clock::now();
      for (int f : region.innerFaces) {
        auto fh = mesh.face_handle(static_cast<unsigned>(f));
        if (geometry.frames[f].area > 0 && uvSignedArea(mesh, next.map, fh) <= 0) {
          ++check.flippedInner;
          check.flippedFaces.push_back(f);
        }
      }
      auto seam = [&](int e) {
        auto eh = mesh.edge_handle(static_cast<unsigned>(e));
        if (mesh.is_boundary(eh)) return;
        EdgeTransition tr = edgeTransition(mesh, next.map, eh);
        double r = tr.residual;
        if (!next.cut.isCut(e))  // uncut: the identity
          r = std::max(r, std::max(std::fabs(tr.translation[0]), std::fabs(tr.translation[1])) +
                              (tr.rotation % 4 != 0 ? 1.0 : 0.0));
        check.seamlessResidual = std::max(check.seamlessResidual, r);
      };
      for (int e : region.innerEdges) seam(e);
      for (int e : region.boundaryEdges) seam(e);
      check.integerResidual = singularGridResidual(mesh, region, next.map, next.singularVertices);
      if (!next.constraints.lineEdge.empty())
        for (int f : region.innerFaces)
          for (auto hh : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
            if (!next.constraints.lineEdge[hh.edge().idx()]) continue;
            const Uv& a = next.map.cornerUv[hh.prev().idx()];
            const Uv& b = next.map.cornerUv[hh.idx()];
            const double r = std::min(std::fabs(a[0] - b[0]) + std::fabs(a[0] - std::round(a[0])),
                                      std::fabs(a[1] - b[1]) + std::fabs(a[1] - std::round(a[1])));
            check.lineResidual = std::max(check.lineResidual, r);
          }
      t.validation = since(t4);
      std::ostringstream why;
      if (!check.cutValid) why << "a singularity is off the cut; ";
      if (check.flippedInner > 0) why << check.flippedInner << " flipped triangles; ";
      if (!(check.seamlessResidual <= options.seamlessTolerance)) {
        why << "seamless residual " << check.seamlessResidual;
        const LocalParamResult& p = result.param;
        why << " (" << p.conflictingFixedCorners << " conflicting outer corners, " << p.solver.inconsistentConstraints
            << " inconsistent constraints, " << p.solver.integersNotGuaranteed << " integers not guaranteed)";
        why << "; ";
      }
      if (!(check.integerResidual <= options.integerTolerance)) why << "singularities off the grid by " << check.integerResidual << "; ";
      if (!(check.lineResidual <= options.integerTolerance))
        why << "hard feature line edges off their iso-line by " << check.lineResidual << "; ";
      // Extraction (global; the map outside is unchanged, so its defects are too).
      if (why.str().empty() && options.extract) {
        if (cancelled()) return result;
        auto t5 = Clock::now();
        if (options.cage) {
          StitchOptions stitch = options.stitch;
          stitch.extraction = options.extraction;
          result.cagePatch = computeCagePatch(mesh, state.map, next.map,
                                              changedTriangles(mesh, state.map, next.map, region.innerFaces),
                                              *options.cage, stitch);
          result.quads = QuadExtractionStage{};
          if (result.cagePatch.global) {
            result.quads.report = result.cagePatch.globalExtraction;
            result.quads.report.positions.clear();
            result.quads.report.faces.clear();
          } else {
            result.quads.report.stats = options.cage->stats;
            result.quads.report.stats.faces = options.cage->aliveFaces -
                                              static_cast<int>(result.cagePatch.removedFaces.size()) +
                                              static_cast<int>(result.cagePatch.newFaces.size());
            result.quads.report.defectTriangles = options.cage->defectTriangles;
          }
        } else {
          result.quads = runQuadExtraction(mesh, next.map, options.extraction);
        }
        const auto& report = result.quads.report;
        check.nonQuads = report.stats.nonQuads;
        check.extractionClean = report.clean();
        for (int f : report.defectTriangles)
          if (f >= 0 && f < static_cast<int>(mesh.n_faces()) && region.faceRole[f] != RegionRole::None) ++check.regionDefects;
        next.nonQuadFaces = check.nonQuads;
        next.extractionClean = check.extractionClean;
        t.extraction = since(t5);
        const bool baselineClean = state.nonQuadFaces < 0 || state.extractionClean;
        if (baselineClean ? !check.extractionClean : (check.regionDefects > 0 || check.nonQuads > state.nonQuadFaces))
          why << "extraction not pure quads (" << check.nonQuads << " non-quads, " << check.regionDefects
              << " defect triangles in the region); ";
      }
      check.failure = why.str();
      check.valid = check.failure.empty();
    } catch (const IndexTargetError& e) {
      check.valid = false;
      check.failure = std::string(e.what()) + "; ";
      targetsRefused = true;
    } catch (const std::exception& e) {
      check.valid = false;
      check.failure = e.what();
    }
    t.total = since(t0);
    result.attempts.push_back(t);
    result.seconds.region += t.region;
    result.seconds.field += t.field;
    result.seconds.cut += t.cut;
    result.seconds.param += t.param;
    result.seconds.extraction += t.extraction;
    result.seconds.validation += t.validation;
    if (check.valid) {
      if (cancelled()) return result;
      result.success = true;
      state = std::move(next);
      std::ostringstream msg;
      msg << "region of " << faces.size() << " faces remeshed";
      if (attempt > 0) msg << " after growing it " << attempt << " time" << (attempt > 1 ? "s" : "");
      result.message = msg.str();
      result.seconds.total = since(start);
      return result;
    }
    failures.push_back(check.failure);
    // Every vertex a grown region adds keeps its index: growing cannot fix the targets.
    if (targetsRefused && options.keepOtherIndices) break;
  }
  // Every attempt failed: the state was never written. Say why.
  result.rolledBack = true;
  std::ostringstream msg;
  const bool constraintsChanged = !options.directions.empty() || options.clearInnerConstraints || !options.lineEdges.empty();
  if (targetsRefused)
    msg << "index targets refused: ";
  else if (firstRegionSingularities == 1 && constraintsChanged)
    msg << "a region with a single singularity cannot move it (Peng et al. 2011): ";
  else if (firstRegionSingularities == 2 && result.field.regionSingularitiesAfter < 2)
    msg << "a region with only two singularities cannot cancel them (Peng et al. 2011): ";
  msg << "no valid map after " << result.attempts.size() << " attempt" << (result.attempts.size() > 1 ? "s" : "")
      << " (region grown to " << faces.size() << " faces); last: " << failures.back() << "rolled back";
  result.message = msg.str();
  result.seconds.total = since(start);
  return result;
}

}  // namespace quadcage
