#pragma once
// One frame of the 3D view: background, mesh, optional wireframe, seen by the camera.
#include "Camera.h"
#include "MeshRenderer.h"
#include "Screenshot.h"

namespace quadcage::viewer {

// Into the currently bound framebuffer, over a width x height viewport.
void drawScene(const MeshRenderer& renderer, const Camera& camera, const DrawOptions& options, int width,
               int height);

// Off-screen at exactly width x height (any window size, hidden or not), read back.
// Throws std::runtime_error on GL failure.
Image renderImage(const MeshRenderer& renderer, const Camera& camera, const DrawOptions& options, int width,
                  int height);

}  // namespace quadcage::viewer
