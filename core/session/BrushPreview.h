#pragma once
// A brush run against a session without changing it (issue 7 item 8: live re-solving
// while a stroke is drawn): the operation works on a copy of the session's state and
// only reads the session, so a worker thread can run it while the viewer keeps the
// session. Committing a preview is exactly applyBrush(Session&) of the same samples:
// applyBrush(Session&) itself is previewBrush + commitBrushPreview.
#include <functional>
#include <optional>
#include <vector>

#include "session/Session.h"

namespace quadcage {

struct BrushPreview {
  std::vector<SurfaceSample> samples;  // what the brush ran on
  BrushOptions options;                // as run (remesh options set from the session)
  LocalState state;                    // the session's state after the operation
  BrushResult result;                  // result.remesh.success: whether it applied
  bool stitched = false;               // its cage patch is for the session's cage
  bool cancelled = false;              // stopped by `cancel`: no result (state is the session's)
};

// Runs the brush on a copy of session.state (session is only read). `cancel` (optional)
// is asked between the stages (LocalRemeshOptions::cancel); a cancelled preview has
// `cancelled` set and result.remesh.success false, so it previews and commits nothing.
BrushPreview previewBrush(const Session& session, const std::vector<SurfaceSample>& samples, BrushOptions options,
                          std::function<bool()> cancel = {});

// The quad mesh a successful preview gives (the session's cage with the preview's patch
// stitched in, or its global extraction); nullopt when the preview rolled back.
std::optional<PolyMesh> previewQuads(const Session& session, const BrushPreview& preview);

// Applies a preview made from `session` as it is now (nothing changed in between): on
// success the state becomes the preview's and the change goes on the undo stack, as
// applyBrush(Session&); a rolled-back preview changes nothing. Returns the result.
BrushResult commitBrushPreview(Session& session, BrushPreview&& preview);

}  // namespace quadcage
