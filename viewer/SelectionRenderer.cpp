#include "SelectionRenderer.h"

#include <algorithm>

namespace quadcage::viewer {

SelectionRenderer::SelectionRenderer() : points_(makePointShader()) {}

void SelectionRenderer::upload(const SelectionPoints& points, float lift) {
  ring_.upload(points.ring);
  centre_.upload(points.centre);
  lift_ = lift;
}

void SelectionRenderer::clear() {
  ring_.clear();
  centre_.clear();
}

void SelectionRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int height) const {
  if (empty() || height <= 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  // The cage's discs are clamp(h / 70, 6, 14) px: the ring 2.6 times that, the valence disc
  // on top at the same size, so the selection reads as a lime ring (4 px at 768 px height).
  const float disc = std::clamp(static_cast<float>(height) / 70.0f, 6.0f, 14.0f);
  ring_.draw(points_, view, projection, 2.6f * disc, lift_);
  centre_.draw(points_, view, projection, disc, lift_);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
