#pragma once
// The merge selection overlay (EditData.h selectionPoints): each selected singularity as
// its valence disc inside a ring of the selection colour, drawn after the scene.
#include <Eigen/Core>

#include "EditData.h"
#include "OverlayGL.h"
#include "Shader.h"

namespace quadcage::viewer {

class SelectionRenderer {
 public:
  SelectionRenderer();  // needs a current GL 3.3 context
  SelectionRenderer(const SelectionRenderer&) = delete;
  SelectionRenderer& operator=(const SelectionRenderer&) = delete;

  // lift: world units toward the eye (above the cage's discs).
  void upload(const SelectionPoints& points, float lift);
  void clear();
  bool empty() const { return ring_.count() == 0; }
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int height) const;

 private:
  Shader points_;
  PointBatch ring_, centre_;
  float lift_ = 0;
};

}  // namespace quadcage::viewer
