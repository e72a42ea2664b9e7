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

FieldIndices computeFieldIndices(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field) {
  FieldIndices result;
  result.index4.assign(mesh.n_vertices(), 0);
  result.boundaryIndex.assign(mesh.n_vertices(), 0.0);
  for (auto v : mesh.vertices()) {
    auto fan = outgoingCcw(mesh, v);
    if (fan.empty()) continue;
    if (!geometry.boundaryVertex[v.idx()]) {
      int sumP = 0;
      for (auto h : fan) sumP += acrossSign(h) * field.periodJump[h.edge().idx()];
      // I = I0 - sum p / 4, so 4I = 4 I0 - sum p.
      int i4 = geometry.baseIndex4[v.idx()] - sumP;
      result.index4[v.idx()] = i4;
      result.indexSum += i4 / 4.0;
      if (i4 != 0) result.singularities.push_back({v.idx(), i4, false});
      continue;
    }
    double sumKappa = 0, sumP = 0;
    for (size_t k = 1; k < fan.size(); ++k) {
      sumKappa += acrossSign(fan[k]) * geometry.kappa[fan[k].edge().idx()];
      sumP += acrossSign(fan[k]) * field.periodJump[fan[k].edge().idx()];
    }
    double thetaFirst = field.theta[fan.front().face().idx()];
    double thetaLast = field.theta[fan.back().face().idx()];
    double ib = (M_PI - geometry.angleSum[v.idx()] + thetaLast - thetaFirst - sumKappa - M_PI_2 * sumP) / (2 * M_PI);
    result.boundaryIndex[v.idx()] = ib;
    result.indexSum += ib;
    int i4 = static_cast<int>(std::lround(4 * ib));
    result.index4[v.idx()] = i4;
    if (i4 != 0) result.singularities.push_back({v.idx(), i4, true});
  }
  return result;
}

}  // namespace quadcage
