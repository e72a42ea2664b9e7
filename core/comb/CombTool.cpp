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
    remesh.directions = result.directions;
  }
  const bool clear = options.kind == BrushKind::Erase || (options.kind == BrushKind::Comb && !options.keepConstraints);
  if (!clear) {
    result.remesh = localRemesh(mesh, geometry, state, remesh);
    return result;
  }
  // Clearing User constraints only: done on a copy, so a rolled-back operation leaves
  // `state` (constraints included) exactly as it was.
  std::vector<char> inRegion(mesh.n_faces(), 0);
  for (int f : result.region.faces) inRegion[f] = 1;
  LocalState next = state;
  auto& d = next.constraints.directions;
  const size_t before = d.size();
  d.erase(std::remove_if(d.begin(), d.end(),
                         [&](const FaceDirection& c) { return c.source == ConstraintSource::User && inRegion[c.face]; }),
          d.end());
  result.clearedConstraints = static_cast<int>(before - d.size());
  result.remesh = localRemesh(mesh, geometry, next, remesh);
  if (result.remesh.success) state = std::move(next);
  return result;
}

}  // namespace quadcage
