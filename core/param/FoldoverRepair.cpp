#include "param/FoldoverRepair.h"

#include <array>
#include <chrono>
#include <cmath>

#include "mesh/FaceRings.h"
#include "param/FoldScope.h"
#include "param/VertexFan.h"

namespace quadcage {

namespace {

// The fan's far edges (a_k, b_k) in v's reference chart: face k is positive iff v lies
// strictly left of a_k -> b_k.
std::vector<std::array<Uv, 2>> linkEdges(const IntegerGridMap& map, const VertexFan& fan) {
  std::vector<std::array<Uv, 2>> link;
  for (size_t k = 0; k < fan.out.size(); ++k) {
    const GridMap toReference = fan.fromReference[k].inverse();
    link.push_back({toReference.apply(map.cornerUv[fan.out[k].idx()]),
                    toReference.apply(map.cornerUv[fan.out[k].next().idx()])});
  }
  return link;
}

// A point of the kernel of v's link (every incident face positive, by a margin of
// 1e-3 of the far edge's length), as near to `target` as the kernel's centroid allows:
// `target` itself when it is inside. Coordinates with keep set stay at `self`'s.
// False when the kernel is empty.
bool kernelPoint(const std::vector<std::array<Uv, 2>>& link, const Uv& self, const std::array<bool, 2>& keep,
                 const Uv& target, Uv& out) {
  auto margin = [](const std::array<Uv, 2>& e, const Uv& p) {  // signed distance left of e minus the margin
    const double dx = e[1][0] - e[0][0], dy = e[1][1] - e[0][1];
    const double length = std::sqrt(dx * dx + dy * dy);
    if (!(length > 0)) return -1.0;
    return (dx * (p[1] - e[0][1]) - dy * (p[0] - e[0][0])) / length - 1e-3 * length;
  };
  auto inside = [&](const Uv& p) {
    for (const auto& e : link)
      if (!(margin(e, p) > 0)) return false;
    return true;
  };
  if (inside(target)) {
    out = target;
    return true;
  }
  // Start from the bounding box of the link and clip by every half-plane
  // (Sutherland-Hodgman); with a kept coordinate the box is a segment on its line.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& e : link)
    for (const Uv& p : e)
      for (int c = 0; c < 2; ++c) {
        lo[c] = std::min(lo[c], p[c]);
        hi[c] = std::max(hi[c], p[c]);
      }
  std::vector<Uv> polygon;
  if (keep[0]) polygon = {{self[0], lo[1]}, {self[0], hi[1]}};
  else if (keep[1]) polygon = {{lo[0], self[1]}, {hi[0], self[1]}};
  else polygon = {{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}};
  const bool segment = polygon.size() == 2;
  for (const auto& e : link) {
    std::vector<Uv> clipped;
    const size_t n = polygon.size();
    for (size_t i = 0; i < (segment ? 1 : n); ++i) {
      const Uv& p = polygon[i];
      const Uv& q = polygon[(i + 1) % n];
      const double dp = margin(e, p), dq = margin(e, q);
      if (dp > 0) clipped.push_back(p);
      if ((dp > 0) != (dq > 0)) {
        const double t = dp / (dp - dq);
        clipped.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
      }
      if (segment && dq > 0) clipped.push_back(q);
    }
    polygon.swap(clipped);
    if (polygon.size() < (segment ? 2u : 3u)) return false;
  }
  Uv centroid{0, 0};
  for (const Uv& p : polygon) {
    centroid[0] += p[0] / polygon.size();
    centroid[1] += p[1] / polygon.size();
  }
  for (int c = 0; c < 2; ++c)
    if (keep[c]) centroid[c] = self[c];
  if (!inside(centroid)) return false;  // a sliver kernel lost to round-off
  out = centroid;
  return true;
}

}  // namespace

FoldoverRepairResult repairFoldovers(const TriMesh& mesh, IntegerGridMap& map, const std::vector<int>& fixedVertices,
                                     const FoldoverRepairOptions& options) {
  auto t0 = std::chrono::steady_clock::now();
  FoldoverRepairResult result;
  const FoldScope scope = makeFoldScope(mesh, map, options.movableVertices);
  auto flippedFaces = [&]() { return foldedFaces(mesh, map, scope); };
  std::vector<int> flipped = flippedFaces();
  result.flippedBefore = result.flippedAfter = static_cast<int>(flipped.size());
  if (flipped.empty()) return result;
  if (options.untangle) {
    MapUntangleOptions untangler = options.untangler;
    untangler.alignedEdges = options.alignedEdges;
    untangler.vertexIndex4 = options.vertexIndex4;
    untangler.movableVertices = options.movableVertices;
    result.untangle = untangleMap(mesh, map, fixedVertices, untangler);
    flipped = flippedFaces();
    result.flippedAfter = static_cast<int>(flipped.size());
    if (flipped.empty()) {
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
  }

  // Outside a scope every vertex is pinned (as if listed in fixedVertices).
  std::vector<char> pinned(mesh.n_vertices(), scope.whole ? 0 : 1);
  for (int v : scope.vertices) pinned[size_t(v)] = 0;
  for (int v : fixedVertices)
    if (v >= 0 && v < static_cast<int>(mesh.n_vertices())) pinned[v] = 1;
  std::vector<char> moved(mesh.n_vertices(), 0);
  const std::vector<int> candidates = scopeVertices(mesh, scope);
  // Smoothing can also fold a region whose rim is far from convex: keep the best map
  // (the corners of the scope's faces, the only ones that move).
  std::vector<int> scopeCorners;
  for (int f : scope.faces)
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges())
      scopeCorners.push_back(h.idx());
  std::vector<Uv> best;
  auto keepBest = [&]() {
    if (scope.whole) {
      best = map.cornerUv;
      return;
    }
    best.resize(scopeCorners.size());
    for (size_t k = 0; k < scopeCorners.size(); ++k) best[k] = map.cornerUv[size_t(scopeCorners[k])];
  };
  auto restoreBest = [&]() {
    if (scope.whole) {
      map.cornerUv = best;
      return;
    }
    for (size_t k = 0; k < scopeCorners.size(); ++k) map.cornerUv[size_t(scopeCorners[k])] = best[k];
  };
  keepBest();
  size_t bestFlipped = flipped.size();

  for (int round = 0; round < options.growthRounds && !flipped.empty(); ++round) {
    ++result.rounds;
    // Region: the flipped faces grown by round + 2 rings of faces.
    const std::vector<char> inRegion = facesWithinVertexRings(mesh, flipped, round + 2);
    std::vector<MovableVertex> free;
    for (int vi : candidates) {
      auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(vi)), mesh);
      if (pinned[v.idx()]) continue;
      bool inside = true;
      for (auto f : v.faces()) inside = inside && inRegion[f.idx()];
      if (!inside) continue;
      MovableVertex fv;
      if (makeMovableVertex(mesh, map, v, options.alignedEdges, fv)) free.push_back(std::move(fv));
    }
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      for (MovableVertex& fv : free) {
        const auto& fan = fv.fan;
        Uv sum{0, 0};
        int count = 0;
        for (size_t k = 0; k < fan.out.size(); ++k) {
          const GridMap toReference = fan.fromReference[k].inverse();
          // Neighbours a (ahead) of each face, plus the last face's b on an open fan.
          Uv a = toReference.apply(map.cornerUv[fan.out[k].idx()]);
          sum[0] += a[0];
          sum[1] += a[1];
          ++count;
          if (fan.open && k + 1 == fan.out.size()) {
            Uv b = toReference.apply(map.cornerUv[fan.out[k].next().idx()]);
            sum[0] += b[0];
            sum[1] += b[1];
            ++count;
          }
        }
        Uv p{sum[0] / count, sum[1] / count};
        const Uv self = map.cornerUv[fan.out[0].prev().idx()];
        for (int c = 0; c < 2; ++c)
          if (fv.keep[c]) p[c] = self[c];
        placeVertex(map, fan, p);
        moved[fv.v.idx()] = 1;
      }
    }
    flipped = flippedFaces();
    if (flipped.size() < bestFlipped) {
      bestFlipped = flipped.size();
      keepBest();
    }
  }
  if (flipped.size() > bestFlipped) restoreBest();

  // Then kernel moves: a vertex of a flipped face (or a neighbour of one, whose move can
  // open that vertex's kernel) goes to a point of its link's kernel, near the average of
  // its neighbours. Only its own faces change and they all end positive, so the flip
  // count never grows. Fixes the slivers next to pinned singularities that Laplacian
  // smoothing leaves (its fixed point need not be fold-free around a cone).
  flipped = flippedFaces();
  for (int sweep = 0; sweep < options.kernelSweeps && !flipped.empty(); ++sweep) {
    std::vector<char> candidate(mesh.n_vertices(), 0);
    for (int fi : flipped)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(fi), mesh).vertices()) {
        candidate[v.idx()] = 1;
        for (auto w : v.vertices()) candidate[w.idx()] = 1;
      }
    for (int vi : candidates) {
      auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(vi)), mesh);
      if (!candidate[v.idx()] || pinned[v.idx()]) continue;
      MovableVertex fv;
      if (!makeMovableVertex(mesh, map, v, options.alignedEdges, fv)) continue;
      const auto link = linkEdges(map, fv.fan);
      Uv target{0, 0};
      double count = 0;
      for (size_t k = 0; k < link.size(); ++k) {
        target = {target[0] + link[k][0][0], target[1] + link[k][0][1]};
        ++count;
        if (fv.fan.open && k + 1 == link.size()) {
          target = {target[0] + link[k][1][0], target[1] + link[k][1][1]};
          ++count;
        }
      }
      target = {target[0] / count, target[1] / count};
      const Uv self = map.cornerUv[fv.fan.out[0].prev().idx()];
      for (int c = 0; c < 2; ++c)
        if (fv.keep[c]) target[c] = self[c];
      Uv p;
      if (!kernelPoint(link, self, fv.keep, target, p)) continue;
      placeVertex(map, fv.fan, p);
      moved[v.idx()] = 1;
    }
    flipped = flippedFaces();
    ++result.kernelSweeps;
  }
  bestFlipped = std::min(bestFlipped, flipped.size());
  result.flippedAfter = static_cast<int>(bestFlipped);
  for (char m : moved) result.movedVertices += m;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace quadcage
