#pragma once
// Closest points on a triangle mesh (CGAL AABB tree). The CGAL side is compiled apart
// (quadcage_core_cgal: CGAL adds -frounding-math); this header keeps CGAL out.
#include <memory>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct ClosestPoint {
  Vec3 point{0, 0, 0};
  int face = -1;  // face of the mesh; -1: no answer (a mesh without area)
  double squaredDistance = 0;
};

class SurfaceProjector {
 public:
  // Zero-area faces are left out: they are never an answer.
  explicit SurfaceProjector(const TriMesh& mesh);
  ~SurfaceProjector();
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  bool empty() const;
  // Thread-safe. The hint (a previous answer near p) only speeds the search up; the
  // face among equidistant ones may depend on it, so pass hints in a fixed order.
  ClosestPoint closest(const Vec3& p) const;
  ClosestPoint closest(const Vec3& p, const ClosestPoint& hint) const;
  double boundingBoxDiagonal() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
