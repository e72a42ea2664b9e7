#pragma once
// GPU buffers for one mesh (RenderData) and the draw calls: filled surface with flat
// or smooth shading, and an optional wireframe overlay of the mesh's real edges.
#include <Eigen/Core>
#include <cstddef>

#include "GL.h"
#include "RenderData.h"
#include "Shader.h"

namespace quadcage::viewer {

enum class Shading { Flat, Smooth };

// How the integer-grid map is drawn on the surface (ParamRenderer).
enum class ParamStyle { Lines, Checker, Both };

// How the quad cage of the Remesh action is drawn (CageRenderer), when the scene has one:
// not at all (the input triangle mesh alone), its edges over the surface, or by itself.
enum class CageMode { Hidden, Over, Alone };

struct DrawOptions {
  Shading shading = Shading::Smooth;
  bool wireframe = false;
  // Cross-field overlay (FieldRenderer), drawn when the scene has one.
  bool crosses = true;
  bool singularities = true;
  bool cut = true;
  bool featureEdges = false;
  // Integer-grid map (ParamRenderer), drawn instead of the plain fill when the scene has one.
  bool paramMap = true;
  ParamStyle paramStyle = ParamStyle::Lines;
  // Quad cage (CageRenderer), drawn when the scene has one.
  CageMode cage = CageMode::Over;
  bool cageIrregular = true;  // irregular vertices as points coloured by valence
  bool cageDefects = true;    // input triangles near extraction defects in orange
  // Baked map (BakeRenderer), drawn instead of the plain fill when the scene has one.
  bool bakeMap = true;
  bool bakeLegend = true;     // the colour map's bar in the bottom-right corner
};

class MeshRenderer {
 public:
  MeshRenderer();  // needs a current GL 3.3 context; throws std::runtime_error
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  void upload(const RenderData& data);
  void clear();
  bool empty() const { return triangleIndexCount_ == 0; }

  // Draws into the currently bound framebuffer (viewport already set).
  // fill = false draws only the wireframe (when ParamRenderer has drawn the surface).
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const DrawOptions& options,
            bool fill = true) const;

 private:
  Shader surface_;
  Shader lines_;
  GLuint vao_ = 0;
  GLuint positionBuffer_ = 0;
  GLuint normalBuffer_ = 0;
  GLuint triangleBuffer_ = 0;
  GLuint edgeVao_ = 0;
  GLuint edgeBuffer_ = 0;
  GLsizei triangleIndexCount_ = 0;
  GLsizei edgeIndexCount_ = 0;
};

// Clears the bound framebuffer to the background colour (viewer/Style.h) and depth.
void clearToBackground();

}  // namespace quadcage::viewer
