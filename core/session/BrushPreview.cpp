#include "session/BrushPreview.h"

#include <utility>

#include "session/CageStitching.h"

namespace quadcage {

BrushPreview previewBrush(const Session& s, const std::vector<SurfaceSample>& samples, BrushOptions options,
                          std::function<bool()> cancel) {
  options.remesh.param.miq = sessionMiqOptions(s);
  options.remesh.extract = true;  // the session's quad mesh follows every operation
  options.remesh.cage = s.stitch && s.cage.valid() ? &s.cage : nullptr;
  BrushPreview p;
  p.samples = samples;
  p.stitched = options.remesh.cage != nullptr;
  if (cancel && cancel()) {  // before the state copy
    p.cancelled = true;
    p.result.remesh.cancelled = true;
    p.result.remesh.message = "cancelled";
  } else {
    options.remesh.cancel = cancel;
    p.state = s.state;
    p.result = applyBrush(s.mesh, s.geometry, p.state, samples, options);
    p.cancelled = p.result.remesh.cancelled;
  }
  options.remesh.cancel = nullptr;  // the preview outlives the caller's flag
  if (p.cancelled) p.state = LocalState{};
  p.options = std::move(options);
  return p;
}

std::optional<PolyMesh> previewQuads(const Session& s, const BrushPreview& p) {
  const LocalRemeshResult& remesh = p.result.remesh;
  if (!remesh.success || p.cancelled) return std::nullopt;
  // Relaxed with the options of the state after the operation, as a commit does.
  const CageRelaxationOptions relax = sessionRelaxationOptions(s, p.state);
  if (!p.stitched) {
    QuadExtractionStage stage = remesh.quads;
    relaxQuadExtraction(s.mesh, stage, relax);
    return std::move(stage.quads);
  }
  StitchableCage cage = s.cage;  // the session's cage stays as it is until a commit
  applyCagePatch(s.mesh, p.state.map, remesh.cagePatch, cage);
  return relaxedCagePolyMesh(s.mesh, cage, relax);
}

BrushResult commitBrushPreview(Session& s, BrushPreview&& p) {
  if (!p.result.remesh.success || p.cancelled) return std::move(p.result);
  std::swap(s.state, p.state);  // p.state is now the state before
  recordSessionEdit(s, editKindOf(p.options.kind), p.state, &p.result.remesh, p.stitched);
  return std::move(p.result);
}

}  // namespace quadcage
