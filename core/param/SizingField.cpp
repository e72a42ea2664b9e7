#include "param/SizingField.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "solve/SparseCholesky.h"

namespace quadcage {

namespace {

// Per face: the largest normal curvature towards a neighbour, the angle between the two
// normals over the distance of the centroids.
std::vector<double> faceCurvature(const TriMesh& mesh, const SurfaceGeometry& geometry) {
  std::vector<double> curvature(mesh.n_faces(), 0.0);
  for (auto e : mesh.edges()) {
    if (e.is_boundary() || !(geometry.dualLength[e.idx()] > 0)) continue;
    const int f = e.h0().face().idx(), g = e.h1().face().idx();
    const Vec3& nf = geometry.frames[f].n;
    const Vec3& ng = geometry.frames[g].n;
    const double angle = std::atan2(cross(nf, ng).norm(), dot(nf, ng));
    const double k = angle / geometry.dualLength[e.idx()];
    curvature[f] = std::max(curvature[f], k);
    curvature[g] = std::max(curvature[g], k);
  }
  return curvature;
}

// Implicit heat step on face values: (M + t L) x = M x0, M = face areas, L the
// finite-volume Laplacian across interior edges (weight edge length / centroid distance).
std::vector<double> heatSmoothed(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<double>& x0,
                                 double t) {
  const int nf = static_cast<int>(mesh.n_faces());
  double meanArea = 0;
  for (const auto& fr : geometry.frames) meanArea += fr.area;
  meanArea /= std::max(1, nf);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(nf + 6 * static_cast<size_t>(nf));
  Eigen::VectorXd rhs(nf), diagonal(nf);
  for (int f = 0; f < nf; ++f) {
    // Faces without area keep a small mass so the system stays definite.
    const double mass = std::max(geometry.frames[f].area, 1e-6 * meanArea);
    diagonal[f] = mass;
    rhs[f] = mass * x0[f];
  }
  for (auto e : mesh.edges()) {
    if (e.is_boundary() || !(geometry.dualLength[e.idx()] > 0)) continue;
    const int f = e.h0().face().idx(), g = e.h1().face().idx();
    const double w = t * geometry.edgeLength[e.idx()] / geometry.dualLength[e.idx()];
    diagonal[f] += w;
    diagonal[g] += w;
    entries.emplace_back(std::max(f, g), std::min(f, g), -w);
  }
  for (int f = 0; f < nf; ++f) entries.emplace_back(f, f, diagonal[f]);
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(entries.begin(), entries.end());
  SparseCholesky cholesky;
  if (!cholesky.compute(A)) throw std::runtime_error("sizing field: the smoothing system is not definite");
  const Eigen::VectorXd x = cholesky.solve(rhs);
  return std::vector<double>(x.data(), x.data() + nf);
}

}  // namespace

SizingField curvatureSizingField(const TriMesh& mesh, const SurfaceGeometry& geometry, double h,
                                 const SizingOptions& options) {
  if (!(options.maxRatio >= 1)) throw std::invalid_argument("sizing field: the size ratio must be at least 1");
  if (!(h > 0)) throw std::invalid_argument("sizing field: the target edge length must be positive");
  const auto start = std::chrono::steady_clock::now();
  const size_t nf = mesh.n_faces();
  SizingField sizing;
  sizing.faceDensity.assign(nf, 1.0);
  if (nf == 0 || options.maxRatio == 1) return sizing;

  // The curvature is averaged over about a quad before the square root: per triangle it
  // is noise (and infinite at creases) that no quad could follow.
  const double t = std::pow(options.smoothingRadius * h, 2);
  std::vector<double> curvature = heatSmoothed(mesh, geometry, faceCurvature(mesh, geometry), t);
  std::vector<double> density(nf);
  for (size_t f = 0; f < nf; ++f) density[f] = std::sqrt(std::max(curvature[f], 0.0));

  // Clamp at the top percentile (a crease would otherwise set the scale alone), and to
  // maxRatio below it, then normalise the area-weighted mean square to 1.
  std::vector<double> sorted = density;
  const size_t top = std::min(nf - 1, static_cast<size_t>(options.topPercentile * static_cast<double>(nf)));
  std::nth_element(sorted.begin(), sorted.begin() + top, sorted.end());
  const double highest = sorted[top];
  if (!(highest > 0)) return sizing;  // flat: uniform
  const double lowest = highest / options.maxRatio;
  double areaSum = 0, weighted = 0;
  for (size_t f = 0; f < nf; ++f) {
    density[f] = std::clamp(density[f], lowest, highest);
    areaSum += geometry.frames[f].area;
    weighted += geometry.frames[f].area * density[f] * density[f];
  }
  const double norm = weighted > 0 ? std::sqrt(weighted / areaSum) : 1.0;
  for (size_t f = 0; f < nf; ++f) sizing.faceDensity[f] = density[f] / norm;
  const auto [least, most] = std::minmax_element(sizing.faceDensity.begin(), sizing.faceDensity.end());
  sizing.smallestEdgeFactor = 1 / *most;
  sizing.largestEdgeFactor = 1 / *least;
  sizing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sizing;
}

}  // namespace quadcage
