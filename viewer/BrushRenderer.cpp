#include "BrushRenderer.h"

#include <algorithm>

#include "Style.h"

namespace quadcage::viewer {

BrushRenderer::BrushRenderer() : thick_(makeThickLineShader()), unlit_(makeUnlitTriangleShader()) {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &buffer_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

BrushRenderer::~BrushRenderer() {
  glDeleteBuffers(1, &buffer_);
  glDeleteVertexArrays(1, &vao_);
}

void BrushRenderer::upload(const std::vector<float>& segments, const std::vector<float>& region, float lift) {
  stroke_.upload(segments);
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(region.size() * sizeof(float)), region.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  regionVertices_ = static_cast<GLsizei>(region.size() / 3);
  lift_ = lift;
}

void BrushRenderer::clear() {
  stroke_.clear();
  regionVertices_ = 0;
}

void BrushRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height) const {
  if (empty() || width <= 0 || height <= 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  if (regionVertices_ > 0) {
    // The unlit program writes alpha 1: a constant blend alpha tints without a new shader.
    glEnable(GL_BLEND);
    glBlendColor(0, 0, 0, style::kBrushRegionAlpha);
    glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    glDepthMask(GL_FALSE);
    unlit_.use();
    unlit_.set("uView", view);
    unlit_.set("uProjection", projection);
    unlit_.set("uLift", lift_);
    unlit_.set("uColour", Eigen::Vector3f(style::kBrushRegion[0], style::kBrushRegion[1], style::kBrushRegion[2]));
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, regionVertices_);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  }
  useThickLineShader(thick_, view, projection, width, height);
  // Above the cage edges (lifted 0.15 mean edge lengths): lift_ is 0.05 target edges.
  stroke_.draw(thick_, std::max(3.0f, static_cast<float>(height) / 250.0f), 8.0f * lift_);
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace quadcage::viewer
