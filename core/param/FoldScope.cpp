#include "param/FoldScope.h"

#include <algorithm>

#include "param/VertexFan.h"

namespace quadcage {

bool foldedFace(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartFaceHandle f) {
  return faceHasArea(mesh, f) && !(cornerSignedArea(map, f) > 0);
}

FoldScope makeFoldScope(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& movableVertices) {
  FoldScope scope;
  if (movableVertices.empty()) return scope;
  scope.whole = false;
  const int nv = static_cast<int>(mesh.n_vertices());
  for (int v : movableVertices)
    if (v >= 0 && v < nv) scope.vertices.push_back(v);
  std::sort(scope.vertices.begin(), scope.vertices.end());
  scope.vertices.erase(std::unique(scope.vertices.begin(), scope.vertices.end()), scope.vertices.end());
  std::vector<char> inScope(mesh.n_faces(), 0);
  for (int v : scope.vertices)
    for (auto f : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).faces())
      if (!inScope[f.idx()]) {
        inScope[f.idx()] = 1;
        scope.faces.push_back(f.idx());
      }
  std::sort(scope.faces.begin(), scope.faces.end());
  for (auto f : mesh.faces())
    if (!inScope[f.idx()] && foldedFace(mesh, map, f)) scope.fixedFolded.push_back(f.idx());
  return scope;
}

std::vector<int> foldedFaces(const TriMesh& mesh, const IntegerGridMap& map, const FoldScope& scope) {
  std::vector<int> faces;
  if (scope.whole) {
    for (auto f : mesh.faces())
      if (foldedFace(mesh, map, f)) faces.push_back(f.idx());
    return faces;
  }
  faces = scope.fixedFolded;
  for (int f : scope.faces)
    if (foldedFace(mesh, map, OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh))) faces.push_back(f);
  return faces;
}

int countFoldedFaces(const TriMesh& mesh, const IntegerGridMap& map, const FoldScope& scope) {
  int count = 0;
  if (scope.whole) {
    for (auto f : mesh.faces()) count += foldedFace(mesh, map, f);
    return count;
  }
  count = static_cast<int>(scope.fixedFolded.size());
  for (int f : scope.faces)
    count += foldedFace(mesh, map, OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh));
  return count;
}

std::vector<int> scopeVertices(const TriMesh& mesh, const FoldScope& scope) {
  if (!scope.whole) return scope.vertices;
  std::vector<int> all(mesh.n_vertices());
  for (size_t v = 0; v < all.size(); ++v) all[v] = static_cast<int>(v);
  return all;
}

}  // namespace quadcage
