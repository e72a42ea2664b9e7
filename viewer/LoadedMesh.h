#pragma once
// The mesh file the viewer shows, loaded through core: a PolyMesh when the file has
// faces with more than three vertices (quads stay quads), a TriMesh otherwise, plus
// core's validation report and the list of repairs core made while loading.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesh/MeshTypes.h"
#include "mesh/Validation.h"
#include "RenderData.h"

namespace quadcage::viewer {

struct LoadedMesh {
  std::string path;
  bool polygonal = false;                      // true: `poly` is set, else `tri`
  std::optional<TriMesh> tri;
  std::optional<PolyMesh> poly;
  ValidationReport report;
  std::vector<std::string> repairs;

  size_t maxFaceValence() const;
  RenderData renderData() const;
  // The mesh as a polygon cage for core's subdivision: the PolyMesh itself, or a
  // face-for-face copy of the TriMesh (Catmull-Clark works on triangles too).
  std::shared_ptr<const PolyMesh> cage() const;
};

// Throws quadcage::MeshError (one-line message) when core cannot load the file.
LoadedMesh loadMesh(const std::string& path);

// After a failed load: core's validation report of the raw file when it could at
// least be parsed (to show what is wrong with it), nullopt otherwise. Never throws.
std::optional<ValidationReport> validateFile(const std::string& path);

}  // namespace quadcage::viewer
