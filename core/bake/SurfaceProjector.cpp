#include "bake/SurfaceProjector.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <vector>

namespace quadcage {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point toPoint(const Vec3& p) { return Point(p[0], p[1], p[2]); }
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> faceOf;  // triangle -> mesh face
  Tree tree;
  double diagonal = 0;

  ClosestPoint answer(const Tree::Point_and_primitive_id& pp, const Point& q) const {
    ClosestPoint c;
    c.point = Vec3(pp.first.x(), pp.first.y(), pp.first.z());
    c.face = faceOf[static_cast<size_t>(pp.second - triangles.begin())];
    c.squaredDistance = CGAL::squared_distance(q, pp.first);
    return c;
  }
};

SurfaceProjector::SurfaceProjector(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    Triangle t(toPoint(mesh.point(h.from())), toPoint(mesh.point(h.to())), toPoint(mesh.point(h.next().to())));
    if (!(t.squared_area() > 0)) continue;
    impl_->triangles.push_back(t);
    impl_->faceOf.push_back(f.idx());
  }
  if (impl_->triangles.empty()) return;
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  // Build now: the lazy build on the first query would race between threads.
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  CGAL::Bbox_3 box = impl_->tree.bbox();
  impl_->diagonal = std::sqrt(std::pow(box.xmax() - box.xmin(), 2) + std::pow(box.ymax() - box.ymin(), 2) +
                              std::pow(box.zmax() - box.zmin(), 2));
}

SurfaceProjector::~SurfaceProjector() = default;

bool SurfaceProjector::empty() const { return impl_->triangles.empty(); }

double SurfaceProjector::boundingBoxDiagonal() const { return impl_->diagonal; }

ClosestPoint SurfaceProjector::closest(const Vec3& p) const {
  if (empty()) return {};
  Point q = toPoint(p);
  return impl_->answer(impl_->tree.closest_point_and_primitive(q), q);
}

ClosestPoint SurfaceProjector::closest(const Vec3& p, const ClosestPoint& hint) const {
  if (empty() || hint.face < 0) return closest(p);
  Point q = toPoint(p);
  // The hint's primitive: any triangle index will do for CGAL, as long as the point
  // lies on it; find it by face (faceOf is sorted, faces were visited in order).
  auto it = std::lower_bound(impl_->faceOf.begin(), impl_->faceOf.end(), hint.face);
  if (it == impl_->faceOf.end() || *it != hint.face) return closest(p);
  Iterator primitive = impl_->triangles.begin() + (it - impl_->faceOf.begin());
  Tree::Point_and_primitive_id h(toPoint(hint.point), primitive);
  return impl_->answer(impl_->tree.closest_point_and_primitive(q, h), q);
}

}  // namespace quadcage
