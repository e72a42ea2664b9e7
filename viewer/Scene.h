#pragma once
// One frame of the 3D view: background, mesh, optional wireframe, optional cross-field
// overlay (crosses, cut graph, singularities), seen by the camera.
#include "Camera.h"
#include "FieldRenderer.h"
#include "MeshRenderer.h"
#include "Screenshot.h"

namespace quadcage::viewer {

// Into the currently bound framebuffer, over a width x height viewport. field may be
// null (no overlay); an empty one draws nothing.
void drawScene(const MeshRenderer& renderer, const FieldRenderer* field, const Camera& camera,
               const DrawOptions& options, int width, int height);

// Off-screen at exactly width x height (any window size, hidden or not), read back.
// Throws std::runtime_error on GL failure.
Image renderImage(const MeshRenderer& renderer, const FieldRenderer* field, const Camera& camera,
                  const DrawOptions& options, int width, int height);

}  // namespace quadcage::viewer
