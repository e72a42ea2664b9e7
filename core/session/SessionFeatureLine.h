#pragma once
// A feature line (comb/FeatureLine.h) as a session edit: on success the change goes on
// the undo stack (kind EditKind::FeatureLine; redo is cleared) and the quad mesh is
// replaced. The hard line edges stay in the state (FieldConstraints::lineEdge), so
// every later local or global map of the session (sessionMiqOptions) keeps them.
#include "comb/FeatureLine.h"
#include "session/Session.h"

namespace quadcage {

// `options.remesh.param.miq` is set from the session.
FeatureLineResult applyFeatureLine(Session& session, const FeatureLinePath& path, FeatureLineOptions options);

}  // namespace quadcage
