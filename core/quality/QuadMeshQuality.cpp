#include "quality/QuadMeshQuality.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <omp.h>
#include <random>
#include <vector>

#include "mesh/SoupAnalysis.h"

namespace quadcage {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr double kDegrees = 180.0 / M_PI;

// Counted on the halfedge structure rather than through validateSoup: that one
// triangulates polygons first, and a quad's diagonal can coincide with another face's
// diagonal (two quads sharing two edges at a valence-2 vertex), which it would take for
// a non-manifold edge.
template <class Mesh>
MeshTopology topologyOf(const Mesh& mesh) {
  MeshTopology t;
  std::vector<int> faceComponent(mesh.n_faces(), -1);
  std::vector<int> stack;
  for (auto seed : mesh.faces()) {
    if (faceComponent[seed.idx()] >= 0) continue;
    faceComponent[seed.idx()] = t.components;
    stack.assign(1, seed.idx());
    while (!stack.empty()) {
      auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(stack.back())), mesh);
      stack.pop_back();
      for (auto h : f.halfedges()) {
        auto g = h.opp().face();
        if (g.is_valid() && faceComponent[g.idx()] < 0) {
          faceComponent[g.idx()] = t.components;
          stack.push_back(g.idx());
        }
      }
    }
    ++t.components;
  }
  std::vector<int> chi(static_cast<size_t>(t.components), 0), loops(static_cast<size_t>(t.components), 0);
  for (auto f : mesh.faces()) {
    ++t.faces;
    ++chi[faceComponent[f.idx()]];
  }
  for (auto v : mesh.vertices()) {
    int component = -1;
    for (auto f : v.faces()) {
      component = faceComponent[f.idx()];
      break;
    }
    if (component < 0) continue;  // isolated: not part of the surface
    ++t.vertices;
    ++chi[component];
    // OpenMesh's test: more than one outgoing boundary halfedge is a bow-tie.
    if (!mesh.is_manifold(v)) t.manifold = false;
  }
  for (auto e : mesh.edges()) {
    auto h = e.h0().is_boundary() ? e.h1() : e.h0();
    if (h.is_boundary()) {  // no face on either side: a dangling edge
      t.manifold = false;
      continue;
    }
    ++t.edges;
    --chi[faceComponent[h.face().idx()]];
  }
  // Boundary loops: cycles of boundary halfedges.
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[h.idx()] || !h.opp().face().is_valid()) continue;
    ++t.boundaryLoops;
    ++loops[faceComponent[h.opp().face().idx()]];
    for (auto g = h; !seen[g.idx()]; g = g.next()) seen[g.idx()] = 1;
  }
  t.eulerCharacteristic = t.vertices - t.edges + t.faces;
  t.genus = t.manifold ? 0 : -1;
  for (int c = 0; c < t.components && t.genus >= 0; ++c) {
    int twiceGenus = 2 - chi[c] - loops[c];
    t.genus = twiceGenus >= 0 && twiceGenus % 2 == 0 ? t.genus + twiceGenus / 2 : -1;
  }
  return t;
}

// Value at fraction q of the sorted values (the convention of MapQuality's p95).
double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  size_t k = std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

Vec3 newellNormal(const PolyMesh& mesh, OpenMesh::SmartFaceHandle f) {
  Vec3 n(0, 0, 0);
  for (auto h : f.halfedges()) {
    const Vec3 &a = mesh.point(h.from()), &b = mesh.point(h.to());
    n += Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
  }
  return n;
}

void measureQuads(const PolyMesh& mesh, QuadMeshQuality& q) {
  std::vector<double> deviations;
  double jacobianSum = 0;
  int quads = 0;
  q.scaledJacobianMin = std::numeric_limits<double>::max();
  for (auto f : mesh.faces()) {
    if (f.valence() != 4) continue;
    ++quads;
    Vec3 n = newellNormal(mesh, f);
    double nl = n.norm();
    if (nl > 0) n /= nl;
    double jacobian = std::numeric_limits<double>::max();
    bool degenerate = false;
    for (auto h : f.halfedges()) {  // corner at to(h)
      const Vec3& p = mesh.point(h.to());
      Vec3 e1 = mesh.point(h.next().to()) - p, e2 = mesh.point(h.from()) - p;
      double l1 = e1.norm(), l2 = e2.norm();
      // A zero-length edge leaves the corner without an angle: count it as 0 degrees.
      double angle = l1 > 0 && l2 > 0 ? std::atan2(cross(e1, e2).norm(), dot(e1, e2)) * kDegrees : 0.0;
      deviations.push_back(std::fabs(angle - 90.0));
      degenerate = degenerate || angle < 10.0 || angle > 170.0;
      jacobian = std::min(jacobian, l1 > 0 && l2 > 0 && nl > 0 ? dot(cross(e1, e2), n) / (l1 * l2) : 0.0);
    }
    if (degenerate) ++q.nearDegenerateQuads;
    jacobianSum += jacobian;
    q.quadScaledJacobians.push_back(jacobian);
    q.scaledJacobianMin = std::min(q.scaledJacobianMin, jacobian);
  }
  if (quads == 0) {
    q.scaledJacobianMin = 0;
    return;
  }
  q.scaledJacobianMean = jacobianSum / quads;
  double sum = 0;
  for (double d : deviations) {
    sum += d;
    q.angleDeviationMax = std::max(q.angleDeviationMax, d);
  }
  q.angleDeviationMean = sum / static_cast<double>(deviations.size());
  q.cornerAngleDeviations = deviations;
  q.angleDeviationP95 = quantile(std::move(deviations), 0.95);
}

