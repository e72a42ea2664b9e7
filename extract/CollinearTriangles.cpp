#include "CollinearTriangles.h"

#include <algorithm>
#include <set>

namespace quadcage::extract {

namespace {

// Position of b on the line a -> c, scaled: > 0 and < |c - a|^2 strictly between them.
bool strictlyBetween(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
  const __int128 along = dot(b - a, c - a);
  return along > 0 && along < dot(c - a, c - a);
}

}  // namespace

CollinearTriangleRemoval removeCollinearTriangles(const ExtractionInput& input, const ExtractionMesh& mesh) {
  CollinearTriangleRemoval result;
  const int faces = mesh.faceCount;
  std::vector<std::array<int, 3>> triangles = input.triangles;
  std::vector<std::array<FixedPoint, 3>> corners(faces);
  for (int f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k) corners[f][k] = mesh.corner[3 * f + k];
  std::vector<char> alive(faces, 1), touched(faces, 0);
  std::vector<char> onBoundary(mesh.vertexCount, 0);
  for (int v = 0; v < mesh.vertexCount; ++v) onBoundary[v] = mesh.fanOpen[v];
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }

  for (int f = 0; f < faces; ++f) {
    if (mesh.orientation[f] != 0 || touched[f]) continue;
    const auto& c = corners[f];
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) continue;  // a degenerate edge (DegenerateEdges.h)
    // The middle corner m lies on the long edge from corner m+1 to corner m+2.
    int m = 0;
    while (m < 3 && !strictlyBetween(c[(m + 1) % 3], c[m], c[(m + 2) % 3])) ++m;
    if (m == 3) continue;
    const int longEdge = 3 * f + (m + 1) % 3;  // from corner m+1 to corner m+2
    const int q = triangles[f][m], r = triangles[f][(m + 1) % 3], p = triangles[f][(m + 2) % 3];
    const int across = mesh.opposite[longEdge];
    if (across < 0) {
      // Dropping f opens q's fan; a boundary q would be pinched.
      if (onBoundary[q]) continue;
      alive[f] = 0;
      touched[f] = 1;
      onBoundary[q] = 1;
      ++result.droppedTriangles;
      continue;
    }
    const int g = faceOf(across);
    if (touched[g] || mesh.orientation[g] <= 0) continue;
    // g = (r, p, s) as it runs from `across` (r -> p... seen from g: from(across) = p).
    const int s = triangles[g][(across % 3 + 2) % 3];
    if (edges.count({std::min(q, s), std::max(q, s)})) continue;  // would be a non-manifold edge
    // s in f's chart: across's automorphism maps f -> g, its inverse g -> f.
    const FixedPoint sInF = mesh.across[across].apply(mesh.corner[prevOf(across)]);
    const FixedPoint qInF = c[m], rInF = c[(m + 1) % 3], pInF = c[(m + 2) % 3];
    if (orient(pInF, qInF, sInF) <= 0 || orient(qInF, rInF, sInF) <= 0) continue;
    triangles[f] = {p, q, s};
    corners[f] = {pInF, qInF, sInF};
    triangles[g] = {q, r, s};
    corners[g] = {qInF, rInF, sInF};
    edges.erase({std::min(p, r), std::max(p, r)});
    edges.insert({std::min(q, s), std::max(q, s)});
    touched[f] = touched[g] = 1;
    ++result.flippedEdges;
  }

  const double unit = static_cast<double>(mesh.unit);
  result.input.positions = input.positions;
  for (int f = 0; f < faces; ++f) {
    if (touched[f]) result.changedTriangles.push_back(f);
    if (!alive[f]) continue;
    result.input.triangles.push_back(triangles[f]);
    std::array<std::array<double, 2>, 3> uv;
    for (int k = 0; k < 3; ++k)
      uv[k] = {static_cast<double>(corners[f][k].u) / unit, static_cast<double>(corners[f][k].v) / unit};
    result.input.cornerUv.push_back(uv);
    result.originalTriangle.push_back(f);
  }
  return result;
}

}  // namespace quadcage::extract
