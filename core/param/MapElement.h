#pragma once
// One triangle of an integer-grid map problem in its own face frame: corners snapped to
// a power-of-two grid (a rigidly moved mesh gives a bit-identical system), basis-function
// gradients and the combed frame's target directions. Shared by the global MIQ map and
// the local (region) map so both assemble exactly the same energy.
#include <Eigen/Core>
#include <array>

#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

struct MapElement {
  std::array<int, 3> corner;            // halfedge whose to-corner is p0, p1, p2
  std::array<Eigen::Vector2d, 3> x;     // local positions, x[0] = 0
  std::array<Eigen::Vector2d, 3> grad;  // g_i = R(x_{i+2} - x_{i+1}) / 2A
  double area = 0;                      // 0 for faces without area
  Eigen::Vector2d a, b;                 // u and v target gradients: unit times density
  double density = 1;                   // h / h_f of an adaptive size (param/SizingField.h)
};

// `theta` is the combed frame angle of f; `lengthCell` the snapping cell (a power of two).
MapElement makeMapElement(const TriMesh& mesh, const SurfaceGeometry& geometry, double theta,
                          OpenMesh::SmartFaceHandle f, double lengthCell);

// Scales the target gradients a, b by `density` (quads h / density wide on this face).
void setTargetDensity(MapElement& el, double density);

// R^k: k quarter turns counter-clockwise.
Eigen::Matrix2d quarterTurns(int k);

// The map's Jacobian on the element (zero for an element without area).
Eigen::Matrix2d mapJacobian(const MapElement& el, const std::array<Eigen::Vector2d, 3>& uv);

}  // namespace quadcage
