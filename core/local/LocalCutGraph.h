#pragma once
// The local cut graph (thesis 3.3). Inside the region the singularity cuts are cleared
// and the disk cuts kept (with every cut edge outside, the outer edges included, left
// as it is); then every singularity of the new field at a region vertex is joined to
// the graph by a shortest path (the first one roots it in a region component without
// any graph), and the graph components met inside a region component are joined by
// multi-source Dijkstra searches (an entry point where a cleared path ended is first
// continued to the nearest graph vertex: see the .cpp), so that every cut path entering the region (an
// entry point: a region vertex on a cut outer edge) is connected on. Paths use inner
// and boundary edges only. Joining components that are also connected outside the
// region closes a global cycle (thesis fig. 3.8e): the cut mesh gets one more part;
// a local parametrization is unaffected (those parts keep fixed outer instances), and
// the count is reported for a later global solve. A region of all faces reproduces
// computeCutGraph's singularity paths (same searches in the same order).
#include <string>
#include <vector>

#include "cut/CutGraph.h"
#include "local/Region.h"

namespace quadcage {

struct LocalCutResult {
  CutGraph cut;                 // whole mesh; only inner and boundary edges differ from `current`
  int clearedEdges = 0;         // singularity cut edges removed in the region
  int singularityPathEdges = 0; // added to join singularities
  int entryPathEdges = 0;       // added to continue cut paths that now end at an entry point
  int connectionEdges = 0;      // added to join graph components
  int entryPoints = 0;
  int combingEdges = 0;         // added by localRemesh from localCombingConflicts (see there)
  int joinedComponents = 0;     // joins made by the component step
  int unreachedComponents = 0;  // graph components no path inside the region reached (should be 0)
  int rootedComponents = 0;     // region components whose graph was started at a singularity
};

// singularVertices: of the new field (whole mesh; only region vertices are used).
LocalCutResult computeLocalCutGraph(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                    const CutGraph& current, const std::vector<int>& singularVertices);

// Whether a cut graph is valid: every component of the cut mesh a disk (chi 1 with a
// boundary), every singularity on a cut edge or the mesh boundary. O(mesh).
struct CutValidity {
  bool valid = false;
  int cutMeshComponents = 0, diskComponents = 0;
  int singularitiesOffCut = 0;
  std::string message;
};
CutValidity checkCutGraph(const TriMesh& mesh, const CutGraph& cut, const std::vector<int>& singularVertices);

}  // namespace quadcage
