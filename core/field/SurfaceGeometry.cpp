#include "field/SurfaceGeometry.h"

#include <cmath>

namespace quadcage {

double wrapAngle(double angle) {
  angle = std::remainder(angle, 2 * M_PI);  // [-pi, pi]
  if (angle <= -M_PI) angle += 2 * M_PI;
  return angle;
}

double snapToGrid(double value, double cell) { return cell > 0 ? std::round(value / cell) * cell : value; }
double snapAngle(double angle) { return snapToGrid(angle, std::ldexp(1.0, -32)); }

double angleInFace(const FaceFrame& frame, const Vec3& direction) {
  return std::atan2(dot(direction, frame.e2), dot(direction, frame.e1));
}

Vec3 directionInFace(const FaceFrame& frame, double theta) {
  return std::cos(theta) * frame.e1 + std::sin(theta) * frame.e2;
}

std::vector<OpenMesh::SmartHalfedgeHandle> outgoingCcw(const TriMesh& mesh, OpenMesh::SmartVertexHandle v) {
  std::vector<OpenMesh::SmartHalfedgeHandle> result;
  auto start = v.halfedge();  // OpenMesh: for a boundary vertex this is the outgoing boundary halfedge
  if (!start.is_valid()) return result;
  if (start.is_boundary()) {
    // Start at the outgoing halfedge v->a that has a face while a->v has none: the
    // face holding the boundary edge (v, a). CCW from h is opposite(prev(h)).
    auto h = start;
    do {
      if (!h.is_boundary() && h.opp().is_boundary()) break;
      h = h.prev().opp();
    } while (h != start);
    start = h;
  }
  auto h = start;
  do {
    if (!h.is_boundary()) result.push_back(h);
    h = h.prev().opp();  // CCW around v
    if (h.is_boundary()) break;
  } while (h != start);
  (void)mesh;  // handles carry the mesh; kept in the signature for clarity at call sites
  return result;
}

SurfaceGeometry computeSurfaceGeometry(const TriMesh& mesh) {
  SurfaceGeometry g;
  const size_t nf = mesh.n_faces(), ne = mesh.n_edges(), nv = mesh.n_vertices();
  g.frames.resize(nf);
  std::vector<Vec3> centroid(nf);
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
    FaceFrame& fr = g.frames[f.idx()];
    fr.origin = p0;
    Vec3 n = cross(p1 - p0, p2 - p0);
    double twiceArea = n.norm();
    fr.area = 0.5 * twiceArea;
    Vec3 e1 = p1 - p0;
    double l1 = e1.norm();
    fr.e1 = l1 > 0 ? e1 / l1 : Vec3(1, 0, 0);
    fr.n = twiceArea > 0 ? n / twiceArea : Vec3(0, 0, 1);
    fr.e2 = cross(fr.n, fr.e1);
    centroid[f.idx()] = (p0 + p1 + p2) / 3.0;
  }
  g.kappa.assign(ne, 0.0);
  g.edgeLength.assign(ne, 0.0);
  g.dualLength.assign(ne, 0.0);
  double totalLength = 0;
  for (auto e : mesh.edges()) {
    auto h0 = e.h0(), h1 = e.h1();
    Vec3 E = mesh.point(h0.to()) - mesh.point(h0.from());
    g.edgeLength[e.idx()] = E.norm();
    totalLength += g.edgeLength[e.idx()];
    if (e.is_boundary()) continue;
    const FaceFrame& ff = g.frames[h0.face().idx()];
    const FaceFrame& fg = g.frames[h1.face().idx()];
    g.kappa[e.idx()] = snapAngle(wrapAngle(angleInFace(fg, E) - angleInFace(ff, E)));
    g.dualLength[e.idx()] = (centroid[h0.face().idx()] - centroid[h1.face().idx()]).norm();
  }
  g.meanEdgeLength = ne > 0 ? totalLength / static_cast<double>(ne) : 0.0;
  // Dual lengths decide the Dijkstra forests: equal up to round-off must mean equal.
  // The cell is a power of two so that round-off in the mean does not move it.
  const double lengthCell = g.meanEdgeLength > 0 ? std::ldexp(1.0, std::ilogb(g.meanEdgeLength) - 24) : 0.0;
  for (double& d : g.dualLength) d = snapToGrid(d, lengthCell);

  g.angleSum.assign(nv, 0.0);
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    // Corner at from(h) between h and prev(h) reversed.
    Vec3 a = mesh.point(h.to()) - mesh.point(h.from());
    Vec3 b = mesh.point(h.prev().from()) - mesh.point(h.from());
    double angle = std::atan2(cross(a, b).norm(), dot(a, b));
    g.angleSum[h.from().idx()] += angle;
  }
  g.boundaryVertex.assign(nv, 0);
  g.baseIndex4.assign(nv, 0);
  for (auto v : mesh.vertices()) {
    if (v.is_boundary()) {
      g.boundaryVertex[v.idx()] = 1;
      continue;
    }
    double sumKappa = 0;
    for (auto h : outgoingCcw(mesh, v)) sumKappa += acrossSign(h) * g.kappa[h.edge().idx()];
    double i0 = (2 * M_PI - g.angleSum[v.idx()] - sumKappa) / (2 * M_PI);
    double rounded = std::round(i0);
    g.maxBaseIndexError = std::max(g.maxBaseIndexError, std::fabs(i0 - rounded));
    g.baseIndex4[v.idx()] = 4 * static_cast<int>(rounded);
  }
  return g;
}

}  // namespace quadcage
