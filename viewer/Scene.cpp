#include "Scene.h"

#include "Offscreen.h"

namespace quadcage::viewer {

void drawScene(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
               const CageRenderer* cage, const Camera& camera, const DrawOptions& options, int width, int height,
               const BakeRenderer* bake) {
  glViewport(0, 0, width, height);
  clearToBackground();
  const float aspect = height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f;
  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f projection = camera.projection(aspect);
  if (!cage || !cage->replacesInput(options)) {
    const bool map = param && !param->empty() && options.paramMap && !renderer.empty();
    const bool baked = bake && !bake->empty() && options.bakeMap;
    if (map) param->draw(view, projection, width, height, options);
    if (baked) bake->draw(view, projection, width, height, options);
    renderer.draw(view, projection, options, !map && !baked);
    if (field && !renderer.empty())
      field->draw(view, projection, width, height, (camera.eye() - camera.target()).norm(), options);
  }
  if (cage) cage->draw(view, projection, width, height, options);
}

Image renderImage(const MeshRenderer& renderer, const FieldRenderer* field, const ParamRenderer* param,
                  const CageRenderer* cage, const Camera& camera, const DrawOptions& options, int width, int height,
                  const BakeRenderer* bake) {
  Offscreen target(width, height);
  target.bindForDrawing();
  drawScene(renderer, field, param, cage, camera, options, width, height, bake);
  target.resolve();
  Image image = readPixels(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return image;
}

}  // namespace quadcage::viewer
