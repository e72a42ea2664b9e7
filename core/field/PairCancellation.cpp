#include "field/PairCancellation.h"

#include <algorithm>
#include <chrono>

namespace quadcage {

namespace {

OpenMesh::SmartVertexHandle vertexOf(const TriMesh& mesh, int v) {
  return OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh);
}

// Vertices reached from `seeds` over mesh edges without leaving the straight-line ball
// (centre, radius): the part of the ball on the pair's sheet of the surface, not a
// finger or ear that only comes close in space.
std::vector<int> connectedBall(const TriMesh& mesh, const std::vector<int>& seeds, const Vec3& centre, double radius,
                               std::vector<int>& stamp, int mark) {
  std::vector<int> ball, stack;
  for (int s : seeds)
    if (stamp[s] != mark) {
      stamp[s] = mark;
      stack.push_back(s);
    }
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    ball.push_back(v);
    for (auto w : vertexOf(mesh, v).vertices()) {
      if (stamp[w.idx()] == mark || (mesh.point(w) - centre).norm() > radius) continue;
      stamp[w.idx()] = mark;
      stack.push_back(w.idx());
    }
  }
  return ball;
}

// Per face: a hard direction that pins the cones near it (everything but curvature,
// which is only a hint where the surface is clearly anisotropic).
std::vector<char> anchoringFaces(const TriMesh& mesh, const FieldConstraints& constraints) {
  std::vector<char> anchoring(mesh.n_faces(), 0);
  for (const FaceDirection& d : constraints.directions)
    if (d.source != ConstraintSource::Curvature) anchoring[static_cast<size_t>(d.face)] = 1;
  return anchoring;
}

}  // namespace

PairCancellationPlan planPairCancellation(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                          const FieldConstraints& constraints, const CrossFieldResult& field,
                                          const PairCancellationOptions& options) {
  PairCancellationPlan plan;
  const double h = options.edgeLength;
  if (!(options.distance > 0) || !(h > 0)) return plan;
  const double reach = options.distance * h;
  const std::vector<char> anchoring = anchoringFaces(mesh, constraints);
  std::vector<char> hardFace(mesh.n_faces(), 0);
  for (const FaceDirection& d : constraints.directions) hardFace[static_cast<size_t>(d.face)] = 1;
  auto indexCanChange = [&](int v) {
    for (auto f : vertexOf(mesh, v).faces())
      if (!hardFace[f.idx()]) return true;
    return false;
  };
  auto anchored = [&](const Singularity& s) {
    if (s.boundary || geometry.boundaryVertex[s.vertex] || findIndexTarget(constraints.indexTargets, s.vertex))
      return true;
    for (auto f : vertexOf(mesh, s.vertex).faces())
      if (anchoring[f.idx()]) return true;
    return !indexCanChange(s.vertex);
  };

  struct Candidate {
    double d;
    int positive, negative;
  };
  std::vector<Candidate> candidates;
  const auto& sing = field.indices.singularities;
  for (size_t i = 0; i < sing.size(); ++i)
    for (size_t j = i + 1; j < sing.size(); ++j) {
      const double d = (mesh.point(vertexOf(mesh, sing[i].vertex)) - mesh.point(vertexOf(mesh, sing[j].vertex))).norm();
      if (d >= reach) continue;
      if (sing[i].index4 + sing[j].index4 != 0) {
        // Same sign (or unequal magnitudes): nothing to cancel (see the header).
        ++plan.closeSameSignPairs;
        continue;
      }
      if (anchored(sing[i]) || anchored(sing[j])) {
        ++plan.closeAnchoredPairs;
        continue;
      }
      const bool iPositive = sing[i].index4 > 0;
      candidates.push_back({d, iPositive ? sing[i].vertex : sing[j].vertex, iPositive ? sing[j].vertex : sing[i].vertex});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.d != y.d ? x.d < y.d : std::make_pair(x.positive, x.negative) < std::make_pair(y.positive, y.negative);
  });

  std::vector<char> singular(mesh.n_vertices(), 0), paired(mesh.n_vertices(), 0), target(mesh.n_vertices(), 0);
  for (const Singularity& s : sing) singular[s.vertex] = 1;
  std::vector<char> freeFace(mesh.n_faces(), 0);
  std::vector<int> stamp(mesh.n_vertices(), -1);
  int mark = 0;
  for (const Candidate& c : candidates) {
    if (paired[c.positive] || paired[c.negative]) continue;
    const Vec3 a = mesh.point(vertexOf(mesh, c.positive)), b = mesh.point(vertexOf(mesh, c.negative));
    const Vec3 mid = 0.5 * (a + b);
    const double radius = std::max(c.d, h);
    // The pair must be joined inside its ball, else it would not cancel but move.
    std::vector<int> ball = connectedBall(mesh, {c.positive}, mid, radius, stamp, mark++);
    if (stamp[c.negative] != mark - 1) {
      ++plan.closeAnchoredPairs;
      continue;
    }
    paired[c.positive] = paired[c.negative] = 1;
    plan.pairs.push_back({c.positive, c.negative, c.d});
    for (int v : ball) {
      // Cones not (yet) in a pair stay free; those of earlier pairs are cancelled too.
      const bool otherCone = singular[v] && v != c.positive && v != c.negative && !paired[v];
      if (geometry.boundaryVertex[v] || otherCone || !indexCanChange(v) || findIndexTarget(constraints.indexTargets, v))
        continue;
      target[v] = 1;
    }
    if (options.localSolve) {
      const double grown = radius + std::max(0.0, options.marginEdgeLengths) * h;
      for (int v : connectedBall(mesh, {c.positive, c.negative}, mid, grown, stamp, mark++))
        for (auto f : vertexOf(mesh, v).faces()) freeFace[f.idx()] = 1;
    }
  }
  for (size_t v = 0; v < mesh.n_vertices(); ++v)
    if (target[v]) plan.zeroTargets.push_back({static_cast<int>(v), 0});
  if (options.localSolve && !plan.pairs.empty()) {
    // A targeted vertex needs all its faces free, else its ring is partly frozen.
    for (const IndexTarget& t : plan.zeroTargets)
      for (auto f : vertexOf(mesh, t.vertex).faces()) freeFace[f.idx()] = 1;
    plan.scope.faceFree = std::move(freeFace);
  }
  return plan;
}

PairCancellationResult cancelCloseSingularPairs(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                const FieldConstraints& constraints,
                                                const CrossFieldOptions& fieldOptions, CrossFieldResult& field,
                                                const PairCancellationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PairCancellationResult result;
  result.singularitiesBefore = result.singularitiesAfter = static_cast<int>(field.indices.singularities.size());
  if (fieldOptions.solver != FieldSolverKind::Miq) return result;  // no period jumps to constrain
  result.plan = planPairCancellation(mesh, geometry, constraints, field, options);
  if (!result.plan.pairs.empty()) {
    FieldConstraints withTargets = constraints;
    withTargets.indexTargets = mergeIndexTargets(result.plan.zeroTargets, constraints.indexTargets);
    try {
      const CrossField current = field.field;
      field = computeCrossField(mesh, geometry, withTargets, fieldOptions, result.plan.scope, &current);
      result.applied = true;
    } catch (const IndexTargetError& error) {  // the field stays as it was
      result.message = error.what();
    }
  }
  result.singularitiesAfter = static_cast<int>(field.indices.singularities.size());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace quadcage
