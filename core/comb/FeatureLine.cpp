#include "comb/FeatureLine.h"

#include "comb/FeatureLoop.h"
#include "edit/SurfacePaths.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>

namespace quadcage {

std::vector<SurfaceSample> projectFeatureLine(const TriMesh& mesh, const SurfaceProjector& projector,
                                              const std::vector<Vec3>& points, double maxSurfaceDistance) {
  if (points.empty()) throw std::invalid_argument("the feature line has no point");
  if (projector.empty()) throw std::invalid_argument("the mesh has no area to draw a feature line on");
  std::vector<SurfaceSample> samples;
  ClosestPoint hint;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw std::invalid_argument("feature line point " + std::to_string(i) + " is not finite");
    ClosestPoint c = hint.face >= 0 ? projector.closest(p, hint) : projector.closest(p);
    if (c.face < 0) throw std::invalid_argument("feature line point " + std::to_string(i) + " has no closest surface point");
    const double distance = std::sqrt(c.squaredDistance);
    if (maxSurfaceDistance > 0 && distance > maxSurfaceDistance)
      throw std::invalid_argument("feature line point " + std::to_string(i) + " is off the surface (" +
                                  std::to_string(distance) + " from it, more than " + std::to_string(maxSurfaceDistance) + ")");
    samples.push_back(sampleInFace(mesh, c.face, c.point));
    hint = c;
  }
  return samples;
}

int nearestVertex(const TriMesh& mesh, const SurfaceSample& sample) {
  const Vec3 p = samplePoint(mesh, sample);
  auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(sample.face)), mesh);
  int best = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (auto v : f.vertices()) {
    const double d = (mesh.point(v) - p).sqrnorm();
    if (d < bestDistance) bestDistance = d, best = v.idx();
  }
  for (bool moved = true; moved;) {  // a badly shaped face: a neighbour may be nearer
    moved = false;
    for (auto w : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(best)), mesh).vertices()) {
      const double d = (mesh.point(w) - p).sqrnorm();
      if (d < bestDistance) bestDistance = d, best = w.idx(), moved = true;
    }
  }
  return best;
}

namespace {

// Dijkstra on edge lengths from one vertex to another, reusing its arrays (only the
// vertices it reached are reset), so that many short hops on a big mesh stay cheap.
class EdgePathSearch {
 public:
  explicit EdgePathSearch(const TriMesh& mesh)
      : mesh_(mesh), distance_(mesh.n_vertices(), std::numeric_limits<double>::infinity()), previous_(mesh.n_vertices(), -1) {}

  // Vertices from `from` (excluded) to `to` (included); false: not reachable.
  bool path(int from, int to, std::vector<int>& out) {
    for (int v : touched_) distance_[v] = std::numeric_limits<double>::infinity(), previous_[v] = -1;
    touched_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    distance_[from] = 0;
    touched_.push_back(from);
    queue.push({0.0, from});
    bool reached = false;
    while (!queue.empty()) {
      auto [d, v] = queue.top();
      queue.pop();
      if (d > distance_[v]) continue;
      if (v == to) {
        reached = true;
        break;
      }
      for (auto h : OpenMesh::make_smart(mesh_.vertex_handle(static_cast<unsigned>(v)), mesh_).outgoing_halfedges()) {
        const int w = h.to().idx();
        const double next = d + (mesh_.point(h.to()) - mesh_.point(h.from())).norm();
        if (next < distance_[w]) {
          if (std::isinf(distance_[w])) touched_.push_back(w);
          distance_[w] = next;
          previous_[w] = v;
          queue.push({next, w});
        }
      }
    }
    if (!reached) return false;
    const size_t start = out.size();
    for (int v = to; v != from; v = previous_[v]) out.push_back(v);
    std::reverse(out.begin() + static_cast<std::ptrdiff_t>(start), out.end());
    return true;
  }

