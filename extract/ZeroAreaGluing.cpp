#include "ZeroAreaGluing.h"

#include <optional>
#include <utility>

namespace quadcage::extract {

namespace {

// b strictly between a and c on the line through them (the caller knows they are collinear).
bool strictlyInside(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
  const __int128 along = dot(b - a, c - a);
  return along > 0 && along < dot(c - a, c - a);
}

// The point of an edge grid vertex (listed under the owner of halfedge h) in h's face chart.
FixedPoint inFaceOf(const ExtractionMesh& mesh, int h, const GridVertex& gv) {
  const int owner = mesh.edgeOwner(h);
  return owner == h ? gv.uv : mesh.across[owner].apply(gv.uv);
}

// The cyclic order of a vertex's wedges starting at sector `first`; an open vertex's gap
// is an empty item.
std::vector<std::optional<Sector>> cyclicFrom(const GridVertex& gv, int first) {
  std::vector<std::optional<Sector>> items(gv.sectors.begin(), gv.sectors.end());
  if (gv.open) items.push_back(std::nullopt);
  std::vector<std::optional<Sector>> rotated;
  for (size_t k = 0; k < items.size(); ++k) rotated.push_back(items[(first + k) % items.size()]);
  return rotated;
}

int sectorIn(const GridVertex& gv, int face) {
  for (int s = 0; s < static_cast<int>(gv.sectors.size()); ++s)
    if (gv.sectors[s].face == face) return s;
  return -1;
}

// Replaces survivor's wedge in T by copy's wedges other than its wedge in T (see header).
bool splice(GridVertex& survivor, GridVertex& copy, int T, Fixed unit) {
  const int ia = sectorIn(survivor, T), ib = sectorIn(copy, T);
  if (ia < 0 || ib < 0) return false;
  auto a = cyclicFrom(survivor, ia), b = cyclicFrom(copy, ib);
  const Sector Ta = *a[0], Tb = *b[0];
  // Both wedges in T have their apex at the same point of T's chart: the copy's charts
  // are reached from the survivor's owner chart through T's.
  const Transition copyFromSurvivor = Tb.fromOwner.inverse().after(Ta.fromOwner);
  for (size_t k = 1; k < b.size(); ++k)
    if (b[k]) b[k]->fromOwner = b[k]->fromOwner.after(copyFromSurvivor);
  // The wedge before T now turns into the one after the other copy's T (T's two wedges
  // share its chart).
  if (a.back()) a.back()->rotationToNext = (a.back()->rotationToNext + Tb.rotationToNext) & 3;
  if (b.back()) b.back()->rotationToNext = (b.back()->rotationToNext + Ta.rotationToNext) & 3;
  std::vector<std::optional<Sector>> joined(b.begin() + 1, b.end()), merged;
  joined.insert(joined.end(), a.begin() + 1, a.end());
  // Two gaps side by side are one (both copies on the boundary there: an ear).
  for (size_t k = 0; k < joined.size(); ++k)
    if (joined[k] || joined[(k + 1) % joined.size()]) merged.push_back(joined[k]);
  if (merged.empty()) return false;
  int gaps = 0, gapAt = -1;
  for (int k = 0; k < static_cast<int>(merged.size()); ++k)
    if (!merged[k]) {
      ++gaps;
      gapAt = k;
    }
  if (gaps > 1) return false;
  std::vector<Sector> sectors;
  for (size_t k = 0; k < merged.size(); ++k) {
    const auto& item = merged[(gapAt + 1 + k) % merged.size()];
    if (!item) continue;
    sectors.push_back(*item);
    sectors.back().closedEnd = false;
  }
  if (sectors.empty()) return false;
  if (gaps == 1) sectors.back().closedEnd = true;
  survivor.sectors = std::move(sectors);
  survivor.open = gaps == 1;
  addLocalEdges(survivor, unit);
  copy.sectors.clear();
  copy.edges.clear();
  return true;
}

}  // namespace

ZeroAreaGluingStats glueAcrossZeroAreaTriangles(const ExtractionMesh& mesh, GridVertexSet& grid) {
  ZeroAreaGluingStats stats;
  for (int T = 0; T < mesh.faceCount; ++T) {
    if (mesh.orientation[T] != 0) continue;
    const FixedPoint c[3] = {mesh.corner[3 * T], mesh.corner[3 * T + 1], mesh.corner[3 * T + 2]};
    // Pairs of copies: a point inside edge k is also inside another edge j, or it is the
    // corner opposite k.
    std::vector<std::pair<int, int>> pairs;
    for (int k = 0; k < 3; ++k) {
      const int hk = 3 * T + k;
      for (int id : grid.onEdge[mesh.edgeOwner(hk)]) {
        const FixedPoint p = inFaceOf(mesh, hk, grid.vertices[id]);
        const int opposite = (k + 2) % 3;
        if (p == c[opposite] && grid.atVertex[mesh.from[3 * T + opposite]] >= 0)
          pairs.push_back({grid.atVertex[mesh.from[3 * T + opposite]], id});
        for (int j = 0; j < 3; ++j) {
          if (j == k || !strictlyInside(c[j], p, c[(j + 1) % 3])) continue;
          const int hj = 3 * T + j;
          for (int other : grid.onEdge[mesh.edgeOwner(hj)])
            if (inFaceOf(mesh, hj, grid.vertices[other]) == p) pairs.push_back({id, other});
        }
      }
    }
    for (auto [x, y] : pairs) {
      int a = resolveAlias(grid, x), b = resolveAlias(grid, y);
      if (a == b) continue;
      if (grid.vertices[b].kind == GridVertexKind::Vertex && grid.vertices[a].kind != GridVertexKind::Vertex)
        std::swap(a, b);
      if (!splice(grid.vertices[a], grid.vertices[b], T, mesh.unit)) {
        ++stats.skippedPairs;
        continue;
      }
      grid.vertices[b].alias = a;
      ++stats.gluedPairs;
    }
  }
  return stats;
}

}  // namespace quadcage::extract
