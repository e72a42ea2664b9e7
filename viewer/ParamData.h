#pragma once
// The MIQ integer-grid map of a triangle mesh as the viewer shows it. Core computes
// everything (field stage, MIQ map, map quality: session/Pipeline.h,
// quality/MapQuality.h); this file only flattens the map into per-corner vertex arrays
// for ParamRenderer. The vertices are unshared (three per triangle) because the uv
// jumps across the cut graph.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "FieldData.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage::viewer {

// What the panel and the command line choose for the map (MiqOptions' scale and
// runMiqStage's `features`); the field under it comes from FieldSettings.
struct ParamSettings {
  int targetFaces = 2000;   // used when edgeLength <= 0
  double edgeLength = 0.0;  // target quad edge length in mesh units; > 0 wins over targetFaces
  bool features = false;    // sharp feature edges on iso-lines too
  bool operator==(const ParamSettings& o) const {
    return targetFaces == o.targetFaces && edgeLength == o.edgeLength && features == o.features;
  }
  bool operator!=(const ParamSettings& o) const { return !(*this == o); }
};

// Per-triangle classification, the same as core's measureMapQuality: flipped when the
// uv signed area is < 0, degenerate when it is exactly 0 or the triangle has no 3D area.
inline constexpr float kParamOk = 0.0f;
inline constexpr float kParamFlipped = 1.0f;
inline constexpr float kParamDegenerate = 2.0f;

// Three corners per triangle, in the order of core's faceUvs (from(halfedge(f)),
// to(halfedge(f)), to(next(halfedge(f)))): corner 3 t + k of triangle t = face t.
struct ParamDrawData {
  std::vector<float> positions;  // xyz per corner
  std::vector<float> normals;    // xyz per corner: the vertex's area-weighted normal (smooth shading)
  std::vector<float> uvs;        // uv per corner, grid units
  std::vector<float> flags;      // per corner: kParamOk / kParamFlipped / kParamDegenerate (same for the 3 corners)
  int flipped = 0;
  int degenerate = 0;
  size_t cornerCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return cornerCount() / 3; }
};

// Pure (no GL). Faces whose corner uvs are missing from the map (map.cornerUv shorter
// than the halfedges) are drawn as degenerate.
ParamDrawData makeParamDrawData(const TriMesh& mesh, const IntegerGridMap& map);

struct ParamOutput {
  FieldSettings fieldSettings;
  ParamSettings settings;
  ParamDrawData draw;
  FieldOutput field;  // the cross field, singularities and cut the map is built on
  size_t faces = 0;
  double edgeLength = 0;  // h core used
  int flipped = 0;        // core's measureMapQuality
  int degenerate = 0;
  int flippedBeforeStiffening = 0;
  int stiffeningRounds = 0;
  double seamlessResidual = 0, integerResidual = 0;
  double mapArea = 0;  // sum of |uv area|: about the number of grid cells
  // Seconds per stage (core's), then the viewer's total (stages + quality + draw data).
  double secondsGeometry = 0, secondsConstraints = 0, secondsField = 0, secondsCut = 0;
  double secondsCombing = 0, secondsAssembly = 0, secondsSolve = 0, secondsStiffening = 0;
  double secondsQuality = 0, secondsTotal = 0;
};

// Synchronous: runFieldStage, runMiqStage, measureMapQuality, then the draw data of the
// map and of its field. Throws what core throws, std::invalid_argument for a scale
// that is not positive.
ParamOutput computeParamView(const TriMesh& mesh, const FieldSettings& fieldSettings, const ParamSettings& settings,
                             size_t crossBudget = 20000);

// "geometry 0.01 s, constraints 0.02 s, ..." for the panel and the terminal.
std::string paramTimings(const ParamOutput& out);

}  // namespace quadcage::viewer
