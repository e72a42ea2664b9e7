#pragma once
// GPU side of the cross-field overlay (FieldData.h): crosses and feature edges as thin
// and the cut graph as thick screen-space lines (OverlayGL.h: each segment a quad
// expanded in the vertex shader, GL core has no wide lines), singularities as round
// (interior) or square (boundary) point sprites. Everything is lifted a little toward the eye so it
// wins the depth test against the surface it lies on.
#include <Eigen/Core>
#include <vector>

#include "FieldData.h"
#include "GL.h"
#include "MeshRenderer.h"
#include "OverlayGL.h"
#include "Shader.h"

namespace quadcage::viewer {

class FieldRenderer {
 public:
  FieldRenderer();  // needs a current GL 3.3 context; throws std::runtime_error
  ~FieldRenderer();
  FieldRenderer(const FieldRenderer&) = delete;
  FieldRenderer& operator=(const FieldRenderer&) = delete;

  void upload(const FieldDrawData& data);
  void clear();
  bool empty() const { return !hasData_; }

  // Into the bound framebuffer over a width x height viewport, after the mesh.
  // focusDistance: from the eye to the point it looks at; picks the crosses' level of
  // detail so neighbouring crosses stay a few pixels apart.
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
            float focusDistance, const DrawOptions& options) const;
  // The level drawn at this scale: the finest whose spacing covers minSpacingPixels.
  const CrossLevel* crossLevel(float pixelsPerWorld, float minSpacingPixels) const;

 private:
  Shader thick_;
  Shader points_;
  LineBatch crosses_, cut_, features_;
  std::vector<CrossLevel> crossLevels_;
  PointBatch singularities_;
  float meanEdge_ = 0;
  bool hasData_ = false;
};

}  // namespace quadcage::viewer
