#include "GridVertices.h"

#include <algorithm>
#include <cmath>

namespace quadcage::extract {

namespace {

bool sameDirection(const FixedPoint& a, const FixedPoint& b) { return crossSign(a, b) == 0 && dot(a, b) > 0; }

Fixed floorDiv(Fixed a, Fixed b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
Fixed ceilDiv(Fixed a, Fixed b) { return -floorDiv(-a, b); }

std::array<double, 3> lerp(const std::array<double, 3>& a, const std::array<double, 3>& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

// The four unit steps of the grid in the order +u, +v, -u, -v (counter-clockwise).
std::array<FixedPoint, 4> unitSteps(Fixed unit) { return {{{unit, 0}, {0, unit}, {-unit, 0}, {0, -unit}}}; }

}  // namespace

void addLocalEdges(GridVertex& gv, Fixed unit) {
  gv.edges.clear();
  const auto steps = unitSteps(unit);
  for (int s = 0; s < static_cast<int>(gv.sectors.size()); ++s) {
    const Sector& sector = gv.sectors[s];
    std::vector<FixedPoint> inside;
    for (const auto& d : steps)
      if (sector.contains(d)) inside.push_back(d);
    if (sector.full && sector.sign < 0) std::swap(inside[1], inside[3]);  // clockwise in the chart
    if (!sector.full)
      std::sort(inside.begin(), inside.end(), [&](const FixedPoint& a, const FixedPoint& b) {
        if (a == b) return false;
        if (sameDirection(a, sector.s0)) return true;
        if (sameDirection(b, sector.s0)) return false;
        return sector.sign * crossSign(a, b) > 0;
      });
    for (const auto& d : inside) gv.edges.push_back({s, d});
  }
}

namespace {

// Sector of triangle `face` at its corner `h % 3` (h outgoing from the corner).
Sector cornerSector(const ExtractionMesh& mesh, int h, const Transition& fromOwner, bool closedEnd) {
  Sector s;
  s.face = faceOf(h);
  s.sign = mesh.orientation[s.face];
  s.fromOwner = fromOwner;
  s.apex = mesh.corner[h];
  s.s0 = mesh.corner[nextOf(h)] - s.apex;
  s.s1 = mesh.corner[prevOf(h)] - s.apex;
  s.closedEnd = closedEnd;
  s.rotationToNext = mesh.across[prevOf(h)].rotation;
  return s;
}

}  // namespace

bool Sector::contains(const FixedPoint& d) const {
  if (full) return true;
  if (sign == 0) return false;  // a zero-area triangle's wedge (ZeroAreaGluing.h)
  // Only wedges with an angle in (0, pi], measured in the sector's orientation, hold
  // directions (a wedge of an inverted triangle runs clockwise in the chart).
  const int turn = sign * crossSign(s0, s1);
  if (turn < 0 || (turn == 0 && dot(s0, s1) >= 0)) return false;
  if (sameDirection(d, s0)) return true;
  if (sameDirection(d, s1)) return closedEnd;
  return sign * crossSign(s0, d) > 0 && sign * crossSign(d, s1) > 0;
}

int findLocalEdge(const GridVertex& vertex, int face, const FixedPoint& direction) {
  const int n = static_cast<int>(vertex.sectors.size());
  for (int s = 0; s < n; ++s) {
    const Sector& sector = vertex.sectors[s];
    if (sector.face != face) continue;
    FixedPoint d = direction;
    int target = s;
    if (!sector.full && !sector.contains(d)) {
      // On the closing edge of this wedge: the step belongs to the next one, past the
      // wedges of zero-area triangles (a corner at the end of their segment: no angle).
      if (!sameDirection(d, sector.s1) || (vertex.open && s + 1 == n)) continue;
      target = (s + 1) % n;
      d = rotate(d, sector.rotationToNext);
      for (int skipped = 0; vertex.sectors[target].sign == 0 && skipped < n; ++skipped) {
        if (vertex.open && target + 1 == n) break;
        d = rotate(d, vertex.sectors[target].rotationToNext);
        target = (target + 1) % n;
      }
    }
    for (int i = 0; i < static_cast<int>(vertex.edges.size()); ++i)
      if (vertex.edges[i].sector == target && vertex.edges[i].direction == d) return i;
  }
  return -1;
}

GridVertexSet findGridVertices(const ExtractionMesh& mesh, const ExtractionInput& input,
                               const ExtractionOptions& options, ExtractionStats& stats,
                               std::vector<int>& defectTriangles) {
  GridVertexSet set;
  const Fixed unit = mesh.unit;
  set.inFace.assign(mesh.faceCount, {});
  set.onEdge.assign(3 * mesh.faceCount, {});
  set.atVertex.assign(mesh.vertexCount, -1);
  auto position = [&](int v) { return input.positions[v]; };

  // Strictly inside triangles of either orientation (inverted ones: the fold-overs).
  for (int f = 0; f < mesh.faceCount; ++f) {
    const int sign = mesh.orientation[f];
    if (sign == 0) continue;
    const FixedPoint c[3] = {mesh.corner[3 * f], mesh.corner[3 * f + 1], mesh.corner[3 * f + 2]};
    Fixed lo[2], hi[2];
    for (int a = 0; a < 2; ++a) {
      Fixed mn = a ? std::min({c[0].v, c[1].v, c[2].v}) : std::min({c[0].u, c[1].u, c[2].u});
      Fixed mx = a ? std::max({c[0].v, c[1].v, c[2].v}) : std::max({c[0].u, c[1].u, c[2].u});
      lo[a] = ceilDiv(mn, unit);
      hi[a] = floorDiv(mx, unit);
    }
    if (static_cast<double>(hi[0] - lo[0] + 1) * static_cast<double>(hi[1] - lo[1] + 1) >
        static_cast<double>(options.maxGridPointsPerTriangle)) {
      defectTriangles.push_back(f);
      continue;
    }
    const double area = static_cast<double>(static_cast<__int128>((c[1] - c[0]).u) * (c[2] - c[0]).v -
                                            static_cast<__int128>((c[1] - c[0]).v) * (c[2] - c[0]).u);
    for (Fixed i = lo[0]; i <= hi[0]; ++i)
      for (Fixed j = lo[1]; j <= hi[1]; ++j) {
        FixedPoint p{i * unit, j * unit};
        if (sign * orient(c[0], c[1], p) <= 0 || sign * orient(c[1], c[2], p) <= 0 ||
            sign * orient(c[2], c[0], p) <= 0)
          continue;
        GridVertex gv;
        gv.kind = GridVertexKind::Face;
        gv.element = f;
        gv.uv = p;
        // Barycentric coordinates from the exact sub-areas.
        auto subArea = [&](const FixedPoint& a, const FixedPoint& b) {
          return static_cast<double>(static_cast<__int128>((a - p).u) * (b - p).v -
                                     static_cast<__int128>((a - p).v) * (b - p).u);
        };
        double w0 = subArea(c[1], c[2]) / area, w1 = subArea(c[2], c[0]) / area, w2 = 1 - w0 - w1;
        for (int x = 0; x < 3; ++x)
          gv.position[x] = w0 * position(mesh.from[3 * f])[x] + w1 * position(mesh.from[3 * f + 1])[x] +
                           w2 * position(mesh.from[3 * f + 2])[x];
        Sector s;
        s.face = f;
        s.sign = sign;
        s.apex = p;
        s.full = true;
        gv.sectors.push_back(s);
        addLocalEdges(gv, unit);
        set.inFace[f].push_back(static_cast<int>(set.vertices.size()));
        set.vertices.push_back(std::move(gv));
        ++stats.gridVerticesInFaces;
      }
  }

  // Strictly inside edges, in the chart of the owning halfedge's face.
  for (int h = 0; h < 3 * mesh.faceCount; ++h) {
    if (mesh.edgeOwner(h) != h) continue;
    const FixedPoint a = mesh.corner[h], b = mesh.corner[nextOf(h)];
    if (a == b) continue;
    const FixedPoint d = b - a;
    const bool alongU = std::llabs(d.u) >= std::llabs(d.v);
    const Fixed a0 = alongU ? a.u : a.v, b0 = alongU ? b.u : b.v;
    Fixed first = floorDiv(std::min(a0, b0), unit) + 1, last = ceilDiv(std::max(a0, b0), unit) - 1;
    if (static_cast<double>(last - first) > static_cast<double>(options.maxGridPointsPerTriangle)) {
      defectTriangles.push_back(faceOf(h));
      continue;
    }
    for (Fixed i = first; i <= last; ++i) {
      const double t = (static_cast<double>(i * unit) - static_cast<double>(a0)) / static_cast<double>(b0 - a0);
      const double other = (alongU ? a.v + t * d.v : a.u + t * d.u) / static_cast<double>(unit);
      const Fixed j = static_cast<Fixed>(std::llround(other));
      FixedPoint p = alongU ? FixedPoint{i * unit, j * unit} : FixedPoint{j * unit, i * unit};
      if (orient(a, b, p) != 0) continue;
      GridVertex gv;
      gv.kind = GridVertexKind::Edge;
      gv.element = h;
      gv.uv = p;
      const double exactT = static_cast<double>(alongU ? p.u - a.u : p.v - a.v) / static_cast<double>(alongU ? d.u : d.v);
      gv.position = lerp(position(mesh.from[h]), position(mesh.to(h)), exactT);
      // Wedge in the owner face: from the edge's end (b) counter-clockwise to its start (a).
      Sector s;
      s.face = faceOf(h);
      s.sign = mesh.orientation[s.face];
      s.apex = p;
      s.s0 = b - p;
      s.s1 = a - p;
      const int o = mesh.opposite[h];
      s.closedEnd = o < 0;
      s.rotationToNext = mesh.across[h].rotation;
      gv.sectors.push_back(s);
      if (o >= 0) {
        Sector t2;
        t2.face = faceOf(o);
        t2.sign = mesh.orientation[t2.face];
        t2.fromOwner = mesh.across[h];
        t2.apex = t2.fromOwner.apply(p);
        t2.s0 = mesh.corner[nextOf(o)] - t2.apex;  // towards a
        t2.s1 = mesh.corner[o] - t2.apex;          // towards b
        t2.rotationToNext = mesh.across[o].rotation;
        gv.sectors.push_back(t2);
      } else {
        gv.open = true;
      }
      addLocalEdges(gv, unit);
      set.onEdge[h].push_back(static_cast<int>(set.vertices.size()));
      set.vertices.push_back(std::move(gv));
      ++stats.gridVerticesOnEdges;
    }
  }

  // Mesh vertices at integer points.
  for (int v = 0; v < mesh.vertexCount; ++v) {
    const auto& fan = mesh.fan[v];
    if (fan.empty()) continue;
    const FixedPoint uv = mesh.vertexUv(v);
    if (uv.u % unit != 0 || uv.v % unit != 0) continue;
    GridVertex gv;
    gv.kind = GridVertexKind::Vertex;
    gv.element = v;
    gv.uv = uv;
    gv.position = position(v);
    gv.open = mesh.fanOpen[v];
    for (size_t k = 0; k < fan.size(); ++k)
      gv.sectors.push_back(cornerSector(mesh, fan[k], mesh.fanTransition[v][k], gv.open && k + 1 == fan.size()));
    addLocalEdges(gv, unit);
    set.atVertex[v] = static_cast<int>(set.vertices.size());
    set.vertices.push_back(std::move(gv));
    ++stats.gridVerticesOnVertices;
  }
  for (const auto& gv : set.vertices) stats.localEdges += static_cast<int>(gv.edges.size());
  return set;
}

}  // namespace quadcage::extract
