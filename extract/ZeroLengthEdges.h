#pragma once
// Zero-length iso-segments. Where the map folds over (an interior vertex pushed onto the
// boundary's iso-line, a fold next to a grid point), the surface covers one integer point
// twice: two grid vertices with the same map position. The unit trace from one of them
// turns back at the fold an odd number of times and ends at the other, in the map where
// it began (IsoLineTracer: TraceResult::returned). Such a connection has length zero, so
// its ends are one vertex of the quad mesh: each face beside it has one corner too many
// (the pentagons next to folds and boundaries). The edge is contracted in the embedded
// graph: the merged vertex's edges are the first end's after the edge, counter-clockwise,
// then the second end's after it (the rotation system of the contraction). A boundary
// vertex keeps its gap; two gaps only where they meet at the contracted edge (else the
// merge would pinch the boundary and is refused, the defect left reported).
#include <vector>

namespace quadcage::extract {

struct GraphLink {
  int vertex = -1, edge = -1;  // the other end: grid vertex and its local edge (-1: none)
  bool zeroLength = false;     // TraceResult::returned of a symmetric connection
};

struct IsoLineGraph {
  std::vector<std::vector<GraphLink>> link;  // per vertex, counter-clockwise
  std::vector<char> open;                    // per vertex: a boundary gap after its last edge
};

struct ZeroLengthContraction {
  int contractedEdges = 0;
  int removedLoops = 0;     // zero-length loops left by a second connection of the same pair
  int refusedEdges = 0;     // would pinch a boundary or a loop with edges inside: kept
  std::vector<int> mergedInto;  // per vertex: the vertex it was merged into, -1 if none
};


// Where every face beside a zero-length connection is a quad (a pleat whose sheets all
// carry the iso-line: QEx keeps the copies) nothing is wrong, so only the connections
// on the walks of non-quads and open walks are kept for contraction (the others are
// cleared); returns the number of link ends kept.
int keepZeroLengthEdgesBesideNonQuads(IsoLineGraph& graph, int maxFaceSize);

// Only symmetric zero-length connections are contracted; the links are claims (one-sided
// ones, of asymmetric traces, are kept and renumbered with the vertices they reach).
// Vertices on the boundary survive (the cage stays on the input boundary), else the lower index.
ZeroLengthContraction contractZeroLengthEdges(IsoLineGraph& graph, const std::vector<char>& onBoundary);

// Traces into a fold pocket: a local edge whose trace turns back onto itself (the
// segment leaves the point into a fold and comes back: no edge) is dropped, where it
// is kept as zero length beside a non-quad (keepZeroLengthEdgesBesideNonQuads). Then a local
// edge left without a connection of its own (its trace failed, or ended at a dropped or
// unconnected edge) that exactly one other trace reached is connected to that trace: the
// exact arrival is the iso-segment, seen from its other end. Run after the contraction
// (the copies of a point are one vertex by then, so the trace that reached the copy
// whose edge went into the pocket meets the right edge).
struct OneSidedRepair {
  int selfReturns = 0;  // local edges dropped
  int pairedEdges = 0;  // one-sided traces made connections
  std::vector<int> lostClaims;  // vertices whose trace ended at a dropped edge (now unconnected)
  std::vector<int> changedVertices;  // with a dropped edge or a new connection (the quads there are the repair's)
};
OneSidedRepair repairOneSidedConnections(IsoLineGraph& graph);

}  // namespace quadcage::extract
