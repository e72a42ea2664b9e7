#include "LoadedMesh.h"

#include <algorithm>
#include <exception>

#include "mesh/MeshIO.h"

namespace quadcage::viewer {

namespace {

bool hasPolygons(const PolygonSoup& soup) {
  return std::any_of(soup.faces.begin(), soup.faces.end(), [](const auto& f) { return f.size() > 3; });
}

}  // namespace

LoadedMesh loadMesh(const std::string& path) {
  LoadedMesh loaded;
  loaded.path = path;
  // A first pass over the raw file decides the mesh type; its errors (missing file,
  // unknown format, unreadable) are the same MeshError the loaders would throw.
  loaded.polygonal = hasPolygons(readPolygonSoup(path));
  if (loaded.polygonal) {
    PolyMeshLoad result = loadPolyMesh(path);
    loaded.poly = std::move(result.mesh);
    loaded.report = std::move(result.report);
    loaded.repairs = std::move(result.repairs);
  } else {
    TriMeshLoad result = loadTriMesh(path);
    loaded.tri = std::move(result.mesh);
    loaded.report = std::move(result.report);
    loaded.repairs = std::move(result.repairs);
  }
  return loaded;
}

std::optional<ValidationReport> validateFile(const std::string& path) {
  try {
    return validateSoup(readPolygonSoup(path));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

size_t LoadedMesh::maxFaceValence() const {
  if (!poly) return tri && tri->n_faces() > 0 ? 3 : 0;
  size_t best = 0;
  for (auto fh : poly->faces()) best = std::max(best, static_cast<size_t>(poly->valence(fh)));
  return best;
}

RenderData LoadedMesh::renderData() const { return poly ? makeRenderData(*poly) : makeRenderData(*tri); }

std::shared_ptr<const PolyMesh> LoadedMesh::cage() const {
  if (poly) return std::make_shared<const PolyMesh>(*poly);
  auto copy = std::make_shared<PolyMesh>();
  copy->reserve(tri->n_vertices(), tri->n_edges(), tri->n_faces());
  for (auto vh : tri->vertices()) copy->add_vertex(tri->point(vh));
  std::vector<PolyMesh::VertexHandle> corners;
  for (auto fh : tri->faces()) {
    corners.clear();
    for (auto vh : tri->fv_range(fh)) corners.emplace_back(vh.idx());
    copy->add_face(corners);
  }
  return copy;
}

}  // namespace quadcage::viewer
