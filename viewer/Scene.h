#pragma once
// One frame of the 3D view: background, mesh (plain, or with the integer-grid map on
// it), optional wireframe, optional cross-field overlay (crosses, cut graph,
// singularities), optional quad cage (over the surface or alone), seen by the camera.
#include "Camera.h"
#include "BakeRenderer.h"
#include "CageRenderer.h"
#include "FieldRenderer.h"
#include "MeshRenderer.h"
#include "ParamRenderer.h"
#include "Screenshot.h"

namespace quadcage::viewer {

// Into the currently bound framebuffer, over a width x height viewport. field, param
// and cage may be null (no overlay, no map, no cage); empty ones draw nothing. The map
// replaces the mesh's fill while options.paramMap is set (it is the same triangle
// mesh), and a baked map replaces it while options.bakeMap is set (the bake's own
// cage; the mesh's wireframe is still drawn over it). A cage drawn alone, or over its own subdivision, replaces the mesh and its
// overlays (CageRenderer::replacesInput).
void drawScene(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
               const CageRenderer* cage, const Camera& camera, const DrawOptions& options, int width, int height,
               const BakeRenderer* bake = nullptr);

// Off-screen at exactly width x height (any window size, hidden or not), read back.
// Throws std::runtime_error on GL failure.
Image renderImage(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
                  const CageRenderer* cage, const Camera& camera, const DrawOptions& options, int width, int height,
                  const BakeRenderer* bake = nullptr);

}  // namespace quadcage::viewer
