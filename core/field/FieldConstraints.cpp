#include "field/FieldConstraints.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace quadcage {

const char* toString(ConstraintSource source) {
  switch (source) {
    case ConstraintSource::Boundary: return "boundary";
    case ConstraintSource::Feature: return "feature";
    case ConstraintSource::Curvature: return "curvature";
    case ConstraintSource::User: return "user";
    case ConstraintSource::FeatureLine: return "feature-line";
  }
  return "unknown";
}

int FieldConstraints::count(ConstraintSource source) const {
  return static_cast<int>(std::count_if(directions.begin(), directions.end(),
                                        [&](const FaceDirection& d) { return d.source == source; }));
}

std::vector<IndexTarget> mergeIndexTargets(const std::vector<IndexTarget>& base,
                                           const std::vector<IndexTarget>& changes) {
  std::vector<IndexTarget> out = changes;
  auto byVertex = [](const IndexTarget& a, const IndexTarget& b) { return a.vertex < b.vertex; };
  // Later entries of `changes` win over earlier ones on one vertex.
  std::reverse(out.begin(), out.end());
  std::stable_sort(out.begin(), out.end(), byVertex);
  out.erase(std::unique(out.begin(), out.end(), [](const IndexTarget& a, const IndexTarget& b) { return a.vertex == b.vertex; }),
            out.end());
  const std::vector<IndexTarget> changed = out;
  for (const IndexTarget& t : base)
    if (!findIndexTarget(changed, t.vertex)) out.push_back(t);
  std::stable_sort(out.begin(), out.end(), byVertex);
  return out;
}

const IndexTarget* findIndexTarget(const std::vector<IndexTarget>& targets, int vertex) {
  auto it = std::lower_bound(targets.begin(), targets.end(), vertex,
                             [](const IndexTarget& t, int v) { return t.vertex < v; });
  return it != targets.end() && it->vertex == vertex ? &*it : nullptr;
}

int FieldConstraints::lineEdges() const { return static_cast<int>(std::count(lineEdge.begin(), lineEdge.end(), 1)); }

std::vector<char> hardLineFaces(const TriMesh& mesh, const FieldConstraints& constraints) {
  std::vector<char> faces(mesh.n_faces(), 0);
  if (constraints.lineEdge.size() != mesh.n_edges()) return faces;
  for (auto e : mesh.edges()) {
    if (!constraints.lineEdge[e.idx()]) continue;
    for (auto h : {e.h0(), e.h1()})
      if (!h.is_boundary()) faces[h.face().idx()] = 1;
  }
  return faces;
}

int clearBrushConstraints(const TriMesh& mesh, FieldConstraints& constraints, const std::vector<int>& faces) {
  std::vector<char> clear(mesh.n_faces(), 0);
  for (int f : faces)
    if (f >= 0 && f < static_cast<int>(clear.size())) clear[f] = 1;
  const std::vector<char> hard = hardLineFaces(mesh, constraints);
  auto& d = constraints.directions;
  const size_t before = d.size();
  d.erase(std::remove_if(d.begin(), d.end(),
                         [&](const FaceDirection& c) {
                           return clear[c.face] && (c.source == ConstraintSource::User ||
                                                    (c.source == ConstraintSource::FeatureLine && !hard[c.face]));
                         }),
          d.end());
  return static_cast<int>(before - d.size());
}

std::vector<char> withLineEdges(const std::vector<char>& base, const FieldConstraints& constraints) {
  if (constraints.lineEdge.empty() || std::find(constraints.lineEdge.begin(), constraints.lineEdge.end(), 1) == constraints.lineEdge.end())
    return base;
  std::vector<char> edges = base;
  edges.resize(constraints.lineEdge.size(), 0);
  for (size_t e = 0; e < edges.size(); ++e) edges[e] = edges[e] || constraints.lineEdge[e];
  return edges;
}

namespace {

Eigen::Vector3d toEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

// Signed dihedral angle of an interior edge (positive on convex edges for outward
// orientation; the sign only has to be consistent).
double signedDihedral(const TriMesh& mesh, const SurfaceGeometry& geometry, OpenMesh::SmartEdgeHandle e) {
  const Vec3& nf = geometry.frames[e.h0().face().idx()].n;
  const Vec3& ng = geometry.frames[e.h1().face().idx()].n;
  Vec3 E = mesh.point(e.h0().to()) - mesh.point(e.h0().from());
  double len = E.norm();
  if (len <= 0) return 0;
  return std::atan2(dot(cross(nf, ng), E / len), dot(nf, ng));
}

}  // namespace

