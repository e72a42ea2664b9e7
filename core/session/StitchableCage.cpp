#include "session/StitchableCage.h"

#include <algorithm>
#include <cmath>

#include "session/QuadExtractionStage.h"

namespace quadcage {

namespace {

using Point2 = std::array<double, 2>;

Point2 rotated(const Point2& p, int k) {
  switch (k & 3) {
    case 0: return p;
    case 1: return {-p[1], p[0]};
    case 2: return {-p[0], -p[1]};
    default: return {p[1], -p[0]};
  }
}

// lround(atan2(sine, cosine) / (pi / 2)) & 3, the quarter turns nearest to the angle.
// Away from the diagonals (|angle - k pi/2| < atan(0.9) ~ 42 degrees) the answer is read
// off the signs without atan2: the angle's quotient by pi/2 is then at least 0.03 from a
// half-integer, far beyond atan2's round-off, so the result is the same bit for bit.
int quarterTurns(double sine, double cosine) {
  const double s = std::fabs(sine), c = std::fabs(cosine);
  if (s < 0.9 * c) return cosine > 0 ? 0 : 2;
  if (c < 0.9 * s) return sine > 0 ? 1 : 3;
  return static_cast<int>(std::lround(std::atan2(sine, cosine) / M_PI_2)) & 3;
}

// Point p in the chart of face(h) carried into the chart of face(opposite(h)) by the
// edge's grid automorphism (rotation from the edge vectors, integer translation), as
// the extractor derives it from the uv.
Point2 across(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartHalfedgeHandle h, const Point2& p) {
  auto o = h.opp();
  const Uv& l0 = map.cornerUv[h.prev().idx()];  // from(h) in face(h)
  const Uv& l1 = map.cornerUv[h.idx()];         // to(h)
  const Uv& r0 = map.cornerUv[o.idx()];         // from(h) in face(o)
  const Uv& r1 = map.cornerUv[o.prev().idx()];  // to(h)
  const double lx = l1[0] - l0[0], ly = l1[1] - l0[1], rx = r1[0] - r0[0], ry = r1[1] - r0[1];
  int rotation = 0;
  if (lx * lx + ly * ly > 0 && rx * rx + ry * ry > 0) rotation = quarterTurns(lx * ry - ly * rx, lx * rx + ly * ry);
  const Point2 rl0 = rotated({l0[0], l0[1]}, rotation);
  const Point2 t = {std::round(r0[0] - rl0[0]), std::round(r0[1] - rl0[1])};
  const Point2 q = rotated(p, rotation);
  return {q[0] + t[0], q[1] + t[1]};
}

// Whether the triangle meets the closed square of L-infinity radius r around c
// (separating axes: the square's two, the triangle's three edge normals).
bool meetsSquare(const Uv& a, const Uv& b, const Uv& c3, const Point2& c, double r) {
  const Uv* t[3] = {&a, &b, &c3};
  for (int axis = 0; axis < 2; ++axis) {
    double lo = std::min({a[axis], b[axis], c3[axis]}), hi = std::max({a[axis], b[axis], c3[axis]});
    if (lo > c[axis] + r || hi < c[axis] - r) return false;
  }
  for (int k = 0; k < 3; ++k) {
    const Uv& p = *t[k];
    const Uv& q = *t[(k + 1) % 3];
    const double nx = -(q[1] - p[1]), ny = q[0] - p[0];
    if (nx == 0 && ny == 0) continue;
    double lo = 1e300, hi = -1e300;
    for (const Uv* x : t) {
      const double d = nx * (*x)[0] + ny * (*x)[1];
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double center = nx * c[0] + ny * c[1], extent = r * (std::fabs(nx) + std::fabs(ny));
    if (lo > center + extent || hi < center - extent) return false;
  }
  return true;
}

}  // namespace

OpenMesh::SmartHalfedgeHandle extractionHalfedge(const TriMesh& mesh, int h) {
  auto he = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(h / 3)), mesh).halfedge();
  for (int k = 0; k < h % 3; ++k) he = he.next();
  return he;
}

namespace {
// The face a ball search starts from and, for a mesh-vertex key, the halfedge whose
// corner gives the point (-1 otherwise).
std::pair<int, int> ballStart(const TriMesh& mesh, const CageVertexKey& key) {
  switch (key.kind) {
    case extract::GridVertexKind::Face: return {key.element, -1};
    case extract::GridVertexKind::Edge: return {key.element / 3, -1};
    case extract::GridVertexKind::Vertex: {
      // The key's uv is in the extractor's reference chart; any face of the fan with the
      // vertex's own corner (an integer point) starts the search as well.
      auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(key.element)), mesh);
      for (auto h : v.incoming_halfedges())
        if (!h.is_boundary()) return {h.face().idx(), h.idx()};
      break;
    }
  }
  return {-1, -1};
}
}  // namespace

int ballStartFace(const TriMesh& mesh, const CageVertexKey& key) { return ballStart(mesh, key).first; }

int findCageVertex(const TriMesh& mesh, const StitchableCage& cage, const CageVertexKey& key) {
  const int start = ballStartFace(mesh, key);
  if (start < 0 || start >= static_cast<int>(cage.ballsOnTriangle.size())) return -1;
  for (int v : cage.ballsOnTriangle[size_t(start)])
    if (cage.alive[size_t(v)] && cage.key[size_t(v)] == key) return v;
  return -1;
}

