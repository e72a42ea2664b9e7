#pragma once
// The untangling energy of a region of an integer-grid map as a function of its movable
// vertices (param/VertexFan.h): E(x) = sum_t A_t f_eps(J_t(x)) over the triangles with a
// movable corner (f: param/UntangleEnergy.h), x = the reference-chart points of the
// movable vertices minus the coordinates they keep on iso-lines. Each corner is its
// vertex's point mapped through the fixed seam transition, so any x is a seamless map.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <utility>
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "param/VertexFan.h"

namespace quadcage {

class UntangleProblem {
 public:
  // The reference triangles are the 3D ones scaled by the region's uv-to-3D area ratio,
  // so that det J ~ 1 there (eps and the area term are relative to it).
  UntangleProblem(const TriMesh& mesh, const IntegerGridMap& map, std::vector<MovableVertex> movable, double theta);

  int unknowns() const { return unknowns_; }
  bool empty() const { return unknowns_ == 0 || terms_.empty(); }

  double minDeterminant(const IntegerGridMap& map) const;  // over the energy's triangles
  int foldedTriangles(const IntegerGridMap& map) const;    // of those, det J <= 0
  double energy(const IntegerGridMap& map, double eps) const;
  // Gradient and Hessian in the unknowns; the Hessian's lower triangle as triplets, from
  // per-triangle Hessians projected to positive semi-definite unless `exactHessian`.
  void derivatives(const IntegerGridMap& map, double eps, Eigen::VectorXd& gradient,
                   std::vector<Eigen::Triplet<double>>& hessian, bool exactHessian = false) const;
  const std::vector<MovableVertex>& movable() const { return movable_; }
  // The vertices of the energy's triangles that do not move (singularities, the rim).
  std::vector<int> fixedVertices(const TriMesh& mesh) const;
  // The corners the movable vertices own, and putting them back bit for bit.
  std::vector<std::pair<int, Uv>> corners(const IntegerGridMap& map) const;
  static void restore(IntegerGridMap& map, const std::vector<std::pair<int, Uv>>& corners);
  // Moves every movable vertex to its point at construction plus `offset`.
  void place(IntegerGridMap& map, const Eigen::VectorXd& offset) const;

 private:
  struct Term {
    std::array<int, 3> corner;             // halfedge of the corner, face frame order
    std::array<int, 3> owner;              // movable vertex of the corner, -1: fixed
    std::array<Eigen::Matrix2d, 3> chart;  // d uv_corner / d (owner's reference point)
    Eigen::Matrix2d referenceInverse;
    Eigen::Matrix<double, 4, 6> cornersToJacobian;
    double weight = 0;  // reference area
  };
  Eigen::Matrix2d jacobian(const IntegerGridMap& map, const Term& t) const;

  std::vector<MovableVertex> movable_;
  std::vector<int> unknown_;   // per movable vertex and coordinate: unknown or -1 (kept)
  std::vector<double> point_;  // points at construction, reference charts
  std::vector<Term> terms_;
  int unknowns_ = 0;
  double theta_;
};

}  // namespace quadcage