 private:
  const TriMesh& mesh_;
  std::vector<double> distance_;
  std::vector<int> previous_;
  std::vector<int> touched_;
};

int edgeBetween(const TriMesh& mesh, int a, int b) {
  auto h = mesh.find_halfedge(mesh.vertex_handle(static_cast<unsigned>(a)), mesh.vertex_handle(static_cast<unsigned>(b)));
  return h.is_valid() ? mesh.edge_handle(h).idx() : -1;
}

// Back-tracking (a, b, a -> a) and detours around one triangle (a, b, c with a and c
// joined by an edge -> a, c: b is a sample's vertex off the shortest path; a hard line
// through all three corners of a triangle would flatten it onto its iso-line). A loop
// is treated cyclically.
void straighten(const TriMesh& mesh, std::vector<int>& walk, bool closed) {
  for (bool changed = true; changed;) {
    changed = false;
    const size_t m = walk.size();
    if (m < (closed ? 4u : 3u)) return;
    for (size_t i = closed ? 0 : 1; i < (closed ? m : m - 1) && !changed; ++i) {
      const size_t next = (i + 1) % m;
      const int a = walk[(i + m - 1) % m], c = walk[next];
      if (a == c) {
        walk.erase(walk.begin() + static_cast<std::ptrdiff_t>(std::max(i, next)));
        walk.erase(walk.begin() + static_cast<std::ptrdiff_t>(std::min(i, next)));
        changed = true;
      } else if (edgeBetween(mesh, a, c) >= 0) {
        walk.erase(walk.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
}

}  // namespace

FeatureLinePath snapFeatureLine(const TriMesh& mesh, const std::vector<SurfaceSample>& samples,
                                const FeatureLineSnapOptions& options) {
  if (samples.empty()) throw std::invalid_argument("the feature line has no sample on the surface");
  FeatureLinePath path;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].face < 0 || samples[i].face >= static_cast<int>(mesh.n_faces()))
      throw std::invalid_argument("feature line sample " + std::to_string(i) + " is not on a face of the mesh");
    path.sampleVertices.push_back(nearestVertex(mesh, samples[i]));
  }
  path.closed = samples.size() > 2 && options.closeDistance > 0 &&
                (samplePoint(mesh, samples.front()) - samplePoint(mesh, samples.back())).norm() <= options.closeDistance;
  std::vector<int> targets;
  for (int v : path.sampleVertices)
    if (targets.empty() || targets.back() != v) targets.push_back(v);
  if (path.closed && targets.back() != targets.front()) targets.push_back(targets.front());

  // Hop by hop; a vertex that undoes the previous step (a, b, a) pops b instead.
  EdgePathSearch search(mesh);
  std::vector<int>& walk = path.vertices;
  walk.push_back(targets.front());
  std::vector<int> hop;
  for (size_t i = 1; i < targets.size(); ++i) {
    hop.clear();
    if (!search.path(targets[i - 1], targets[i], hop))
      throw std::invalid_argument("the feature line cannot be snapped: vertex " + std::to_string(targets[i - 1]) +
                                  " and vertex " + std::to_string(targets[i]) +
                                  " lie on different components of the mesh");
    for (int v : hop) {
      if (walk.size() >= 2 && walk[walk.size() - 2] == v) walk.pop_back();
      else walk.push_back(v);
    }
  }
  if (path.closed) {
    walk.pop_back();  // the first vertex again
    straighten(mesh, walk, true);
    if (walk.size() < 3) path.closed = false;  // a loop that folded onto itself: a line
  }
  straighten(mesh, walk, path.closed);
  if (walk.size() < 2) throw std::invalid_argument("the feature line snaps to a single vertex (draw it longer than one mesh edge)");
  const size_t n = walk.size();
  for (size_t i = 0; i + 1 < n + (path.closed ? 1 : 0); ++i) {
    const int e = edgeBetween(mesh, walk[i], walk[(i + 1) % n]);
    if (e < 0) throw std::logic_error("snapFeatureLine: consecutive path vertices without an edge");
    path.edges.push_back(e);
  }
  return path;
}

std::vector<FaceDirection> featureLineDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                 const FeatureLinePath& path, int smoothing) {
  std::vector<char> taken(mesh.n_faces(), 0);
  std::vector<FaceDirection> result;
  const int n = static_cast<int>(path.vertices.size());
  auto at = [&](int i) {
    const int j = path.closed ? ((i % n) + n) % n : std::clamp(i, 0, n - 1);
    return mesh.point(mesh.vertex_handle(static_cast<unsigned>(path.vertices[j])));
  };
  const int k = std::max(0, path.closed ? std::min(smoothing, (n - 2) / 2) : smoothing);
  for (int i = 0; i < static_cast<int>(path.edges.size()); ++i) {
    const int a = path.vertices[i], b = path.vertices[(i + 1) % n];
    auto h = OpenMesh::make_smart(
        mesh.find_halfedge(mesh.vertex_handle(static_cast<unsigned>(a)), mesh.vertex_handle(static_cast<unsigned>(b))), mesh);
    Vec3 E = at(i + 1 + k) - at(i - k);
    if (!(E.norm() > 0)) E = mesh.point(h.to()) - mesh.point(h.from());
    for (auto g : {h, h.opp()}) {
      if (g.is_boundary()) continue;
      const int f = g.face().idx();
      if (taken[f] || !(geometry.frames[f].area > 0)) continue;
      taken[f] = 1;
      const double theta = angleInFace(geometry.frames[f], E);
      double canonical = snapAngle(theta - M_PI_2 * std::floor(theta / M_PI_2));
      if (canonical >= M_PI_2) canonical = 0.0;
      result.push_back({f, canonical, ConstraintSource::FeatureLine});
    }
  }
  std::sort(result.begin(), result.end(), [](const FaceDirection& x, const FaceDirection& y) { return x.face < y.face; });
  return result;
}

