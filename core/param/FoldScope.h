#pragma once
// Where a fold repair can change a map: the faces of the vertices it may move. A local
// map's repair (local/LocalParametrization.h) moves vertices strictly inside the region
// only, so its scans for flipped faces and movable vertices need not visit the whole
// mesh: the faces outside the scope keep their corners, so their flips are listed once.
// The same faces and vertices, in the same order, as the whole-mesh scans give.
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

// A face with 3D area whose uv signed area is not positive.
bool foldedFace(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartFaceHandle f);

struct FoldScope {
  bool whole = true;               // no scope: every vertex and face
  std::vector<int> vertices;       // the vertices that may move, ascending
  std::vector<int> faces;          // their faces, ascending, each once
  std::vector<int> fixedFolded;    // folded faces outside `faces` (they cannot change)
};

// `movableVertices` (any order, repeats allowed): the only vertices the repair may move;
// empty: the whole mesh (scope.whole).
FoldScope makeFoldScope(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& movableVertices);

// The folded faces: the scope's fixed ones, then the scope's faces that are folded now
// (the whole mesh, ascending, without a scope). As a set, the whole-mesh scan's.
std::vector<int> foldedFaces(const TriMesh& mesh, const IntegerGridMap& map, const FoldScope& scope);
int countFoldedFaces(const TriMesh& mesh, const IntegerGridMap& map, const FoldScope& scope);

// The vertices a whole-mesh loop would visit that may move: all of them, or the scope's.
std::vector<int> scopeVertices(const TriMesh& mesh, const FoldScope& scope);

}  // namespace quadcage
