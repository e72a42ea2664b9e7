#include "bake/SurfaceProjector.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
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

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5):
// exactly a vertex or a point of an edge's line in the vertex and edge regions.
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> faceOf;  // triangle -> mesh face
  Tree tree;
  double diagonal = 0;
  // For the brute force: corners and bounding box per triangle.
  std::vector<std::array<Vec3, 3>> corners;
  std::vector<std::array<Vec3, 2>> boxes;

  int triangleOfFace(int face) const {
    auto it = std::lower_bound(faceOf.begin(), faceOf.end(), face);
    return it == faceOf.end() || *it != face ? -1 : static_cast<int>(it - faceOf.begin());
  }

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
    const Vec3 a = mesh.point(h.from()), b = mesh.point(h.to()), c = mesh.point(h.next().to());
    impl_->corners.push_back({a, b, c});
    Vec3 lo = a, hi = a;
    lo.minimize(b);
    lo.minimize(c);
    hi.maximize(b);
    hi.maximize(c);
    impl_->boxes.push_back({lo, hi});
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

NearbyFaces SurfaceProjector::nearbyFaces(const Vec3& lo, const Vec3& hi, double radius) const {
  NearbyFaces n;
  n.lo = lo;
  n.hi = hi;
  n.radius = radius;
  if (empty()) return n;
  const CGAL::Bbox_3 box(lo[0] - radius, lo[1] - radius, lo[2] - radius, hi[0] + radius, hi[1] + radius, hi[2] + radius);
  std::vector<Iterator> hits;
  impl_->tree.all_intersected_primitives(box, std::back_inserter(hits));
  n.triangles.reserve(hits.size());
  for (Iterator it : hits) n.triangles.push_back(static_cast<int>(it - impl_->triangles.begin()));
  std::sort(n.triangles.begin(), n.triangles.end());
  return n;
}

ClosestPoint SurfaceProjector::closest(const Vec3& p, const ClosestPoint& hint, const NearbyFaces& nearby) const {
  if (empty() || hint.face < 0) return closest(p);
  const int start = impl_->triangleOfFace(hint.face);
  bool inside = start >= 0;
  for (int k = 0; k < 3 && inside; ++k) inside = p[k] >= nearby.lo[k] && p[k] <= nearby.hi[k];
  if (!inside) return closest(p, hint);
  const auto& t0 = impl_->corners[static_cast<size_t>(start)];
  Vec3 best = closestOnTriangle(p, t0[0], t0[1], t0[2]);
  double bestSquared = (p - best).sqrnorm();
  if (!(bestSquared <= nearby.radius * nearby.radius)) return closest(p, hint);
  int bestTriangle = start;
  for (int t : nearby.triangles) {
    const auto& box = impl_->boxes[static_cast<size_t>(t)];
    double boxSquared = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = p[k] < box[0][k] ? box[0][k] - p[k] : p[k] > box[1][k] ? p[k] - box[1][k] : 0.0;
      boxSquared += d * d;
    }
    if (boxSquared >= bestSquared) continue;
    const auto& c = impl_->corners[static_cast<size_t>(t)];
    const Vec3 q = closestOnTriangle(p, c[0], c[1], c[2]);
    const double squared = (p - q).sqrnorm();
    if (squared < bestSquared) {
      bestSquared = squared;
      best = q;
      bestTriangle = t;
    }
  }
  ClosestPoint answer;
  answer.point = best;
  answer.face = impl_->faceOf[static_cast<size_t>(bestTriangle)];
  answer.squaredDistance = bestSquared;
  return answer;
}

}  // namespace quadcage