void measureValences(const PolyMesh& mesh, QuadMeshQuality& q) {
  for (auto v : mesh.vertices()) {
    int valence = static_cast<int>(v.valence());
    if (valence == 0) continue;  // isolated
    if (v.is_boundary()) {
      ++q.valenceHistogramBoundary[valence];
      if (valence != 3) ++q.irregularBoundaryVertices;
    } else {
      ++q.valenceHistogramInterior[valence];
      if (valence != 4) ++q.irregularVertices;
    }
  }
}

void measureEdgeLengths(const PolyMesh& mesh, QuadMeshQuality& q) {
  std::vector<double> lengths;
  lengths.reserve(mesh.n_edges());
  for (auto e : mesh.edges()) lengths.push_back(mesh.calc_edge_length(e));
  if (lengths.empty()) return;
  double sum = 0;
  for (double l : lengths) sum += l;
  double mean = sum / static_cast<double>(lengths.size());
  if (!(mean > 0)) return;
  double var = 0;
  for (double l : lengths) var += (l - mean) * (l - mean);
  q.edgeLengthRelativeStd = std::sqrt(var / static_cast<double>(lengths.size())) / mean;
  auto [lo, hi] = std::minmax_element(lengths.begin(), lengths.end());
  q.edgeLengthMinRatio = *lo / mean;
  q.edgeLengthMaxRatio = *hi / mean;
}

// A surface as triangles (polygons split the way loading splits them), zero-area
// ones dropped: they add nothing to sampling, and the tree needs none.
template <class Mesh>
std::vector<Triangle> trianglesOf(const Mesh& mesh) {
  std::vector<std::array<double, 3>> positions(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    positions[v.idx()] = {p[0], p[1], p[2]};
  }
  std::vector<Triangle> out;
  std::vector<int64_t> polygon;
  for (auto f : mesh.faces()) {
    polygon.clear();
    for (auto v : f.vertices()) polygon.push_back(v.idx());
    for (const auto& t : triangulatePolygon(polygon, positions)) {
      auto point = [&](int k) {
        const auto& p = positions[static_cast<size_t>(t[k])];
        return Point(p[0], p[1], p[2]);
      };
      Triangle tri(point(0), point(1), point(2));
      if (tri.squared_area() > 0) out.push_back(tri);
    }
  }
  return out;
}

// A surface's point set for one-sided distances: every vertex on a face (where the
// largest distances tend to sit) and `count` area-weighted uniform points (fixed seed).
struct Samples {
  std::vector<Point> points;
  size_t vertices = 0;  // points[0, vertices) are the mesh vertices
};

template <class Mesh>
Samples samplePoints(const Mesh& mesh, const std::vector<Triangle>& triangles, int count, uint32_t seed) {
  Samples s;
  for (auto v : mesh.vertices()) {
    if (v.valence() == 0) continue;
    const Vec3& p = mesh.point(v);
    s.points.emplace_back(p[0], p[1], p[2]);
  }
  s.vertices = s.points.size();
  std::vector<double> cumulative;
  cumulative.reserve(triangles.size());
  double area = 0;
  for (const auto& t : triangles) cumulative.push_back(area += std::sqrt(t.squared_area()));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < count && area > 0; ++i) {
    double a = uniform(rng) * area;
    size_t k = std::min(triangles.size() - 1, static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), a) -
                                                                  cumulative.begin()));
    // sqrt makes the barycentric weights uniform over the triangle.
    double r1 = std::sqrt(uniform(rng)), r2 = uniform(rng);
    const Triangle& t = triangles[k];
    double w0 = 1 - r1, w1 = r1 * (1 - r2), w2 = r1 * r2;
    s.points.emplace_back(w0 * t[0].x() + w1 * t[1].x() + w2 * t[2].x(), w0 * t[0].y() + w1 * t[1].y() + w2 * t[2].y(),
                          w0 * t[0].z() + w1 * t[1].z() + w2 * t[2].z());
  }
  return s;
}

std::vector<size_t> identityOrder(size_t n) {
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  return order;
}

