#pragma once
// Quad extraction from an integer-grid map, in the spirit of QEx (Ebke et al. 2013):
// the integer points of the map are the quad vertices, the unit iso-line segments
// traced through the triangles are the quad edges, and the cycles of that graph are
// the faces. Self-contained: plain arrays in, plain arrays out.
#include <array>
#include <string>
#include <vector>

namespace quadcage::extract {

struct ExtractionInput {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<int, 3>> triangles;                 // counter-clockwise, 2-manifold
  std::vector<std::array<std::array<double, 2>, 3>> cornerUv; // per triangle corner, grid units
};

struct ExtractionOptions {
  double seamTolerance = 1e-6;  // grid units: largest misfit of an edge's grid automorphism
  double snapTolerance = 1e-7;  // grid units: vertex coordinates this close to an integer are snapped
  int maxTraceSteps = 100000;   // triangles one unit iso-segment may cross
  int maxFaceSize = 64;         // longer cycles are not faces
  long long maxGridPointsPerTriangle = 1 << 20;
  // > 0: the fixed-point unit is chosen for this coordinate bound instead of the input's
  // largest coordinate (must not be smaller). A patch of a map extracted with the whole
  // map's bound gets the same fixed-point corners, hence bit-identical grid points.
  double coordinateBound = 0;
  // Face cycles a fold leaves as spurs (a-b-c-b) or non-quads are cut and merged into
  // quads (PolygonRepair.h); off: they are kept (non-quads) or rejected (holes).
  bool quadrangulateDefects = true;
  // Edges whose corners have the same uv are collapsed first (DegenerateEdges.h).
  bool collapseDegenerateEdges = true;
  // Then collinear (zero-area) triangles are flipped away or dropped at the boundary
  // (CollinearTriangles.h).
  bool removeCollinearTriangles = true;
  // Zero-length connections beside non-quads (a trace turned back at a fold onto another
  // copy of its start point) are contracted, and traces into fold pockets repaired
  // (ZeroLengthEdges.h); off: the copies stay apart (pentagons, open walks).
  bool contractZeroLengthEdges = true;
};

enum class GridVertexKind { Face, Edge, Vertex };

enum class TraceFailure { None, Boundary, Fold, Degenerate, NoTarget, StepLimit };

struct ExtractionStats {
  int triangles = 0, flippedTriangles = 0, degenerateTriangles = 0;
  int nonSeamlessEdges = 0;       // no grid automorphism within seamTolerance
  int singularVertices = 0;       // holonomy with a rotation: snapped to its fixed point
  int inconsistentHolonomies = 0; // holonomy a pure non-zero translation (not a grid map)
  int gridVerticesInFaces = 0, gridVerticesOnEdges = 0, gridVerticesOnVertices = 0;
  int gluedGridPoints = 0;        // copies of a point across a zero-area triangle made one (ZeroAreaGluing.h)
  int ungluedGridPoints = 0;      // copies left apart: gluing them would be non-manifold
  int localEdges = 0;             // outgoing unit iso-segments over all grid vertices
  int tracedEdges = 0;            // symmetric connections (each counted once)
  int failedTraces = 0;
  int failedAtBoundary = 0, failedAtFold = 0, failedAtDegeneracy = 0, failedNoTarget = 0, failedStepLimit = 0;
  int asymmetricTraces = 0;       // A reaches B but B does not reach A back
  int faces = 0, nonQuads = 0;
  int abortedFaces = 0;           // open walks (missing edges, boundary gaps, too long)
  int rejectedFaces = 0;          // closed walks that would break manifoldness
  int unwantedHoles = 0;          // output boundary loops that follow no input boundary
  int isolatedGridVertices = 0;   // dropped: in no face
  int contractedZeroLengthEdges = 0;  // traces that turned back at a fold onto a copy of their start (ZeroLengthEdges.h)
  int removedZeroLengthLoops = 0;
  int refusedZeroLengthEdges = 0;     // kept: the contraction would pinch a boundary
  int selfReturningTraces = 0;        // local edges whose trace came back onto them (fold pockets): dropped
  int pairedOneSidedTraces = 0;       // edges without a connection of their own joined to the one trace that reached them
  int removedDigons = 0;          // 2-gons between duplicate grid points (fold-overs): one edge dropped
  int dissolvedVertices = 0;      // grid points left with two edges by that, merged into their iso-line
  int splitVertices = 0;          // non-manifold output vertices split into one per fan
  double largestCoordinate = 1;   // max(1, largest |uv| of the input): see coordinateBound
  int collapsedEdges = 0;         // degenerate edges collapsed before extraction
  int collinearFlips = 0;         // edges flipped to remove collinear triangles
  int collinearDropped = 0;       // collinear triangles dropped at the boundary
  int removedSpurs = 0;           // out-and-back steps cut off face cycles (folds, duplicate grid points)
  int mergedOddPolygons = 0;      // pairs of odd polygons merged (with the polygons on the path between them)
  int splitDiagonals = 0;         // diagonals that split even polygons into quads
  double secondsPrepare = 0, secondsGridVertices = 0, secondsTrace = 0, secondsFaces = 0;
};

struct QuadExtractionResult {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::vector<int>> faces;       // counter-clockwise like the input
  std::vector<GridVertexKind> vertexKind;    // where each output vertex lies on the input
  std::vector<int> vertexElement;            // triangle, halfedge (3 t + corner) or vertex index
  std::vector<int> vertexDirections;         // iso-line directions at the point (4 = regular)
  std::vector<char> vertexOnInputBoundary;
  std::vector<std::array<long long, 2>> vertexGridUv;  // the integer point in its owner chart
                                                       // (vertexElement's triangle; a vertex: fan[0]'s)
  std::vector<int> defectTriangles;          // where traces failed or faces could not be built
  std::vector<int> repairedTriangles;        // where spurs and non-quads were made quads
  ExtractionStats stats;
  std::vector<std::string> warnings;
  bool clean() const {
    return stats.failedTraces == 0 && stats.asymmetricTraces == 0 && stats.abortedFaces == 0 &&
           stats.rejectedFaces == 0 && stats.nonQuads == 0 && stats.splitVertices == 0 && stats.unwantedHoles == 0 &&
           stats.nonSeamlessEdges == 0 && stats.inconsistentHolonomies == 0;
  }
};

// Throws std::invalid_argument for malformed input (sizes, indices, non-manifold edges,
// non-finite uv); a map that is merely bad (folds, misfits) is extracted where possible
// and the rest reported.
QuadExtractionResult extractQuads(const ExtractionInput& input, const ExtractionOptions& options = {});

}  // namespace quadcage::extract
