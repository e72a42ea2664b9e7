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
    // Free vertices: every face in the region, not pinned; boundary vertices slide along
    // their iso-line (the coordinate shared by their boundary edge stays).
    struct Free {
      OpenMesh::SmartVertexHandle v;
      VertexFan fan;
      std::array<bool, 2> keep{false, false};  // coordinates (reference chart) that must not change
    };
    std::vector<Free> free;
    for (auto v : mesh.vertices()) {
      if (pinned[v.idx()]) continue;
      bool inside = true;
      for (auto f : v.faces()) inside = inside && inRegion[f.idx()];
      if (!inside) continue;
      Free fv{v, makeFan(mesh, map, v), {false, false}};
      if (!fv.fan.usable || fv.fan.out.empty()) continue;
      // Boundary and aligned (feature) edges at v keep their iso-line: the shared integer
      // coordinate, expressed in v's reference chart, stays. An aligned edge that is on
      // no iso-line, or two families meeting at v, pin it.
      bool pin = false;
      std::array<bool, 2> keep{false, false};
      for (size_t k = 0; k < fv.fan.out.size() && !pin; ++k) {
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
          if (!onIsoLine) pin = true;
        }
      }
      const Uv& self = map.cornerUv[fv.fan.out[0].prev().idx()];
      if (pin || (keep[0] && keep[1])) continue;
      // An interior grid point stays where the solver put it.
      if (!keep[0] && !keep[1] && isInteger(self[0]) && isInteger(self[1])) continue;
      fv.keep = keep;
      free.push_back(std::move(fv));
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
        for (size_t k = 0; k < fan.out.size(); ++k) map.cornerUv[fan.out[k].prev().idx()] = fan.fromReference[k].apply(p);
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
  result.flippedAfter = static_cast<int>(bestFlipped);
  for (char m : moved) result.movedVertices += m;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace quadcage