// Spreads the low 21 bits of v to every third bit (a 63-bit Morton code from three).
uint64_t spreadBits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The points' indices sorted by the Morton code of their position in the points'
// bounding box (ties by index): consecutive queries sit close in space. Samples are
// drawn triangle by random triangle, so in sampling order each query starts cold.
std::vector<size_t> mortonOrder(const std::vector<Point>& points) {
  std::vector<size_t> order = identityOrder(points.size());
  if (points.empty()) return order;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = points.front()[a];
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  std::vector<uint64_t> code(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      const double t = extent > 0 ? (points[i][a] - lo[a]) / extent : 0.0;
      c |= spreadBits(static_cast<uint64_t>(std::clamp(t, 0.0, 1.0) * 2097151.0)) << a;
    }
    code[i] = c;
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
  return order;
}

struct OneSided {
  double max = 0, rms = 0;
};

// max over every point; RMS over the area-weighted ones only (vertices would weight
// it towards dense regions). Each query writes its own slot and the reduction is
// serial: the same numbers with any number of threads.
OneSided distanceFromPoints(const Samples& samples, const Tree& tree, int threads, bool spatialOrder) {
  const std::vector<Point>& points = samples.points;
  std::vector<double> squared(points.size());
  const std::vector<size_t> order = spatialOrder ? mortonOrder(points) : identityOrder(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long k = 0; k < n; ++k) {
    const size_t i = order[static_cast<size_t>(k)];
    squared[i] = tree.squared_distance(points[i]);
  }
  OneSided d;
  double sum = 0;
  for (size_t i = 0; i < squared.size(); ++i) {
    d.max = std::max(d.max, squared[i]);
    if (i >= samples.vertices || samples.vertices == squared.size()) sum += squared[i];
  }
  size_t weighted = samples.vertices == squared.size() ? squared.size() : squared.size() - samples.vertices;
  d.max = std::sqrt(d.max);
  d.rms = weighted > 0 ? std::sqrt(sum / static_cast<double>(weighted)) : 0.0;
  return d;
}

void measureDistance(const PolyMesh& quads, const TriMesh& reference, const QuadMeshQualityOptions& options,
                     QuadMeshQuality& q) {
  std::vector<Triangle> a = trianglesOf(quads), b = trianglesOf(reference);
  if (a.empty() || b.empty()) return;  // a surface without area: no distance to speak of
  Tree treeA(a.begin(), a.end()), treeB(b.begin(), b.end());
  // Build now: the lazy build on the first query would race between threads.
  treeA.build();
  treeB.build();
  treeA.accelerate_distance_queries();
  treeB.accelerate_distance_queries();
  CGAL::Bbox_3 box = treeB.bbox();
  double diagonal = std::sqrt(std::pow(box.xmax() - box.xmin(), 2) + std::pow(box.ymax() - box.ymin(), 2) +
                              std::pow(box.zmax() - box.zmin(), 2));
  if (!(diagonal > 0)) return;
  int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const bool spatial = options.spatialQueryOrder;
  OneSided ab =
      distanceFromPoints(samplePoints(quads, a, options.samplesPerSurface, options.seed), treeB, threads, spatial);
  OneSided ba = distanceFromPoints(samplePoints(reference, b, options.samplesPerSurface, options.seed + 1), treeA,
                                   threads, spatial);
  q.hasDistance = true;
  q.referenceBboxDiagonal = diagonal;
  q.hausdorffQuadsToReference = ab.max / diagonal;
  q.hausdorffReferenceToQuads = ba.max / diagonal;
  q.hausdorff = std::max(q.hausdorffQuadsToReference, q.hausdorffReferenceToQuads);
  q.rmsQuadsToReference = ab.rms / diagonal;
  q.rmsReferenceToQuads = ba.rms / diagonal;
  q.rms = std::max(q.rmsQuadsToReference, q.rmsReferenceToQuads);
}

}  // namespace

MeshTopology measureTopology(const PolyMesh& mesh) { return topologyOf(mesh); }
MeshTopology measureTopology(const TriMesh& mesh) { return topologyOf(mesh); }

QuadMeshQuality measureQuadMeshQuality(const PolyMesh& quads, const TriMesh* reference,
                                       const QuadMeshQualityOptions& options) {
  QuadMeshQuality q;
  q.topology = topologyOf(quads);
  for (auto f : quads.faces()) {
    int corners = static_cast<int>(f.valence());
    ++q.faceSizeHistogram[corners];
    if (corners != 4) ++q.nonQuads;
  }
  measureValences(quads, q);
  measureQuads(quads, q);
  measureEdgeLengths(quads, q);
  if (reference) {
    q.referenceTopology = topologyOf(*reference);
    if (options.measureDistance) measureDistance(quads, *reference, options, q);
  }
  return q;
}

}  // namespace quadcage
