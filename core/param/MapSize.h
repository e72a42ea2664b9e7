#pragma once
// The map's size against the request. The quad count of a cage is about the map's area
// in grid cells, which the request fixes as the 3D area over h^2 (with a sizing field,
// each face's area times its density squared). An integer-grid map of a field with curl
// comes out smaller than that: the least-squares integration of a frame that turns
// shortens its gradients (samples at 2000 quads: 4-14% smaller), and feature lines
// closer than a grid step round onto one iso-line and lose the strip between them
// (deckel with --features: 29% smaller). Most of the miss is already in the relaxed
// (continuous) map, whose area scales exactly with 1/h^2: when it misses by more than
// MapSizeOptions::relaxedTolerance, h is scaled onto the request before the rounding
// (MiqOptions::relaxedSizeTolerance; no solve repeated). runMapStage then measures the
// rounded map and, when it still misses the request by more than
// MapSizeOptions::tolerance (the rounding moved it: features), solves once more at the
// edge length that scales that map's area onto the request, and keeps the map closer
// to it.
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "param/MiqParametrization.h"

namespace quadcage {

struct MapSizeOptions {
  // Relative miss of the map's area that triggers the second solve; <= 0: never.
  double tolerance = 0.1;
  // Relative miss of the relaxed map's area that scales h before the rounding; <= 0: never.
  double relaxedTolerance = 0.1;
};

struct MapSizeCorrection {
  double requestedArea = 0;  // grid cells the request asks for
  double relaxedArea = 0;    // the first solve's relaxed map at the edge length asked for
  bool prescaled = false;    // the relaxed map scaled h (firstEdgeLength is the scaled one)
  double firstArea = 0;      // the first map's signed area in grid cells
  double correctedArea = 0;  // the second map's (0 when not solved)
  double firstEdgeLength = 0, correctedEdgeLength = 0;
  bool solved = false;       // the second map was computed
  bool kept = false;         // and kept (closer to the request)
  double seconds = 0;        // the second solve (and its fold repair)
};

// Grid cells the options ask for on this surface: sum of face area * (density / h)^2.
double requestedMapArea(const SurfaceGeometry& geometry, const MiqOptions& options);

// Signed uv area of the map in grid cells (folds count negative).
double mapAreaInCells(const TriMesh& mesh, const IntegerGridMap& map);

// The edge length that scales a map of `area` cells at `edgeLength` onto `requested`.
double edgeLengthForArea(double edgeLength, double area, double requested);

// Whether `area` misses `requested` by more than the tolerance.
bool mapSizeMisses(double area, double requested, const MapSizeOptions& options);

}  // namespace quadcage
