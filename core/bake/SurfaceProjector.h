#pragma once
// Closest points on a triangle mesh (CGAL AABB tree). The CGAL side is compiled apart
// (quadcage_core_cgal: CGAL adds -frounding-math); this header keeps CGAL out.
#include <memory>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct ClosestPoint {
  Vec3 point{0, 0, 0};
  int face = -1;  // face of the mesh; -1: no answer (a mesh without area)
  double squaredDistance = 0;
};

// The faces near one batch of queries (a tile of texels, see MapBaker): every face
// whose triangle meets the box [lo, hi] grown by `radius`, gathered once from the tree.
struct NearbyFaces {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  double radius = 0;
  std::vector<int> triangles;  // the projector's triangles, increasing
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

  NearbyFaces nearbyFaces(const Vec3& lo, const Vec3& hi, double radius) const;
  // The same answer as closest(p, hint) up to the choice among equidistant faces:
  // from `nearby` by brute force when that is certain (p inside its box and the
  // hint's face within `radius` of p: every closer face then meets the grown box),
  // else from the tree. A brute force over a few dozen bounding boxes is ~4x cheaper
  // than CGAL's traversal from the root.
  ClosestPoint closest(const Vec3& p, const ClosestPoint& hint, const NearbyFaces& nearby) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
