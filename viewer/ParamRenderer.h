#pragma once
// GPU side of the integer-grid map (ParamData.h): the surface drawn from unshared
// per-corner vertices with the uv as an attribute; the fragment shader draws the
// integer grid on it: a checkerboard of two light tones per unit cell and / or dark
// anti-aliased lines at integer u and v of constant screen width (the future quad
// edges). Flipped and degenerate triangles are flat, unlit, in their style colours.
#include <Eigen/Core>

#include "GL.h"
#include "MeshRenderer.h"
#include "ParamData.h"
#include "Shader.h"

namespace quadcage::viewer {

class ParamRenderer {
 public:
  ParamRenderer();  // needs a current GL 3.3 context; throws std::runtime_error
  ~ParamRenderer();
  ParamRenderer(const ParamRenderer&) = delete;
  ParamRenderer& operator=(const ParamRenderer&) = delete;

  void upload(const ParamDrawData& data);
  void clear();
  bool empty() const { return cornerCount_ == 0; }

  // The surface with the grid, into the bound framebuffer over a width x height
  // viewport, in place of MeshRenderer's fill (same depth offset, same lights).
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
            const DrawOptions& options) const;

 private:
  Shader shader_;
  GLuint vao_ = 0;
  GLuint buffers_[4] = {0, 0, 0, 0};  // positions, normals, uvs, flags
  GLsizei cornerCount_ = 0;
};

}  // namespace quadcage::viewer
