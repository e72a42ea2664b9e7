#include "param/VertexFan.h"

#include <cmath>

namespace quadcage {

namespace {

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
  Uv rl0 = rotateUv(l0, m.rotation);
  m.translation = {std::round(r0[0] - rl0[0]), std::round(r0[1] - rl0[1])};
  return true;
}

bool isInteger(double x) { return x == std::round(x); }

}  // namespace

Uv rotateUv(const Uv& p, int quarterTurns) {
  switch (((quarterTurns % 4) + 4) % 4) {
    case 0: return p;
    case 1: return {-p[1], p[0]};
    case 2: return {-p[0], -p[1]};
    default: return {p[1], -p[0]};
  }
}

VertexFan makeVertexFan(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v) {
  (void)mesh;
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
  // The faces counter-clockwise from start; step k crosses the edge out[k].prev().
  std::vector<OpenMesh::SmartHalfedgeHandle> out;
  for (auto h = start;;) {
    out.push_back(h);
    auto back = h.prev();  // b -> v
    if (back.opp().is_boundary()) break;
    h = back.opp();
    if (h == start) break;
  }
  std::vector<GridMap> steps(out.size());
  std::vector<int> undetermined;
  for (size_t k = 0; k < out.size(); ++k)
    if ((fan.open && k + 1 == out.size()) || !edgeMap(map, out[k].prev(), steps[k])) undetermined.push_back(int(k));
  if (fan.open) undetermined.pop_back();  // the open fan's last face has no step
  // A closed fan never crosses the step from its last face back to the first: start
  // after a degenerate edge (zero length in uv) and its transition is not needed; the
  // vertex's holonomy (identity unless it is a singularity, which callers pin) closes it.
  size_t first = 0;
  if (!fan.open && undetermined.size() == 1) {
    first = size_t(undetermined[0] + 1) % out.size();
    undetermined.clear();
  }
  if (!undetermined.empty()) fan.usable = false;
  fan.fromReference.push_back({});
  for (size_t n = 0; n < out.size(); ++n) {
    const size_t k = (first + n) % out.size();
    fan.out.push_back(out[k]);
    if (n + 1 < out.size()) fan.fromReference.push_back(steps[k].after(fan.fromReference.back()));
  }
  return fan;
}

bool makeMovableVertex(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v,
                       const std::vector<char>& alignedEdges, MovableVertex& out, bool pinGridPoints) {
  out = MovableVertex{v, makeVertexFan(mesh, map, v), {false, false}};
  if (!out.fan.usable || out.fan.out.empty()) return false;
  std::array<bool, 2> keep{false, false};
  for (size_t k = 0; k < out.fan.out.size(); ++k) {
    const int rotation = out.fan.fromReference[k].rotation;
    const Uv& self = map.cornerUv[out.fan.out[k].prev().idx()];
    for (auto edgeHalf : {out.fan.out[k], out.fan.out[k].prev()}) {
      auto e = edgeHalf.edge();
      const bool aligned = e.is_boundary() || (!alignedEdges.empty() && alignedEdges[e.idx()]);
      if (!aligned) continue;
      const Uv& other = edgeHalf == out.fan.out[k] ? map.cornerUv[out.fan.out[k].idx()]
                                                   : map.cornerUv[out.fan.out[k].next().idx()];
      bool onIsoLine = false;
      for (int c = 0; c < 2; ++c)
        if (self[c] == other[c] && isInteger(self[c])) {
          keep[rotation % 2 == 0 ? c : 1 - c] = true;
          onIsoLine = true;
        }
      if (!onIsoLine) return false;
    }
  }
  const Uv& self = map.cornerUv[out.fan.out[0].prev().idx()];
  if (keep[0] && keep[1]) return false;
  if (pinGridPoints && !keep[0] && !keep[1] && isInteger(self[0]) && isInteger(self[1])) return false;
  out.keep = keep;
  return true;
}

Uv referencePoint(const IntegerGridMap& map, const VertexFan& fan) { return map.cornerUv[fan.out[0].prev().idx()]; }

void placeVertex(IntegerGridMap& map, const VertexFan& fan, const Uv& p) {
  for (size_t k = 0; k < fan.out.size(); ++k) map.cornerUv[fan.out[k].prev().idx()] = fan.fromReference[k].apply(p);
}

double cornerAngleSum(const IntegerGridMap& map, OpenMesh::SmartVertexHandle v) {
  double total = 0;
  for (auto h : v.outgoing_halfedges()) {
    if (h.is_boundary()) continue;
    const Uv& a = map.cornerUv[h.prev().idx()];
    const Uv& b = map.cornerUv[h.idx()];
    const Uv& c = map.cornerUv[h.next().idx()];
    const double x1 = b[0] - a[0], y1 = b[1] - a[1], x2 = c[0] - a[0], y2 = c[1] - a[1];
    total += std::atan2(x1 * y2 - y1 * x2, x1 * x2 + y1 * y2);
  }
  return total;
}

double cornerSignedArea(const IntegerGridMap& map, OpenMesh::SmartFaceHandle f) {
  auto h = f.halfedge();
  const Uv& a = map.cornerUv[h.prev().idx()];
  const Uv& b = map.cornerUv[h.idx()];
  const Uv& c = map.cornerUv[h.next().idx()];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

bool faceHasArea(const TriMesh& mesh, OpenMesh::SmartFaceHandle f) {
  auto h = f.halfedge();
  Vec3 a = mesh.point(h.from()), b = mesh.point(h.to()), c = mesh.point(h.next().to());
  return ((b - a) % (c - a)).sqrnorm() > 0;
}

}  // namespace quadcage
