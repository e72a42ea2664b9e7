#pragma once
// How good a quad mesh is: face sizes, topology, valences, corner angles, scaled
// Jacobians, edge lengths and, given the triangle mesh it stands for, the distance
// between the two surfaces.
#include <cstdint>
#include <map>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct QuadMeshQualityOptions {
  // Area-weighted random points per surface for the distances (plus all its vertices):
  // 2 x 100k queries take well under a second and pin the Hausdorff distance of
  // sample meshes to about 1e-3 of the diagonal.
  int samplesPerSurface = 100000;
  uint32_t seed = 1;  // std::mt19937: the same mesh gives the same numbers
  bool measureDistance = true;  // false: skip the distances even with a reference
  int threads = 0;              // closest-point queries; 0: hardware concurrency
  // Query the points in Morton order of their position instead of sampling order: the
  // same distance per point (each query is a function of its point alone, and the sums
  // keep the sampling order), with neighbouring queries walking the same tree nodes.
  bool spatialQueryOrder = true;
};

// Topology of an OpenMesh mesh, counted on its own faces (polygons kept).
struct MeshTopology {
  int vertices = 0, edges = 0, faces = 0;  // vertices: those on a face
  int components = 0;
  int boundaryLoops = 0;
  int eulerCharacteristic = 0;
  int genus = -1;  // summed over components, (2 - chi_c - b_c) / 2 each; -1 when undefined
  bool manifold = true;
};

MeshTopology measureTopology(const PolyMesh& mesh);
MeshTopology measureTopology(const TriMesh& mesh);

struct QuadMeshQuality {
  MeshTopology topology;
  std::map<int, int> faceSizeHistogram;  // corners -> faces
  int nonQuads = 0;

  // Valence = number of edges at a vertex. Regular: 4 inside, 3 on the boundary
  // (2 is a boundary corner, counted as irregular boundary all the same).
  std::map<int, int> valenceHistogramInterior, valenceHistogramBoundary;
  int irregularVertices = 0;          // interior valence != 4
  int irregularBoundaryVertices = 0;  // boundary valence != 3

  // Over every corner of every quad, |angle - 90| in degrees.
  double angleDeviationMean = 0, angleDeviationP95 = 0, angleDeviationMax = 0;
  int nearDegenerateQuads = 0;  // a corner below 10 or above 170 degrees
  // Per quad the smallest corner value of cross(e1, e2) . n / (|e1| |e2|), n the quad's
  // unit (Newell) normal: 1 for a rectangle, <= 0 for a folded or inverted corner.
  double scaledJacobianMin = 0, scaledJacobianMean = 0;
  // The values behind those numbers (for histograms): |angle - 90| per corner of every
  // quad (4 per quad, in face order), the smallest scaled Jacobian per quad.
  std::vector<double> cornerAngleDeviations, quadScaledJacobians;

  // Edge lengths relative to their mean.
  double edgeLengthRelativeStd = 0, edgeLengthMinRatio = 0, edgeLengthMaxRatio = 0;

  // Distances to the reference, relative to the reference's bounding-box diagonal.
  bool hasDistance = false;
  MeshTopology referenceTopology;
  double hausdorff = 0;  // max of the two one-sided distances
  double hausdorffQuadsToReference = 0, hausdorffReferenceToQuads = 0;
  double rms = 0;  // max of the two one-sided RMS distances
  double rmsQuadsToReference = 0, rmsReferenceToQuads = 0;
  double referenceBboxDiagonal = 0;
};

// reference may be null (no distances). Non-quad faces count in the topology, the
// histograms, edge lengths and distances, not in the angles or Jacobians.
QuadMeshQuality measureQuadMeshQuality(const PolyMesh& quads, const TriMesh* reference,
                                       const QuadMeshQualityOptions& options = {});

}  // namespace quadcage
