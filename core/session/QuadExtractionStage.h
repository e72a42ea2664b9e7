#pragma once
// The extraction stage: an integer-grid map on a TriMesh -> an OpenMesh quad mesh, with
// the extractor's report (extract/ stays free of project types; this is the adapter).
#include "QuadExtraction.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct QuadExtractionStage {
  PolyMesh quads;
  extract::QuadExtractionResult report;  // positions/faces moved into `quads`
};

extract::ExtractionInput makeExtractionInput(const TriMesh& mesh, const IntegerGridMap& map);
// The triangles `faces` (ascending keeps the extractor's fan order) with their vertices
// renumbered in order of appearance (patchVertices: patch -> mesh vertex). vertexIndex
// is scratch (per mesh vertex, all -1 before and after).
extract::ExtractionInput makePatchExtractionInput(const TriMesh& mesh, const IntegerGridMap& map,
                                                  const std::vector<int>& faces, std::vector<int>& patchVertices,
                                                  std::vector<int>& vertexIndex);
QuadExtractionStage runQuadExtraction(const TriMesh& mesh, const IntegerGridMap& map,
                                      const extract::ExtractionOptions& options = {});

// Where a cage's interior irregular vertices (valence != 4) come from: at a field
// singularity (a grid point on a singular mesh vertex), next to the triangles the
// extraction repaired (polygon repair, collapsed or removed triangles: the valence there
// follows the repair), or elsewhere (neither: an extraction or map defect).
struct IrregularVertexOrigin {
  int atSingularities = 0, nearRepairs = 0, elsewhere = 0;
};
IrregularVertexOrigin classifyIrregularVertices(const TriMesh& mesh, const QuadExtractionStage& quads,
                                                const std::vector<int>& singularVertices);

}  // namespace quadcage
