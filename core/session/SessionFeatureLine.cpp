#include "session/SessionFeatureLine.h"

namespace quadcage {

FeatureLineResult applyFeatureLine(Session& s, const FeatureLinePath& path, FeatureLineOptions options) {
  options.remesh.param.miq = sessionMiqOptions(s);
  options.remesh.extract = true;  // the session's quad mesh follows every operation
  const LocalState before = s.state;
  FeatureLineResult r = applyFeatureLine(s.mesh, s.geometry, s.state, path, options);
  if (!r.remesh.success) return r;
  SessionEdit edit;
  edit.kind = BrushKind::FeatureLine;
  edit.delta = makeStateDelta(before, s.state);
  edit.quads = std::move(s.quads);
  s.quads = std::move(r.remesh.quads.quads);
  s.undo.push_back(std::move(edit));
  s.redo.clear();
  return r;
}

}  // namespace quadcage
