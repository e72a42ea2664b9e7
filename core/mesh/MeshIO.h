#pragma once
// Reading and writing meshes. Reading never loses a face: the file is read into a
// polygon soup, validated, safely repaired, and only then turned into a TriMesh.
#include <string>
#include <vector>

#include "mesh/MeshTypes.h"
#include "mesh/PolygonSoup.h"
#include "mesh/Validation.h"

namespace quadcage {

struct ReadOptions {
  // A plain OBJ (mesh/PlainObjReader.h) read in one pass instead of OpenMesh's reader
  // plus the census: the same soup bit for bit (false: the reference path the tests
  // compare it with).
  bool plainObjFastPath = true;
};

// Throws MeshError (FileNotFound, UnknownFormat, Unreadable, Empty).
PolygonSoup readPolygonSoup(const std::string& path, const ReadOptions& options = {});

struct LoadOptions {
  ValidationOptions validation;
};

struct TriMeshLoad {
  TriMesh mesh;
  ValidationReport report;
  std::vector<std::string> repairs;  // human-readable, one per repair made
};

// Read + validate + repair (drop unreferenced vertices, triangulate polygons, make the
// orientation consistent). Throws MeshError naming the file and the first problem
// that cannot be repaired; NotTriangulable (naming the face) for a valid polygon mesh
// with a polygon that every split would give a duplicate triangle or non-manifold edge.
TriMeshLoad loadTriMesh(const std::string& path, const LoadOptions& options = {});
TriMeshLoad buildTriMesh(const PolygonSoup& soup, const LoadOptions& options = {});

struct PolyMeshLoad {
  PolyMesh mesh;
  ValidationReport report;
  std::vector<std::string> repairs;
};

// Same checks, but polygons are kept (for quad cages). Throws MeshError.
PolyMeshLoad loadPolyMesh(const std::string& path, const LoadOptions& options = {});

// Writes atomically (temporary in the same folder, then rename). Format from the
// extension: .obj .off .ply .stl. Throws MeshError(WriteFailed / UnknownFormat).
void writeMesh(const TriMesh& mesh, const std::string& path);
void writeMesh(const PolyMesh& mesh, const std::string& path);

bool isSupportedMeshExtension(const std::string& path);

}  // namespace quadcage
