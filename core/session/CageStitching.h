#pragma once
// Local re-extraction (issue 7): after a local operation changed the map on a few
// triangles, extract quads only from a patch around them and stitch those into the
// cage, so that the result is exactly the cage a global extraction of the new map gives.
//
// Why it is exact: the extractor's fixed-point data of a triangle (corners, orientation,
// edge transitions) depends only on the uv of the triangles around its three vertices.
// With C the changed triangles and D the triangles sharing a vertex with C ("dirty"),
// every triangle outside D has the same data before and after. A quad depends only on
// the triangles of its corners' uv balls (StitchableCage.h), so
//  - an old quad with no corner ball meeting D is a quad of the new extraction (kept);
//  - a new quad with a corner ball meeting D is taken from the patch extraction, which
//    gives it exactly when all its corners' balls lie in the patch's exact triangles
//    (all three vertices with their whole fan in the patch, extracted with the whole
//    map's fixed-point unit). If one does not, the patch grows and the stitch retries.
// The seam between kept and new quads is matched by exact vertex identity (element +
// integer grid point); it must close up (every edge shared by two faces, or on the
// input boundary), every vertex meeting D must get all its faces, and every dirty
// triangle must be covered. Otherwise, or when the fixed-point unit changes, the old
// cage is not clean near the change, or the patch would be most of the mesh, the
// global extraction is used. Old fold repairs (their quads depend on more than their
// balls) may lie in the patch on changed triangles, their quads then replaced as a
// whole (the new quads there are extracted without repairs, so a fold the change left
// shows as a non-quad and the global extraction takes over), or on unchanged ones more
// than repairClearance quads from the removed quads (out of any repair's reach).
#include <string>
#include <vector>

#include "session/StitchableCage.h"

namespace quadcage {

// How the patch reaches marginGridUnits beyond D.
enum class PatchReach {
  // Along the mesh edges, measured in the new map's uv (a Dijkstra from D's vertices):
  // every vertex within the margin gets its fan, then extraRings vertex rings. The
  // margin holds everywhere, also where the triangles are smaller in uv than elsewhere.
  UvDistance,
  // Vertex rings, as many as the margin over the mean uv edge length in D, plus
  // extraRings: where D's triangles are smaller than their mean (armadillo's 11k-face
  // region) the patch falls short, and the stitch extracts it again, grown.
  MeanEdgeRings,
};

struct StitchOptions {
  extract::ExtractionOptions extraction;
  bool forceGlobal = false;
  double marginGridUnits = 3.5;   // the patch reaches this many grid units beyond D
  PatchReach reach = PatchReach::UvDistance;
  int extraRings = 2;             // vertex rings beyond the margin (both kinds of reach)
  int maxGrowRounds = 3;          // patch growths before the global fallback
  double growFactor = 1.6;
  double maxPatchFraction = 0.6;  // a larger patch extracts globally
  // Old repairs on unchanged triangles in the patch: allowed this many quads away from
  // the removed ones (PolygonRepair pairs odd polygons across at most 8 quads).
  int repairClearance = 10;
  // Balls of patch points the cage already has, away from the change, taken from the
  // cage instead of searched again (the same balls; off: every ball searched, for tests).
  bool reuseCageBalls = true;
};

struct CagePatch {
  bool global = false;                 // the whole cage is replaced by `globalExtraction`
  std::string fallbackReason;          // why (empty when stitched or nothing changed)
  extract::QuadExtractionResult globalExtraction;  // positions / faces kept
  // Stitch: faces removed, vertices removed (dead afterwards), vertices reused with new
  // data, new vertices, new faces. A face corner r >= 0 is a vertex id of the cage,
  // r < 0 the new vertex -1 - r.
  std::vector<int> removedFaces, removedVertices;
  struct NewVertex {
    CageVertexKey key;
    std::array<double, 3> position{0, 0, 0};
    int directions = 4;
    char onBoundary = 0;
    std::vector<int> ball;
    int reuse = -1;  // the id of a removed vertex with the same key
  };
  std::vector<NewVertex> newVertices;
  std::vector<std::vector<int>> newFaces;
  // Triangles of old fold repairs whose quads the patch replaced with plain ones (the
  // map changed there and no longer folds), ascending: no longer repaired afterwards.
  std::vector<int> replacedRepairs;
  double largestCoordinate = 1;
  // Diagnostics.
  int changedTriangles = 0, dirtyTriangles = 0, patchTriangles = 0, exactTriangles = 0, rings = 0, rounds = 0;
  double reachGridUnits = 0;           // the margin of the last round (grown per round)
  int reachedVertices = 0;             // UvDistance: vertices within it (last round)
  int seamVertices = 0;
  int reusedBalls = 0, searchedBalls = 0;  // patch point balls taken from the cage / searched
  std::vector<std::string> retries;    // why each grown round was needed
  double secondsPatch = 0, secondsExtraction = 0, secondsBalls = 0, secondsStitch = 0, secondsGlobal = 0;
};

// The triangles among `candidates` with a corner uv differing (bitwise) between the maps.
std::vector<int> changedTriangles(const TriMesh& mesh, const IntegerGridMap& before, const IntegerGridMap& after,
                                  const std::vector<int>& candidates);

// `cage` belongs to `oldMap`; `changed` must hold every triangle whose corners differ
// between oldMap and newMap. The cage is not modified.
CagePatch computeCagePatch(const TriMesh& mesh, const IntegerGridMap& oldMap, const IntegerGridMap& newMap,
                           const std::vector<int>& changed, const StitchableCage& cage,
                           const StitchOptions& options = {});

// The cage of newMap: the patch applied in place (a global patch rebuilds it).
void applyCagePatch(const TriMesh& mesh, const IntegerGridMap& newMap, const CagePatch& patch, StitchableCage& cage);

}  // namespace quadcage
