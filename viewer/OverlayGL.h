#pragma once
// The GL pieces the overlays share (FieldRenderer, CageRenderer): thick screen-space
// lines (GL core has no wide lines: each segment is a quad expanded in the vertex
// shader, uWidth pixels wide with square caps) and round / square point sprites, both
// lifted toward the eye by uLift world units so they win the depth test against the
// surface they lie on.
//
// Layouts: OverlayData.h (segments a, b, rgb, width factor; points xyz, rgb, shape).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "GL.h"
#include "OverlayData.h"
#include "Shader.h"

namespace quadcage::viewer {

// Uniforms: uView, uProjection, uViewport (vec2, pixels), uWidth (pixels), uLift.
Shader makeThickLineShader();
// Uniforms: uView, uProjection, uLift, uSize (pixels). Needs GL_PROGRAM_POINT_SIZE.
Shader makePointShader();
// Unlit triangles in one colour. Uniforms: uView, uProjection, uLift, uColour (vec3);
// attribute 0 the position.
Shader makeUnlitTriangleShader();
// Uses the program and sets uView, uProjection and uViewport.
void useThickLineShader(const Shader& shader, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                        int width, int height);

// A set of segments on the GPU; segment s owns indices [6 s, 6 s + 6).
class LineBatch {
 public:
  LineBatch();  // needs a current GL 3.3 context
  ~LineBatch();
  LineBatch(const LineBatch&) = delete;
  LineBatch& operator=(const LineBatch&) = delete;

  void upload(const std::vector<float>& segments);
  void clear() { indexCount_ = 0; }
  size_t segments() const { return static_cast<size_t>(indexCount_) / 6; }
  // With the thick-line program in use (useThickLineShader): sets uWidth and uLift,
  // draws segments [first, first + count) (clamped).
  void draw(const Shader& thick, float widthPixels, float lift, size_t first = 0,
            size_t count = static_cast<size_t>(-1)) const;

 private:
  GLuint vao_ = 0, vertices_ = 0, indices_ = 0;
  GLsizei indexCount_ = 0;
};

// A set of point sprites on the GPU.
class PointBatch {
 public:
  PointBatch();  // needs a current GL 3.3 context
  ~PointBatch();
  PointBatch(const PointBatch&) = delete;
  PointBatch& operator=(const PointBatch&) = delete;

  void upload(const std::vector<float>& points);
  void clear() { count_ = 0; }
  size_t count() const { return static_cast<size_t>(count_); }
  // Uses the point program, sets its uniforms and draws every point.
  void draw(const Shader& points, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, float sizePixels,
            float lift) const;

 private:
  GLuint vao_ = 0, buffer_ = 0;
  GLsizei count_ = 0;
};

}  // namespace quadcage::viewer
