#include "param/MapSize.h"

#include <cmath>

namespace quadcage {

double requestedMapArea(const SurfaceGeometry& geometry, const MiqOptions& options) {
  const double h = miqEdgeLength(geometry, options);
  const bool sized = options.faceDensity.size() == geometry.frames.size();
  double cells = 0;
  for (size_t f = 0; f < geometry.frames.size(); ++f) {
    const double density = sized ? options.faceDensity[f] : 1.0;
    cells += geometry.frames[f].area * density * density;
  }
  return cells / (h * h);
}

double mapAreaInCells(const TriMesh& mesh, const IntegerGridMap& map) {
  double area = 0;
  for (auto f : mesh.faces()) area += uvSignedArea(mesh, map, f);
  return area;
}

double edgeLengthForArea(double edgeLength, double area, double requested) {
  if (!(area > 0) || !(requested > 0)) return edgeLength;
  return edgeLength * std::sqrt(area / requested);
}

bool mapSizeMisses(double area, double requested, const MapSizeOptions& options) {
  return options.tolerance > 0 && requested > 0 && std::fabs(area / requested - 1.0) > options.tolerance;
}

}  // namespace quadcage
