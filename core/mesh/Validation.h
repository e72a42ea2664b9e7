#pragma once
// Validation of a polygon soup: what is wrong with it, what can be repaired and what
// the pipeline must refuse. Never throws; the report is the answer.
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/PolygonSoup.h"

namespace quadcage {

enum class Severity { Warning, Repaired, Error };  // Warning: reported, input kept as is

enum class ProblemKind {
  NonFiniteCoordinate,
  IndexOutOfRange,
  DegenerateFace,       // a face repeats a vertex index
  ZeroAreaFace,
  DuplicateFace,
  NonManifoldEdge,      // more than two faces on an edge
  NonManifoldVertex,    // more than one fan of faces around a vertex (bow-tie)
  InconsistentOrientation,
  NonOrientable,
  UnreferencedVertex,
  CoincidentVertices,
  Polygon,              // a face with more than three vertices
};

const char* toString(ProblemKind kind);
const char* toString(Severity severity);

struct MeshProblem {
  ProblemKind kind;
  Severity severity;
  int64_t count = 0;
  int64_t firstIndex = -1;  // face or vertex index (see element) of the first instance
  std::string element;      // "face" | "vertex"
};

std::string describeProblem(const MeshProblem& problem);  // human words, e.g. "zero-area face"

struct ValidationOptions {
  // Faces whose area is below this times the squared bounding-box diagonal count as zero-area.
  double zeroAreaRelative = 1e-14;
  // Vertices closer than this times the bounding-box diagonal count as coincident.
  double coincidentRelative = 1e-12;
};

struct ValidationReport {
  std::string file;
  int64_t fileVertices = 0;
  int64_t fileFaces = 0;
  // Topology after the safe repairs (unreferenced vertices dropped, polygons triangulated).
  // The checks themselves run on the polygons' own edges, not on the triangulation.
  int64_t vertices = 0;
  int64_t edges = 0;
  int64_t faces = 0;  // triangles
  int64_t components = 0;
  int64_t boundaryLoops = 0;
  int64_t eulerCharacteristic = 0;
  int64_t genus = 0;  // summed over components; (2 - chi_c - b_c) / 2 each
  bool manifold = true;
  bool orientable = true;
  double signedVolume = 0;  // > 0: oriented outward (closed meshes)
  double bboxDiagonal = 0;
  std::vector<MeshProblem> problems;

  bool hasErrors() const;
  const MeshProblem* find(ProblemKind kind) const;
  // One line naming the file, the first error and where it is; empty when there is none.
  std::string firstErrorMessage() const;
};

ValidationReport validateSoup(const PolygonSoup& soup, const ValidationOptions& options = {});

}  // namespace quadcage
