#include "local/FoldAbsorption.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "field/SurfaceGeometry.h"
#include "local/Region.h"

namespace quadcage {

namespace {
// Grid units as face rings: the mean uv edge length over the faces.
int ringsFor(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& faces, double units) {
  double sum = 0;
  int count = 0;
  for (int f : faces)
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      const Uv &a = map.cornerUv[h.prev().idx()], &b = map.cornerUv[h.idx()];
      sum += std::hypot(b[0] - a[0], b[1] - a[1]);
      ++count;
    }
  const double mean = std::max(sum / std::max(1, count), 1e-6);
  return std::min(64, static_cast<int>(std::ceil(units / mean)));
}
}  // namespace

FoldAbsorption absorbNearbyFolds(const TriMesh& mesh, const SurfaceGeometry& geometry, const IntegerGridMap& map,
                                 std::vector<int> faces, const std::vector<int>& extraFolds,
                                 const FoldAbsorptionOptions& options) {
  FoldAbsorption r;
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  r.faces = faces;
  if (faces.empty()) return r;
  const int n = static_cast<int>(mesh.n_faces());
  std::vector<char> extra(n, 0);
  for (int f : extraFolds)
    if (f >= 0 && f < n) extra[f] = 1;
  auto isFold = [&](int f) {
    return extra[f] || (geometry.frames[f].area > 0 && uvSignedArea(mesh, map, mesh.face_handle(static_cast<unsigned>(f))) <= 0);
  };
  r.reachRings = ringsFor(mesh, map, faces, options.reachGridUnits);
  r.marginRings = ringsFor(mesh, map, faces, options.marginGridUnits);
  const size_t limit = static_cast<size_t>(options.maxGrowthFactor * faces.size());
  for (int round = 0; round < options.maxRounds; ++round) {
    std::vector<int> folds;
    for (int f : growFaces(mesh, r.faces, r.reachRings))
      if (isFold(f)) folds.push_back(f);
    r.foldTriangles = static_cast<int>(folds.size());
    if (folds.empty()) break;
    std::vector<int> merged;
    const std::vector<int> around = growFaces(mesh, folds, r.marginRings);
    std::set_union(r.faces.begin(), r.faces.end(), around.begin(), around.end(), std::back_inserter(merged));
    if (merged.size() == r.faces.size() || merged.size() > limit) break;
    r.faces.swap(merged);
  }
  r.addedFaces = static_cast<int>(r.faces.size() - faces.size());
  return r;
}

}  // namespace quadcage
