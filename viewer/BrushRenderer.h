#pragma once
// The brush overlay (BrushData.h): the stroke being drawn as a thick line on the
// surface and its region as a translucent tint, drawn after the scene.
#include <Eigen/Core>
#include <vector>

#include "GL.h"
#include "OverlayGL.h"
#include "Shader.h"

namespace quadcage::viewer {

class BrushRenderer {
 public:
  BrushRenderer();  // needs a current GL 3.3 context
  ~BrushRenderer();
  BrushRenderer(const BrushRenderer&) = delete;
  BrushRenderer& operator=(const BrushRenderer&) = delete;

  // segments: strokeSegments; region: regionTriangles; lift: world units toward the eye.
  void upload(const std::vector<float>& segments, const std::vector<float>& region, float lift);
  void clear();
  bool empty() const { return stroke_.segments() == 0 && regionVertices_ == 0; }
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height) const;

 private:
  Shader thick_, unlit_;
  LineBatch stroke_;
  GLuint vao_ = 0, buffer_ = 0;
  GLsizei regionVertices_ = 0;
  float lift_ = 0;
};

}  // namespace quadcage::viewer
