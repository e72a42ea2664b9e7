#include "session/SessionFeatureLine.h"

namespace quadcage {

FeatureLineResult applyFeatureLine(Session& s, const FeatureLinePath& path, FeatureLineOptions options) {
  options.remesh.param.miq = sessionMiqOptions(s);
  options.remesh.extract = true;  // the session's quad mesh follows every operation
  options.remesh.cage = s.stitch && s.cage.valid() ? &s.cage : nullptr;
  const LocalState before = s.state;
  FeatureLineResult r = applyFeatureLine(s.mesh, s.geometry, s.state, path, options);
  if (!r.remesh.success) return r;
  recordSessionEdit(s, EditKind::FeatureLine, before, &r.remesh, options.remesh.cage != nullptr);
  return r;
}

}  // namespace quadcage
