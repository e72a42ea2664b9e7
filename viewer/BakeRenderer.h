#pragma once
// GPU side of a baked map on its cage (BakeData.h): the cage's fan triangles with the
// map's PNG as a texture (linear + mip-maps: the bake's gutters keep tiles from
// bleeding), lightly lit so the colours stay readable, and the colour map's bar in the
// bottom-right corner (the numbers of its range are the panel's, and stdout's in
// screenshot mode).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "BakeData.h"
#include "GL.h"
#include "MeshRenderer.h"
#include "Shader.h"

namespace quadcage::viewer {

// The legend bar's place in a width x height image, in pixels from the top left.
struct LegendRect {
  int x = 0, y = 0, width = 0, height = 0;
};
LegendRect legendRect(int width, int height);

class BakeRenderer {
 public:
  BakeRenderer();  // needs a current GL 3.3 context; throws std::runtime_error
  ~BakeRenderer();
  BakeRenderer(const BakeRenderer&) = delete;
  BakeRenderer& operator=(const BakeRenderer&) = delete;

  void upload(const BakeDrawData& data);
  // The map shown: its texture and the legend's colours (lo to hi).
  void setMap(const MapTexture& texture, const std::vector<std::array<uint8_t, 3>>& legend);
  bool empty() const { return corners_ == 0 || !hasTexture_; }

  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
            const DrawOptions& options) const;

 private:
  Shader textured_;
  Shader legend_;
  GLuint vao_ = 0, positions_ = 0, normals_ = 0, uvs_ = 0, texture_ = 0;
  GLuint legendVao_ = 0, legendBuffer_ = 0;
  GLsizei corners_ = 0;
  bool hasTexture_ = false;
  std::vector<std::array<uint8_t, 3>> legendColours_;
};

}  // namespace quadcage::viewer