std::vector<char> detectFeatureEdges(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                     const FieldConstraintOptions& options) {
  std::vector<char> feature(mesh.n_edges(), 0);
  if (!options.alignToFeatures) return feature;
  const double threshold = options.featureAngleDegrees * M_PI / 180.0;
  for (auto e : mesh.edges())
    if (!e.is_boundary() && std::fabs(signedDihedral(mesh, geometry, e)) >= threshold) feature[e.idx()] = 1;
  // Sharp edges of scanned or noisy surfaces come alone or in short runs; real creases
  // form chains. Drop feature components with fewer edges than the minimum.
  std::vector<int> component(mesh.n_edges(), -1);
  std::vector<int> members, stack;
  for (auto seed : mesh.edges()) {
    if (!feature[seed.idx()] || component[seed.idx()] >= 0) continue;
    members.clear();
    stack.assign(1, seed.idx());
    component[seed.idx()] = seed.idx();
    while (!stack.empty()) {
      int e = stack.back();
      stack.pop_back();
      members.push_back(e);
      auto edge = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(e)), mesh);
      for (auto v : {edge.v0(), edge.v1()})
        for (auto n : v.edges())
          if (feature[n.idx()] && component[n.idx()] < 0) {
            component[n.idx()] = seed.idx();
            stack.push_back(n.idx());
          }
    }
    if (static_cast<int>(members.size()) < options.featureMinChainEdges)
      for (int e : members) feature[e] = 0;
  }
  return feature;
}

CurvatureDirections estimateCurvatureDirections(const TriMesh& mesh, const SurfaceGeometry& geometry, int rings) {
  const size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  // Edge-based shape operator (Cohen-Steiner & Morvan): per vertex, the sum over the
  // incident edges of beta_e |e| e e^T / 2, divided by the vertex's area share.
  std::vector<Eigen::Matrix3d> vertexTensor(nv, Eigen::Matrix3d::Zero());
  std::vector<double> vertexArea(nv, 0.0);
  for (auto f : mesh.faces())
    for (auto v : f.vertices()) vertexArea[v.idx()] += geometry.frames[f.idx()].area / 3.0;
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) continue;
    double beta = signedDihedral(mesh, geometry, e);
    Eigen::Vector3d E = toEigen(mesh.point(e.h0().to()) - mesh.point(e.h0().from()));
    double len = E.norm();
    if (len <= 0) continue;
    Eigen::Vector3d u = E / len;
    Eigen::Matrix3d contribution = (0.5 * beta * len) * (u * u.transpose());
    vertexTensor[e.h0().from().idx()] += contribution;
    vertexTensor[e.h0().to().idx()] += contribution;
  }
  std::vector<Eigen::Matrix3d> faceTensor(nf);
  std::vector<double> faceWeight(nf);
  for (auto f : mesh.faces()) {
    Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
    double area = 0;
    for (auto v : f.vertices()) {
      t += vertexTensor[v.idx()];
      area += vertexArea[v.idx()];
    }
    faceTensor[f.idx()] = t;
    faceWeight[f.idx()] = area;
  }
  // Widen the support by averaging with the edge neighbours (rings - 1 times).
  for (int r = 1; r < rings; ++r) {
    std::vector<Eigen::Matrix3d> next(nf);
    std::vector<double> nextWeight(nf);
    for (auto f : mesh.faces()) {
      Eigen::Matrix3d t = faceTensor[f.idx()];
      double w = faceWeight[f.idx()];
      for (auto g : f.faces()) {
        t += faceTensor[g.idx()];
        w += faceWeight[g.idx()];
      }
      next[f.idx()] = t;
      nextWeight[f.idx()] = w;
    }
    faceTensor.swap(next);
    faceWeight.swap(nextWeight);
  }
  CurvatureDirections result;
  result.theta.assign(nf, 0.0);
  result.anisotropy.assign(nf, 0.0);
  result.ratio.assign(nf, 0.0);
  const double radius = (rings + 0.5) * geometry.meanEdgeLength;
  for (auto f : mesh.faces()) {
    const FaceFrame& fr = geometry.frames[f.idx()];
    if (faceWeight[f.idx()] <= 0 || fr.area <= 0) continue;
    Eigen::Matrix<double, 3, 2> basis;
    basis.col(0) = toEigen(fr.e1);
    basis.col(1) = toEigen(fr.e2);
    Eigen::Matrix2d m = basis.transpose() * (faceTensor[f.idx()] / faceWeight[f.idx()]) * basis;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
    Eigen::Vector2d k = eig.eigenvalues();
    Eigen::Vector2d d = eig.eigenvectors().col(1);
    result.theta[f.idx()] = std::atan2(d[1], d[0]);
    double gap = std::fabs(k[1] - k[0]);
    double scale = std::max(std::fabs(k[0]), std::fabs(k[1]));
    // Snapped: the selection below sorts and thresholds these values.
    result.anisotropy[f.idx()] = snapToGrid(gap * radius, std::ldexp(1.0, -30));
    result.ratio[f.idx()] = snapToGrid(scale > 0 ? gap / scale : 0.0, std::ldexp(1.0, -30));
  }
  return result;
}

