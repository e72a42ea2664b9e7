#include "FieldRenderer.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace quadcage::viewer {

FieldRenderer::FieldRenderer() : thick_(makeThickLineShader()), points_(makePointShader()) {}

FieldRenderer::~FieldRenderer() = default;

void FieldRenderer::upload(const FieldDrawData& data) {
  crosses_.upload(data.crosses);
  crossLevels_ = data.crossLevels;
  cut_.upload(data.cut);
  features_.upload(data.featureEdges);
  singularities_.upload(data.singularities);
  meanEdge_ = data.meanEdgeLength;
  hasData_ = true;
}

void FieldRenderer::clear() {
  crosses_.clear();
  cut_.clear();
  features_.clear();
  singularities_.clear();
  hasData_ = false;
}

const CrossLevel* FieldRenderer::crossLevel(float pixelsPerWorld, float minSpacingPixels) const {
  if (crossLevels_.empty()) return nullptr;
  for (const CrossLevel& level : crossLevels_)
    if (level.spacing * pixelsPerWorld >= minSpacingPixels) return &level;
  return &crossLevels_.back();
}

void FieldRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                         float focusDistance, const DrawOptions& options) const {
  if (!hasData_ || width <= 0 || height <= 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  // Sizes follow the image height so a 320x240 test image and a 4K screenshot look alike.
  const float h = static_cast<float>(height);
  const float thin = std::max(1.0f, h / 600.0f);
  const float thick = std::max(2.5f, h / 220.0f);
  const float pointSize = std::clamp(h / 55.0f, 7.0f, 18.0f);

  useThickLineShader(thick_, view, projection, width, height);
  if (options.crosses) {
    // World units to pixels at the distance the camera looks at (projection(1, 1) is
    // 1 / tan(fov_y / 2) for the perspective of Camera).
    const float pixelsPerWorld = 0.5f * h * projection(1, 1) / std::max(focusDistance, 1e-12f);
    if (const CrossLevel* level = crossLevel(pixelsPerWorld, std::max(11.0f, h / 60.0f)))
      crosses_.draw(thick_, thin, 0.02f * meanEdge_, level->firstSegment, level->segments);
  }
  if (options.featureEdges) features_.draw(thick_, thin * 1.5f, 0.15f * meanEdge_);
  if (options.cut) cut_.draw(thick_, thick, 0.3f * meanEdge_);

  if (options.singularities) singularities_.draw(points_, view, projection, pointSize, 0.8f * meanEdge_);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
