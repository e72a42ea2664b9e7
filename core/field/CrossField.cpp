#include "field/CrossField.h"

#include <cmath>

namespace quadcage {

double matchingResidual(const SurfaceGeometry& geometry, const CrossField& field, int edge, const TriMesh& mesh) {
  OpenMesh::SmartEdgeHandle e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(edge)), mesh);
  int f = e.h0().face().idx(), g = e.h1().face().idx();
  return field.theta[g] - field.theta[f] - geometry.kappa[edge] - M_PI_2 * field.periodJump[edge];
}

double fieldEnergy(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field) {
  double energy = 0;
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) continue;
    double r = matchingResidual(geometry, field, e.idx(), mesh);
    energy += r * r;
  }
  return energy;
}

void principalMatching(const TriMesh& mesh, const SurfaceGeometry& geometry, CrossField& field) {
  field.periodJump.assign(mesh.n_edges(), 0);
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) continue;
    int f = e.h0().face().idx(), g = e.h1().face().idx();
    field.periodJump[e.idx()] =
        static_cast<int>(std::lround((field.theta[g] - field.theta[f] - geometry.kappa[e.idx()]) / M_PI_2));
  }
}

namespace {

// 4 I(v) and, at a mesh-boundary vertex, the exact I_b(v); false for an isolated vertex.
// The interior sum is over integers, so it needs no fan order (and no fan vector).
bool vertexIndex(const SurfaceGeometry& geometry, const CrossField& field, const TriMesh& mesh,
                 OpenMesh::SmartVertexHandle v, int& index4, double& boundaryIndex) {
  if (!v.halfedge().is_valid()) return false;
  if (!geometry.boundaryVertex[v.idx()]) {
    int sumP = 0;
    for (auto h : v.outgoing_halfedges()) sumP += acrossSign(h) * field.periodJump[h.edge().idx()];
    // I = I0 - sum p / 4, so 4I = 4 I0 - sum p.
    index4 = geometry.baseIndex4[v.idx()] - sumP;
    return true;
  }
  auto fan = outgoingCcw(mesh, v);
  if (fan.empty()) return false;
  double sumKappa = 0, sumP = 0;
  for (size_t k = 1; k < fan.size(); ++k) {
    sumKappa += acrossSign(fan[k]) * geometry.kappa[fan[k].edge().idx()];
    sumP += acrossSign(fan[k]) * field.periodJump[fan[k].edge().idx()];
  }
  double thetaFirst = field.theta[fan.front().face().idx()];
  double thetaLast = field.theta[fan.back().face().idx()];
  boundaryIndex = (M_PI - geometry.angleSum[v.idx()] + thetaLast - thetaFirst - sumKappa - M_PI_2 * sumP) / (2 * M_PI);
  index4 = static_cast<int>(std::lround(4 * boundaryIndex));
  return true;
}

void addVertexIndex(const SurfaceGeometry& geometry, const CrossField& field, const TriMesh& mesh,
                    OpenMesh::SmartVertexHandle v, FieldIndices& result) {
  int i4 = 0;
  double ib = 0;
  if (!vertexIndex(geometry, field, mesh, v, i4, ib)) return;
  const bool boundary = geometry.boundaryVertex[v.idx()];
  result.index4[v.idx()] = i4;
  if (boundary) {
    result.boundaryIndex[v.idx()] = ib;
    result.indexSum += ib;
  } else {
    result.indexSum += i4 / 4.0;
  }
  if (i4 != 0) result.singularities.push_back({v.idx(), i4, boundary});
}

}  // namespace

FieldIndices computeFieldIndices(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field) {
  FieldIndices result;
  result.index4.assign(mesh.n_vertices(), 0);
  result.boundaryIndex.assign(mesh.n_vertices(), 0.0);
  for (auto v : mesh.vertices()) addVertexIndex(geometry, field, mesh, v, result);
  return result;
}

FieldIndices computeFieldIndicesAt(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field,
                                   const std::vector<int>& vertices) {
  FieldIndices result;
  result.index4.assign(mesh.n_vertices(), 0);
  result.boundaryIndex.assign(mesh.n_vertices(), 0.0);
  for (int v : vertices) addVertexIndex(geometry, field, mesh, OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh), result);
  return result;
}

}  // namespace quadcage