std::vector<FaceDirection> smoothedFeatureLineDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                         const FeatureLinePath& path, double smoothingLength,
                                                         double maxEdgeOffset) {
  const int n = static_cast<int>(path.vertices.size());
  auto at = [&](int i) { return mesh.point(mesh.vertex_handle(static_cast<unsigned>(path.vertices[i]))); };
  // Arc length at each path vertex (a loop: and back at the first, arc[n]).
  std::vector<double> arc{0.0};
  for (int i = 0; i < static_cast<int>(path.edges.size()); ++i) arc.push_back(arc.back() + (at((i + 1) % n) - at(i)).norm());
  const double total = arc.back();
  const double reach = path.closed ? std::min(smoothingLength, total / 4) : smoothingLength;
  auto pointAt = [&](double s) {  // the path's point at arc length s (wrapped around a loop, clamped on a line)
    s = path.closed ? s - total * std::floor(s / total) : std::clamp(s, 0.0, total);
    const int i = std::clamp(static_cast<int>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1, 0,
                             static_cast<int>(path.edges.size()) - 1);
    const double length = arc[i + 1] - arc[i];
    const double t = length > 0 ? (s - arc[i]) / length : 0.0;
    return at(i) + t * (at((i + 1) % n) - at(i));
  };
  std::vector<char> taken(mesh.n_faces(), 0);
  std::vector<FaceDirection> result;
  for (int i = 0; i < static_cast<int>(path.edges.size()); ++i) {
    const int a = path.vertices[i], b = path.vertices[(i + 1) % n];
    auto h = OpenMesh::make_smart(
        mesh.find_halfedge(mesh.vertex_handle(static_cast<unsigned>(a)), mesh.vertex_handle(static_cast<unsigned>(b))), mesh);
    const Vec3 E = at((i + 1) % n) - at(i);
    const double middle = 0.5 * (arc[i] + arc[i + 1]);
    Vec3 T = pointAt(middle + reach) - pointAt(middle - reach);
    if (!(T.norm() > 0)) T = E;
    for (auto g : {h, h.opp()}) {
      if (g.is_boundary()) continue;
      const int f = g.face().idx();
      if (taken[f] || !(geometry.frames[f].area > 0)) continue;
      taken[f] = 1;
      const double edge = angleInFace(geometry.frames[f], E);
      double offset = angleInFace(geometry.frames[f], T) - edge;  // as lines: mod pi, in [-pi/2, pi/2]
      offset -= M_PI * std::round(offset / M_PI);
      const double theta = edge + std::clamp(offset, -maxEdgeOffset, maxEdgeOffset);
      double canonical = snapAngle(theta - M_PI_2 * std::floor(theta / M_PI_2));
      if (canonical >= M_PI_2) canonical = 0.0;
      result.push_back({f, canonical, ConstraintSource::FeatureLine});
    }
  }
  std::sort(result.begin(), result.end(), [](const FaceDirection& x, const FaceDirection& y) { return x.face < y.face; });
  return result;
}

