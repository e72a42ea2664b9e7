#include "SampleMaps.h"

#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "session/Pipeline.h"

namespace quadcage::test {

SampleMap sampleMap(const std::string& file, int faces) {
  SampleMap s;
  s.mesh = loadTriMesh(samplePath(file)).mesh;
  FieldStage field = runFieldStage(s.mesh, {});
  MiqOptions options;
  options.targetFaces = faces;
  s.map = runMapStage(s.mesh, field, options, false).miq.map;
  s.singular = field.singularVertices;
  return s;
}

}  // namespace quadcage::test
