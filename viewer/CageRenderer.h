#pragma once
// GPU side of the quad cage (CageData.h). Cage over the surface: the cage's edges as
// thick screen-space lines in style::kCageEdgeRGB8 over whatever surface is shown
// (the input mesh, or the subdivided cage when a subdivision is uploaded), lifted
// toward the eye so the chords the edges make through curved parts stay visible.
// Cage alone: the cage's faces shaded flat with its own edges (or, with a subdivision
// uploaded, the subdivided cage in the display shading, with its own wireframe when the
// display's wireframe is on); the input is not drawn. Both: irregular vertices as discs / squares in the singularity
// colours of their valence, and input triangles near extraction defects unlit orange.
#include <Eigen/Core>
#include <vector>

#include "CageData.h"
#include "GL.h"
#include "MeshRenderer.h"
#include "OverlayGL.h"
#include "RenderData.h"
#include "Shader.h"

namespace quadcage::viewer {

class CageRenderer {
 public:
  CageRenderer();  // needs a current GL 3.3 context; throws std::runtime_error
  ~CageRenderer();
  CageRenderer(const CageRenderer&) = delete;
  CageRenderer& operator=(const CageRenderer&) = delete;

  // A new cage (drops the subdivision of the previous one). defects: 9 floats per
  // triangle (RemeshOutput::defects).
  void upload(const CageDrawData& data, const std::vector<float>& defects);
  // The subdivided cage (SubdivisionPreview's RenderData) shown in place of the cage's
  // faces; clearSubdivision goes back to the cage itself.
  void uploadSubdivision(const RenderData& surface);
  void clearSubdivision();
  void clear();
  bool empty() const { return !hasCage_; }
  bool subdivided() const { return subdivided_; }

  // True when this draws the surface and the input mesh must not be drawn: cage alone,
  // or cage over the subdivided cage.
  bool replacesInput(const DrawOptions& options) const;

  // Into the bound framebuffer over a width x height viewport, after the input mesh.
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
            const DrawOptions& options) const;

 private:
  MeshRenderer faces_;
  MeshRenderer subdivision_;
  Shader thick_;
  Shader points_;
  Shader unlit_;
  LineBatch edges_;
  PointBatch irregular_;
  GLuint defectVao_ = 0, defectBuffer_ = 0;
  GLsizei defectVertices_ = 0;
  float meanEdge_ = 0;
  bool hasCage_ = false;
  bool subdivided_ = false;
};

}  // namespace quadcage::viewer