GridPointBall gridPointBall(const TriMesh& mesh, const IntegerGridMap& map, const CageVertexKey& key,
                            const std::vector<char>* allowed, const std::vector<char>* marked) {
  GridPointBall ball;
  Point2 p = {static_cast<double>(key.u), static_cast<double>(key.v)};
  const auto [startFace, startCorner] = ballStart(mesh, key);
  if (startFace < 0) return ball;
  if (startCorner >= 0) {
    const Uv& c = map.cornerUv[size_t(startCorner)];
    p = {std::round(c[0]), std::round(c[1])};
  }
  // Small searches: a linear visited list is faster than a per-mesh array.
  std::vector<std::pair<int, Point2>> queue = {{startFace, p}};
  ball.triangles.push_back(startFace);
  for (size_t next = 0; next < queue.size(); ++next) {
    const auto [f, q] = queue[next];
    if (allowed && !(*allowed)[f]) ball.inside = false;
    if (marked && (*marked)[f]) ball.touches = true;
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      auto o = h.opp();
      if (o.is_boundary()) continue;
      const int g = o.face().idx();
      if (std::find(ball.triangles.begin(), ball.triangles.end(), g) != ball.triangles.end()) continue;
      const Point2 qg = across(mesh, map, h, q);
      const Uv& a = map.cornerUv[o.idx()];
      const Uv& b = map.cornerUv[o.next().idx()];
      const Uv& c = map.cornerUv[o.next().next().idx()];
      if (!meetsSquare(a, b, c, qg, kBallRadius)) continue;
      ball.triangles.push_back(g);
      queue.push_back({g, qg});
    }
  }
  std::sort(ball.triangles.begin(), ball.triangles.end());
  return ball;
}

StitchableCage makeStitchableCage(const TriMesh& mesh, const IntegerGridMap& map,
                                  const extract::QuadExtractionResult& x) {
  StitchableCage cage;
  const size_t n = x.positions.size();
  cage.key.resize(n);
  cage.ball.resize(n);
  cage.vertexFaces.resize(n);
  cage.alive.assign(n, 1);
  cage.position = x.positions;
  cage.directions = x.vertexDirections;
  cage.onBoundary = x.vertexOnInputBoundary;
  cage.ballsOnTriangle.assign(mesh.n_faces(), {});
  for (size_t v = 0; v < n; ++v) {
    cage.key[v] = {x.vertexKind[v], x.vertexElement[v], x.vertexGridUv[v][0], x.vertexGridUv[v][1]};
    cage.ball[v] = gridPointBall(mesh, map, cage.key[v]).triangles;
    for (int t : cage.ball[v]) cage.ballsOnTriangle[t].push_back(static_cast<int>(v));
  }
  cage.faces = x.faces;
  for (size_t f = 0; f < cage.faces.size(); ++f)
    for (int v : cage.faces[f]) cage.vertexFaces[v].push_back(static_cast<int>(f));
  cage.aliveFaces = static_cast<int>(cage.faces.size());
  cage.largestCoordinate = x.stats.largestCoordinate;
  cage.stats = x.stats;
  cage.defectTriangles = x.defectTriangles;
  cage.repairedTriangles = x.repairedTriangles;
  cage.clean = x.clean();
  return cage;
}

StitchableCage makeStitchableCage(const TriMesh& mesh, const IntegerGridMap& map, const QuadExtractionStage& stage) {
  extract::QuadExtractionResult x = stage.report;
  x.positions.clear();
  x.faces.clear();
  for (auto v : stage.quads.vertices()) {
    const Vec3& p = stage.quads.point(v);
    x.positions.push_back({p[0], p[1], p[2]});
  }
  // The cage holds grid points (stitched patches bring theirs): relaxed ones go back.
  const CageRelaxationResult& relaxed = stage.relaxation;
  for (size_t k = 0; k < relaxed.movedVertices.size(); ++k)
    if (relaxed.movedVertices[k] >= 0 && size_t(relaxed.movedVertices[k]) < x.positions.size())
      x.positions[size_t(relaxed.movedVertices[k])] = relaxed.gridPositions[k];
  for (auto f : stage.quads.faces()) {
    std::vector<int> face;
    for (auto v : f.vertices()) face.push_back(v.idx());
    x.faces.push_back(std::move(face));
  }
  if (x.positions.size() != x.vertexGridUv.size()) return {};  // not this stage's report
  return makeStitchableCage(mesh, map, x);
}

PolyMesh cagePolyMesh(const StitchableCage& cage) {
  PolyMesh quads;
  std::vector<PolyMesh::VertexHandle> handle(cage.key.size());
  for (size_t v = 0; v < cage.key.size(); ++v)
    if (cage.alive[v]) handle[v] = quads.add_vertex(Vec3(cage.position[v][0], cage.position[v][1], cage.position[v][2]));
  std::vector<PolyMesh::VertexHandle> corners;
  for (const auto& face : cage.faces) {
    if (face.empty()) continue;
    corners.clear();
    for (int v : face) corners.push_back(handle[v]);
    quads.add_face(corners);
  }
  return quads;
}

extract::QuadExtractionResult cageReport(const StitchableCage& cage) {
  extract::QuadExtractionResult r;
  r.stats = cage.stats;
  r.defectTriangles = cage.defectTriangles;
  for (size_t v = 0; v < cage.key.size(); ++v) {
    if (!cage.alive[v]) continue;
    r.vertexKind.push_back(cage.key[v].kind);
    r.vertexElement.push_back(cage.key[v].element);
    r.vertexGridUv.push_back({cage.key[v].u, cage.key[v].v});
    r.vertexDirections.push_back(cage.directions[v]);
    r.vertexOnInputBoundary.push_back(cage.onBoundary[v]);
  }
  return r;
}

}  // namespace quadcage
