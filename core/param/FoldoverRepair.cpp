#include "param/FoldoverRepair.h"

#include <array>
#include <chrono>
#include <cmath>

namespace quadcage {

namespace {

Uv rotate(const Uv& p, int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return p;
    case 1: return {-p[1], p[0]};
    case 2: return {-p[0], -p[1]};
    default: return {p[1], -p[0]};
  }
}

// x -> R^rotation x + translation (integer translation).
struct GridMap {
  int rotation = 0;
  Uv translation{0, 0};
  Uv apply(const Uv& p) const {
    Uv r = rotate(p, rotation);
    return {r[0] + translation[0], r[1] + translation[1]};
  }
  GridMap after(const GridMap& first) const {
    Uv t = apply(first.translation);
    return {(rotation + first.rotation) & 3, t};
  }
  GridMap inverse() const {
    Uv t = rotate(translation, -rotation);
    return {(4 - (rotation & 3)) & 3, {-t[0], -t[1]}};
  }
};

// The counter-clockwise fan of v with the map from the reference chart (fan[0]'s face)
// into each face's chart. Corner of v in face k: cornerUv[prev(fan[k])].
struct VertexFan {
  std::vector<OpenMesh::SmartHalfedgeHandle> out;  // v -> a, face (v, a, b)
  std::vector<GridMap> fromReference;
  bool open = false;
  bool usable = true;  // false: a degenerate edge leaves a transition undetermined
};

// Transition across the edge (v, w): chart of face(h) -> chart of face(opp(h)), from
// the corners of both endpoints.
bool edgeMap(const IntegerGridMap& map, OpenMesh::SmartHalfedgeHandle h, GridMap& m) {
  auto o = h.opp();
  const Uv& l0 = map.cornerUv[h.prev().idx()];
  const Uv& l1 = map.cornerUv[h.idx()];
  const Uv& r0 = map.cornerUv[o.idx()];
  const Uv& r1 = map.cornerUv[o.prev().idx()];
  double lx = l1[0] - l0[0], ly = l1[1] - l0[1], rx = r1[0] - r0[0], ry = r1[1] - r0[1];
  if (!(lx * lx + ly * ly > 0) || !(rx * rx + ry * ry > 0)) return false;
  m.rotation = ((static_cast<int>(std::lround(std::atan2(lx * ry - ly * rx, lx * rx + ly * ry) / M_PI_2)) % 4) + 4) % 4;
  Uv rl0 = rotate(l0, m.rotation);
  m.translation = {std::round(r0[0] - rl0[0]), std::round(r0[1] - rl0[1])};
  return true;
}

VertexFan makeFan(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v) {
  VertexFan fan;
  OpenMesh::SmartHalfedgeHandle start;
  for (auto h : v.outgoing_halfedges()) {
    if (h.is_boundary()) continue;
    if (!start.is_valid()) start = h;
    if (h.opp().is_boundary()) {
      start = h;
      fan.open = true;
    }
  }
  if (!start.is_valid()) {
    fan.usable = false;
    return fan;
  }
  fan.fromReference.push_back({});
  auto h = start;
  while (true) {
    fan.out.push_back(h);
    auto back = h.prev();  // b -> v
    if (back.opp().is_boundary()) break;
    auto next = back.opp();
    if (next == start) break;
    GridMap step;
    if (!edgeMap(map, back, step)) fan.usable = false;
    fan.fromReference.push_back(step.after(fan.fromReference.back()));
    h = next;
    (void)mesh;
  }
  return fan;
}

double signedArea(const IntegerGridMap& map, OpenMesh::SmartFaceHandle f) {
  auto h = f.halfedge();
  const Uv& a = map.cornerUv[h.prev().idx()];
  const Uv& b = map.cornerUv[h.idx()];
  const Uv& c = map.cornerUv[h.next().idx()];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

bool hasArea(const TriMesh& mesh, OpenMesh::SmartFaceHandle f) {
  auto h = f.halfedge();
  Vec3 a = mesh.point(h.from()), b = mesh.point(h.to()), c = mesh.point(h.next().to());
  return ((b - a) % (c - a)).sqrnorm() > 0;
}

bool isInteger(double x) { return x == std::round(x); }

// A vertex the repair may move, with what it must keep.
struct Free {
  OpenMesh::SmartVertexHandle v;
  VertexFan fan;
  std::array<bool, 2> keep{false, false};  // coordinates (reference chart) that must not change
};

// Whether v may move: boundary and aligned (feature) edges at v keep their iso-line
// (the shared integer coordinate, in v's reference chart, stays); an aligned edge on
// no iso-line, two families meeting at v, or an interior grid point pin it.
bool makeFree(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v,
              const FoldoverRepairOptions& options, Free& fv) {
  fv = Free{v, makeFan(mesh, map, v), {false, false}};
  if (!fv.fan.usable || fv.fan.out.empty()) return false;
  std::array<bool, 2> keep{false, false};
  for (size_t k = 0; k < fv.fan.out.size(); ++k) {
    const int rotation = fv.fan.fromReference[k].rotation;
    const Uv& self = map.cornerUv[fv.fan.out[k].prev().idx()];
    for (auto edgeHalf : {fv.fan.out[k], fv.fan.out[k].prev()}) {
      auto e = edgeHalf.edge();
      const bool aligned = e.is_boundary() || (!options.alignedEdges.empty() && options.alignedEdges[e.idx()]);
      if (!aligned) continue;
      const Uv& other = edgeHalf == fv.fan.out[k] ? map.cornerUv[fv.fan.out[k].idx()]
                                                  : map.cornerUv[fv.fan.out[k].next().idx()];
      bool onIsoLine = false;
      for (int c = 0; c < 2; ++c)
        if (self[c] == other[c] && isInteger(self[c])) {
          keep[rotation % 2 == 0 ? c : 1 - c] = true;
          onIsoLine = true;
        }
      if (!onIsoLine) return false;
    }
  }
  const Uv& self = map.cornerUv[fv.fan.out[0].prev().idx()];
  if (keep[0] && keep[1]) return false;
  if (!keep[0] && !keep[1] && isInteger(self[0]) && isInteger(self[1])) return false;
  fv.keep = keep;
  return true;
}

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

void placeVertex(IntegerGridMap& map, const VertexFan& fan, const Uv& p) {
  for (size_t k = 0; k < fan.out.size(); ++k) map.cornerUv[fan.out[k].prev().idx()] = fan.fromReference[k].apply(p);
}

}  // namespace

FoldoverRepairResult repairFoldovers(const TriMesh& mesh, IntegerGridMap& map, const std::vector<int>& fixedVertices,
                                     const FoldoverRepairOptions& options) {
  auto t0 = std::chrono::steady_clock::now();
  FoldoverRepairResult result;
  auto flippedFaces = [&]() {
    std::vector<int> faces;
    for (auto f : mesh.faces())
      if (hasArea(mesh, f) && !(signedArea(map, f) > 0)) faces.push_back(f.idx());
    return faces;
  };
  std::vector<int> flipped = flippedFaces();
  result.flippedBefore = result.flippedAfter = static_cast<int>(flipped.size());
  if (flipped.empty()) return result;

  std::vector<char> pinned(mesh.n_vertices(), 0);
  for (int v : fixedVertices)
    if (v >= 0 && v < static_cast<int>(mesh.n_vertices())) pinned[v] = 1;
  std::vector<char> moved(mesh.n_vertices(), 0);
  // Smoothing can also fold a region whose rim is far from convex: keep the best map.
  std::vector<Uv> best = map.cornerUv;
  size_t bestFlipped = flipped.size();

  for (int round = 0; round < options.growthRounds && !flipped.empty(); ++round) {
    ++result.rounds;
    // Region: the flipped faces grown by round + 2 rings of faces.
    std::vector<char> inRegion(mesh.n_faces(), 0);
    std::vector<int> front = flipped;
    for (int f : front) inRegion[f] = 1;
    for (int ring = 0; ring < round + 2; ++ring) {
      std::vector<int> next;
      for (int fi : front)
        for (auto v : OpenMesh::make_smart(mesh.face_handle(fi), mesh).vertices())
          for (auto g : v.faces())
            if (!inRegion[g.idx()]) {
              inRegion[g.idx()] = 1;
              next.push_back(g.idx());
            }
      front.swap(next);
    }
    std::vector<Free> free;
    for (auto v : mesh.vertices()) {
      if (pinned[v.idx()]) continue;
      bool inside = true;
      for (auto f : v.faces()) inside = inside && inRegion[f.idx()];
      if (!inside) continue;
      Free fv;
      if (makeFree(mesh, map, v, options, fv)) free.push_back(std::move(fv));
    }
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      for (Free& fv : free) {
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
      best = map.cornerUv;
    }
  }
  if (flipped.size() > bestFlipped) map.cornerUv = best;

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
    for (auto v : mesh.vertices()) {
      if (!candidate[v.idx()] || pinned[v.idx()]) continue;
      Free fv;
      if (!makeFree(mesh, map, v, options, fv)) continue;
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