namespace {

bool sameDirections(const std::vector<FaceDirection>& a, const std::vector<FaceDirection>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const FaceDirection& x, const FaceDirection& y) { return x.face == y.face && x.theta == y.theta; });
}

}  // namespace

FeatureLineResult applyFeatureLine(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                                   const FeatureLinePath& path, const FeatureLineOptions& options) {
  if (path.edges.empty()) throw std::invalid_argument("the feature line has no edge");
  FeatureLineResult result;
  result.radius = options.radius > 0 ? options.radius : defaultStrokeRadius(1.0 / state.map.scale);
  const double h = 1.0 / state.map.scale;
  const bool hardLoop = options.hard && path.closed;
  // The two ways of giving a hard line's faces directions (see the header); the loop's
  // first, a line's second. An explicit smoothing picks the chord alone.
  auto smoothedDirections = [&] {
    return smoothedFeatureLineDirections(mesh, geometry, path,
                                         options.loopSmoothingLength > 0 ? options.loopSmoothingLength : h,
                                         options.maxEdgeOffsetDegrees * M_PI / 180);
  };
  auto chordDirections = [&] {
    return featureLineDirections(mesh, geometry, path, options.smoothing >= 0 ? options.smoothing : options.hard ? 2 : 0);
  };
  const bool smoothedFirst = hardLoop && options.smoothing < 0;
  result.directions = smoothedFirst ? smoothedDirections() : chordDirections();
  result.directionsKind = smoothedFirst ? "smoothed" : "chord";
  std::vector<SurfaceSample> roots;
  for (const FaceDirection& d : result.directions) roots.push_back({d.face, {1.0 / 3, 1.0 / 3, 1.0 / 3}});
  result.region = strokeRegion(mesh, roots, result.radius);
  LocalRemeshOptions remesh = options.remesh;
  remesh.innerFaces = result.region.faces;
  remesh.directions = result.directions;
  remesh.clearInnerConstraints = false;
  remesh.lineEdges.clear();
  if (options.hard) {
    remesh.lineEdges = path.edges;
    const auto& flags = state.constraints.lineEdge;
    for (int e : path.edges) result.newLineEdges += flags.empty() || !flags[e];
  }
  if (options.keepSingularities) {
    const double near = options.keepBeyond > 0 ? options.keepBeyond : h;
    const std::vector<double> toPath = edgeDistances(mesh, path.vertices, near);
    remesh.keepSingularIndices = true;
    remesh.indexMayChange.assign(mesh.n_vertices(), 0);
    for (size_t v = 0; v < toPath.size(); ++v) remesh.indexMayChange[v] = toPath[v] <= near;
  }
  // A hard loop: its cones' placements, computed one at a time (loopTargetAlternatives).
  std::vector<double> theta;
  std::vector<char> loopFixed;
  std::optional<LoopPlacements> placements;
  if (hardLoop) {
    theta = state.field.theta;  // the line's directions where it holds them
    for (const FaceDirection& d : result.directions) theta[d.face] = d.theta;
    // Faces whose direction the solve cannot change: the line's and the kept constraints'.
    loopFixed.assign(mesh.n_faces(), 0);
    for (const FaceDirection& d : result.directions) loopFixed[d.face] = 1;
    if (options.keepConstraints)
      for (const FaceDirection& d : state.constraints.directions) loopFixed[d.face] = 1;
    LoopTargetOptions loopOptions;
    loopOptions.edgeLength = h;
    loopOptions.band = options.loopBand;
    loopOptions.fixedFaces = &loopFixed;
    loopOptions.tryOrder = options.loopPlacements;
    placements.emplace(mesh, geometry, path, theta, loopOptions);
    result.loop = true;
    result.loopIndex4 = placements->circle().index4;
    result.loopMessage = placements->circle().message;
    if (!placements->circle().interior.valid) placements.reset();  // not a disc: solved as a line
  }
  // The remesh options for one placement: its targets, and the whole interior solved
  // (its index sum changes).
  auto withLoop = [&](const LoopTargets& loop) {
    LocalRemeshOptions o = remesh;
    o.indexTargets = mergeIndexTargets(remesh.indexTargets, loop.targets);
    std::vector<int> faces = result.region.faces;
    faces.insert(faces.end(), loop.interior.faces.begin(), loop.interior.faces.end());
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    o.innerFaces = faces;
    return o;
  };
  LoopTargets loop;
  const bool firstPlacement = placements && placements->next(loop);
  if (placements && !firstPlacement) {  // a real loop whose interior cannot take its singularities
    result.remesh.rolledBack = true;
    result.remesh.message = "hard loop refused: " + placements->circle().message;
    return result;
  }
  // localRemesh changes its state only on success, so every try runs on the same one;
  // clearing runs on a copy: a rolled-back operation leaves `state` exactly as it was.
  std::optional<LocalState> cleared;
  if (!options.keepConstraints) {
    cleared = state;
    result.clearedConstraints = clearBrushConstraints(mesh, cleared->constraints, result.region.faces);
  }
  LocalState& target = cleared ? *cleared : state;
  auto commit = [&] {
    if (result.remesh.success && cleared) state = std::move(*cleared);
    return result;
  };
  if (!placements) {
    result.remesh = localRemesh(mesh, geometry, target, remesh);
    ++result.directionTries;
    // A hard line that rolled back: once more with the other directions (same path, same
    // region: both give exactly the faces along the path), when they differ.
    if (!result.remesh.success && !result.remesh.cancelled && options.hard && options.smoothing < 0 &&
        options.retryOtherDirections) {
      std::vector<FaceDirection> other = smoothedFirst ? chordDirections() : smoothedDirections();
      if (!sameDirections(other, result.directions)) {
        LocalRemeshOptions retry = remesh;
        retry.directions = other;
        LocalRemeshResult second = localRemesh(mesh, geometry, target, retry);
        ++result.directionTries;
        if (second.success || second.cancelled) {
          result.directions = std::move(other);
          result.directionsKind = smoothedFirst ? "chord" : "smoothed";
          result.remesh = std::move(second);
        } else {
          result.remesh.message = "both directions rolled back (" + result.directionsKind + ": " + result.remesh.message +
                                  "; " + (smoothedFirst ? "chord" : "smoothed") + ": " + second.message + ")";
        }
      }
    }
    return commit();
  }
  std::string failures;
  do {
    result.remesh = localRemesh(mesh, geometry, target, withLoop(loop));
    ++result.loopPlacements;
    result.loopTargets = loop.targets;
    result.loopSingularities = loop.singularVertices;
    result.loopSingularIndex4 = loop.singularIndex4;
    result.loopMessage = loop.message;
    result.loopPlacement = toString(loop.placement);
    if (result.remesh.success) return commit();
    failures += std::string(failures.empty() ? "" : "; ") + result.loopPlacement + ": " + result.remesh.message;
  } while (placements->next(loop));
  if (result.loopPlacements > 1) result.remesh.message = "every placement of the loop's cones rolled back (" + failures + ")";
  return result;
}

}  // namespace quadcage
