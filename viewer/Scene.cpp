#include "Scene.h"

#include "Offscreen.h"

namespace quadcage::viewer {

void drawScene(const MeshRenderer& renderer, const Camera& camera, const DrawOptions& options, int width,
               int height) {
  glViewport(0, 0, width, height);
  clearToBackground();
  const float aspect = height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f;
  renderer.draw(camera.view(), camera.projection(aspect), options);
}

Image renderImage(const MeshRenderer& renderer, const Camera& camera, const DrawOptions& options, int width,
                  int height) {
  Offscreen target(width, height);
  target.bindForDrawing();
  drawScene(renderer, camera, options, width, height);
  target.resolve();
  Image image = readPixels(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return image;
}

}  // namespace quadcage::viewer
