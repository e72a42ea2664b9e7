#pragma once
// A quad cage with what local re-extraction needs to stitch into it (issue 7): every
// vertex's exact identity on the map (where it lies: triangle / owning halfedge / mesh
// vertex, and its integer point in that element's chart), and its uv ball: the
// triangles that meet the square of side 1 around the point (L-infinity radius 1/2 plus
// a margin). The four balls of a quad's corners cover its parametric square, so they
// hold every triangle whose map the quad depends on; a per-triangle index of the balls
// then finds, in O(region), every quad a change of the map can touch.
// Vertices and faces live in slots by id (dead slots are reused), so that a stitch
// edits the cage in O(change) and keeps the order of everything it did not touch.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "QuadExtraction.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct CageVertexKey {
  extract::GridVertexKind kind = extract::GridVertexKind::Face;
  int element = -1;  // triangle, halfedge 3 t + corner (extraction numbering) or mesh vertex
  long long u = 0, v = 0;
  friend bool operator==(const CageVertexKey& a, const CageVertexKey& b) {
    return a.kind == b.kind && a.element == b.element && a.u == b.u && a.v == b.v;
  }
};
struct CageVertexKeyHash {
  size_t operator()(const CageVertexKey& k) const {
    size_t h = std::hash<long long>()(k.u) * 1000003u ^ std::hash<long long>()(k.v);
    return (h * 31 + static_cast<size_t>(k.element)) * 4 + static_cast<size_t>(k.kind);
  }
};

// The triangles of a grid point's uv ball on `map`, found by a search over triangles
// that carries the point across edges by their transitions. `allowed` (optional, per
// triangle): the ball leaving it clears `inside`; `marked` (optional): meeting a marked
// triangle sets `touches`.
struct GridPointBall {
  std::vector<int> triangles;
  bool inside = true, touches = false;
};
constexpr double kBallRadius = 0.5 + 1e-6;
GridPointBall gridPointBall(const TriMesh& mesh, const IntegerGridMap& map, const CageVertexKey& key,
                            const std::vector<char>* allowed = nullptr, const std::vector<char>* marked = nullptr);
// The triangle a grid point's ball search starts from (always in its ball; -1: none).
int ballStartFace(const TriMesh& mesh, const CageVertexKey& key);
// The OpenMesh halfedge of extraction halfedge 3 t + k (the k-th from face t's halfedge).
OpenMesh::SmartHalfedgeHandle extractionHalfedge(const TriMesh& mesh, int h);

struct StitchableCage {
  // Per vertex id.
  std::vector<CageVertexKey> key;
  std::vector<std::array<double, 3>> position;  // the grid point (never relaxed: patches bring theirs)
  std::vector<int> directions;
  std::vector<char> onBoundary;
  std::vector<char> alive;
  std::vector<std::vector<int>> ball;         // triangles, ascending
  std::vector<std::vector<int>> vertexFaces;  // face ids
  // Per face id: vertex ids counter-clockwise; empty = dead slot.
  std::vector<std::vector<int>> faces;
  std::vector<int> freeVertices, freeFaces;
  // Per triangle: the vertex ids whose ball holds it.
  std::vector<std::vector<int>> ballsOnTriangle;
  double largestCoordinate = 1;  // of the map it was extracted from (the fixed-point unit)
  extract::ExtractionStats stats;
  std::vector<int> defectTriangles;
  // Where the extraction made fold leftovers into quads (their quads depend on more than
  // the local map, so a patch touching them is extracted globally).
  std::vector<int> repairedTriangles;
  bool clean = false;
  int aliveFaces = 0;
  bool valid() const { return !ballsOnTriangle.empty(); }
};

// The alive vertex of the cage with this key, or -1 (found through the balls on the
// key's start triangle: O(1)).
int findCageVertex(const TriMesh& mesh, const StitchableCage& cage, const CageVertexKey& key);

// From a global extraction of `map` (its positions and faces not yet moved away).
StitchableCage makeStitchableCage(const TriMesh& mesh, const IntegerGridMap& map,
                                  const extract::QuadExtractionResult& extraction);

// From an extraction stage (its mesh holds the positions and faces in report order).
struct QuadExtractionStage;
StitchableCage makeStitchableCage(const TriMesh& mesh, const IntegerGridMap& map, const QuadExtractionStage& stage);

// The cage as a mesh: alive vertices and faces in id order, at the grid points
// (relaxedCagePolyMesh in CageRelaxation.h relaxes it).
PolyMesh cagePolyMesh(const StitchableCage& cage);

// The report of an extraction whose result is this cage (positions / faces not filled).
extract::QuadExtractionResult cageReport(const StitchableCage& cage);

}  // namespace quadcage
