#pragma once
// The extraction stage: an integer-grid map on a TriMesh -> an OpenMesh quad mesh, with
// the extractor's report (extract/ stays free of project types; this is the adapter).
#include "QuadExtraction.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "session/CageRelaxation.h"

namespace quadcage {

struct QuadExtractionStage {
  PolyMesh quads;
  // positions/faces moved into `quads`. vertexKind / vertexElement / vertexGridUv are the
  // grid point each vertex came from, also after a relaxation moved it (`relaxation`
  // lists those vertices with their grid points).
  extract::QuadExtractionResult report;
  CageRelaxationResult relaxation;
};

extract::ExtractionInput makeExtractionInput(const TriMesh& mesh, const IntegerGridMap& map);
// The triangles `faces` (ascending keeps the extractor's fan order) with their vertices
// renumbered in order of appearance (patchVertices: patch -> mesh vertex). vertexIndex
// is scratch (per mesh vertex, all -1 before and after).
extract::ExtractionInput makePatchExtractionInput(const TriMesh& mesh, const IntegerGridMap& map,
                                                  const std::vector<int>& faces, std::vector<int>& patchVertices,
                                                  std::vector<int>& vertexIndex);
// The extraction as it is (grid points); callers that hand the cage to users relax it
// (relaxQuadExtraction: `quadcage remesh`, the session's quad mesh).
QuadExtractionStage runQuadExtraction(const TriMesh& mesh, const IntegerGridMap& map,
                                      const extract::ExtractionOptions& options = {});

// Relaxes stage.quads (CageRelaxation.h) from its grid points (a stage relaxed before
// is put back on them first); the result also goes to stage.relaxation.
const CageRelaxationResult& relaxQuadExtraction(const TriMesh& mesh, QuadExtractionStage& stage,
                                                const CageRelaxationOptions& options);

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
