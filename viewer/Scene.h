#pragma once
// One frame of the 3D view: background, mesh (plain, or with the integer-grid map on
// it), optional wireframe, optional cross-field overlay (crosses, cut graph,
// singularities), seen by the camera.
#include "Camera.h"
#include "FieldRenderer.h"
#include "MeshRenderer.h"
#include "ParamRenderer.h"
#include "Screenshot.h"

namespace quadcage::viewer {

// Into the currently bound framebuffer, over a width x height viewport. field and param
// may be null (no overlay, no map); empty ones draw nothing. The map replaces the
// mesh's fill while options.paramMap is set (it is the same triangle mesh).
void drawScene(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
               const Camera& camera, const DrawOptions& options, int width, int height);

// Off-screen at exactly width x height (any window size, hidden or not), read back.
// Throws std::runtime_error on GL failure.
Image renderImage(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
                  const Camera& camera, const DrawOptions& options, int width, int height);

}  // namespace quadcage::viewer
