#pragma once
// Combing (thesis 2.3): rotate crosses by quarter turns, by a BFS that never crosses
// the cut, so that every non-cut edge has a period jump of 0 (mod 4) and the field's
// main axis gives a consistent u direction inside the cut-open disk.
#include "cut/CutGraph.h"
#include "field/CrossField.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

struct CombingResult {
  CrossField field;             // combed: theta rotated, period jumps moved onto cut edges
  int nonCutNonZeroMod4 = 0;    // non-cut interior edges with p != 0 mod 4 (must be 0)
  int nonCutNonZero = 0;        // non-cut edges with p != 0 but == 0 mod 4 (harmless)
};

CombingResult combField(const TriMesh& mesh, const CrossField& field, const CutGraph& cut);

}  // namespace quadcage
