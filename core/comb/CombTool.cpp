#include "comb/CombTool.h"

#include <algorithm>
#include <stdexcept>

namespace quadcage {

const char* toString(BrushKind kind) {
  switch (kind) {
    case BrushKind::Comb: return "comb";
    case BrushKind::Erase: return "erase";
    case BrushKind::Reparameterize: return "reparameterize";
  }
  return "?";
}

BrushResult applyBrush(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                       const std::vector<SurfaceSample>& samples, const BrushOptions& options) {
  if (samples.empty()) throw std::invalid_argument("the stroke has no sample on the surface");
  BrushResult result;
  result.radius = options.radius > 0 ? options.radius : defaultStrokeRadius(1.0 / state.map.scale);
  result.region = strokeRegion(mesh, samples, result.radius);
  LocalRemeshOptions remesh = options.remesh;
  remesh.innerFaces = result.region.faces;
  remesh.directions.clear();
  remesh.clearInnerConstraints = false;
  if (options.kind == BrushKind::Comb) {
    result.sampleDirections = strokeSampleDirections(mesh, geometry, samples, options.k);
    result.directions = strokeConstraints(geometry, result.sampleDirections);
    if (result.directions.empty())
      throw std::invalid_argument("the stroke gives no direction (all its samples project onto one point)");
    // The faces along a hard feature line keep the line's direction (its iso-line needs it).
    if (!state.constraints.lineEdge.empty()) {
      const std::vector<char> hard = hardLineFaces(mesh, state.constraints);
      result.directions.erase(std::remove_if(result.directions.begin(), result.directions.end(),
                                             [&](const FaceDirection& d) { return hard[d.face] != 0; }),
                              result.directions.end());
      if (result.directions.empty())
        throw std::invalid_argument("the stroke runs only over faces held by a hard feature line");
    }
    remesh.directions = result.directions;
  }
  const bool clear = options.kind == BrushKind::Erase || (options.kind == BrushKind::Comb && !options.keepConstraints);
  if (!clear) {
    result.remesh = localRemesh(mesh, geometry, state, remesh);
    return result;
  }
  // Clearing User (and soft feature line) constraints only: done on a copy, so a
  // rolled-back operation leaves `state` (constraints included) exactly as it was.
  LocalState next = state;
  if (options.kind == BrushKind::Erase && options.clearLines && !next.constraints.lineEdge.empty()) {
    std::vector<char>& iso = remesh.param.miq.featureEdges;  // the global map's iso-lines hold them too
    const std::vector<char>& sharp = next.constraints.featureEdge;
    for (int f : result.region.faces)
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
        const int e = h.edge().idx();
        if (!next.constraints.lineEdge[e]) continue;
        next.constraints.lineEdge[e] = 0;
        ++result.clearedLineEdges;
        if (e < static_cast<int>(iso.size()) && !(e < static_cast<int>(sharp.size()) && sharp[e])) iso[e] = 0;
      }
  }
  result.clearedConstraints = clearBrushConstraints(mesh, next.constraints, result.region.faces);
  result.remesh = localRemesh(mesh, geometry, next, remesh);
  if (result.remesh.success) state = std::move(next);
  return result;
}

}  // namespace quadcage