FieldConstraints collectFieldConstraints(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                         const FieldConstraintOptions& options) {
  FieldConstraints result;
  const size_t nf = mesh.n_faces();
  std::vector<char> taken(nf, 0);
  auto add = [&](int face, double theta, ConstraintSource source) {
    if (face < 0 || static_cast<size_t>(face) >= nf || taken[face]) return;
    if (geometry.frames[face].area <= 0) return;  // no frame on a zero-area face
    taken[face] = 1;
    // A cross is defined mod pi/2: store the representative in [0, pi/2), snapped.
    double canonical = snapAngle(theta - M_PI_2 * std::floor(theta / M_PI_2));
    if (canonical >= M_PI_2) canonical = 0.0;
    result.directions.push_back({face, canonical, source});
  };
  for (const UserDirection& u : options.user) {
    if (u.face < 0 || static_cast<size_t>(u.face) >= nf) continue;
    const FaceFrame& fr = geometry.frames[u.face];
    Vec3 tangent = u.direction - dot(u.direction, fr.n) * fr.n;
    if (tangent.norm() <= 1e-12 * u.direction.norm()) continue;
    add(u.face, angleInFace(fr, tangent), ConstraintSource::User);
  }
  auto edgeAngleIn = [&](OpenMesh::SmartHalfedgeHandle h, int face) {
    Vec3 E = mesh.point(h.to()) - mesh.point(h.from());
    return angleInFace(geometry.frames[face], E);
  };
  if (options.alignToBoundary) {
    for (auto h : mesh.halfedges()) {
      if (h.is_boundary() || !h.opp().is_boundary()) continue;
      add(h.face().idx(), edgeAngleIn(h, h.face().idx()), ConstraintSource::Boundary);
    }
  }
  result.featureEdge = detectFeatureEdges(mesh, geometry, options);
  if (options.alignToFeatures) {
    for (auto e : mesh.edges()) {
      if (!result.featureEdge[e.idx()]) continue;
      add(e.h0().face().idx(), edgeAngleIn(e.h0(), e.h0().face().idx()), ConstraintSource::Feature);
      add(e.h1().face().idx(), edgeAngleIn(e.h0(), e.h1().face().idx()), ConstraintSource::Feature);
    }
  }
  if (options.useCurvature && nf > 0) {
    CurvatureDirections curvature = estimateCurvatureDirections(mesh, geometry, options.curvatureRings);
    std::vector<int> candidates;
    for (size_t f = 0; f < nf; ++f)
      if (curvature.anisotropy[f] > options.curvatureThreshold && curvature.ratio[f] > 0.5) candidates.push_back(static_cast<int>(f));
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      return curvature.anisotropy[a] != curvature.anisotropy[b] ? curvature.anisotropy[a] > curvature.anisotropy[b] : a < b;
    });
    // Sparse: keep the most reliable faces, none within a few rings of another.
    const size_t cap = static_cast<size_t>(options.curvatureMaxFraction * static_cast<double>(nf));
    const int suppressRings = 3;
    std::vector<char> suppressed(nf, 0);
    std::vector<int> front, next;
    size_t used = 0;
    for (int f : candidates) {
      if (used >= cap) break;
      if (suppressed[f] || taken[f]) continue;
      add(f, curvature.theta[f], ConstraintSource::Curvature);
      ++used;
      front.assign(1, f);
      suppressed[f] = 1;
      for (int r = 0; r < suppressRings; ++r) {
        next.clear();
        for (int g : front)
          for (auto n : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(g)), mesh).faces())
            if (!suppressed[n.idx()]) {
              suppressed[n.idx()] = 1;
              next.push_back(n.idx());
            }
        front.swap(next);
      }
    }
  }
  std::sort(result.directions.begin(), result.directions.end(),
            [](const FaceDirection& a, const FaceDirection& b) { return a.face < b.face; });
  return result;
}

}  // namespace quadcage
