#pragma once
// Curvature-adaptive quad sizes for the MIQ map: smaller quads where the surface bends,
// larger ones where it is flat, at the same quad budget. A flat quad of edge e on a
// surface of normal curvature k is about k e^2 / 4 off it at its centre, so an even
// error wants e ~ k^-1/2: the target gradient of the map is scaled per face by a density
// rho_f = h / h_f ~ sqrt(k_f), smoothed (a map can only follow a slowly varying size) and
// clamped to a ratio, with sum A_f rho_f^2 = sum A_f so the quad count stays the
// requested one.
#include <vector>

#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

// Defaults measured on kitten, fandisk and bob at 500 quads (Hausdorff 2.15 -> 1.39-1.48%,
// 2.46 -> 1.39%, 1.58 -> 1.39% at ratio 4): a wider smoothing (1.5 h, 3 h) or a lower
// percentile (0.99) left 1.4-2.2%.
struct SizingOptions {
  double maxRatio = 3.0;          // largest / smallest target edge length (1: uniform)
  double smoothingRadius = 0.75;  // heat-diffusion length of the curvature, in target edges h
  double topPercentile = 0.999;   // densities above this fraction of the faces' are clamped
};

struct SizingField {
  std::vector<double> faceDensity;  // per face: h / h_f; area-weighted mean of its square is 1
  double smallestEdgeFactor = 1;    // min h_f / h
  double largestEdgeFactor = 1;     // max h_f / h
  double seconds = 0;
};

// h: the uniform target edge length (miqEdgeLength). Throws std::invalid_argument for
// maxRatio < 1 or a non-positive h.
SizingField curvatureSizingField(const TriMesh& mesh, const SurfaceGeometry& geometry, double h,
                                 const SizingOptions& options = {});

}  // namespace quadcage
