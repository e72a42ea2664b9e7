#pragma once
// The quad cage of the Remesh action as the viewer shows it. Core computes everything
// (field stage, MIQ map, quad extraction, quad-mesh quality: session/Pipeline.h,
// session/QuadExtractionStage.h, quality/QuadMeshQuality.h); this file only flattens
// what comes back into arrays for CageRenderer: the cage's faces (RenderData: fan
// triangles for the flat fill), its edges as segments, its irregular vertices as points
// coloured by valence (counted on the cage's own edges, as the quality report does) and
// the input triangles the extractor names near its defects.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "FieldData.h"
#include "OverlayData.h"
#include "ParamData.h"
#include "QuadExtraction.h"
#include "RenderData.h"
#include "mesh/MeshTypes.h"
#include "quality/QuadMeshQuality.h"

namespace quadcage::viewer {

// Irregular vertices of one valence: interior (valence != 4) or boundary (!= 3).
struct CageValenceCount {
  int valence = 0;
  bool boundary = false;
  int count = 0;
};

struct CageDrawData {
  RenderData faces;              // the cage itself: positions, flat-fill fan triangles, polygon edges
  std::vector<float> edges;      // kSegmentFloats per cage edge, style::kCageEdgeRGB8, width factor 1
  std::vector<float> irregular;  // kPointFloats per irregular vertex: its valence colour, disc / square (boundary)
  std::vector<CageValenceCount> irregularCounts;  // interior by valence, then boundary by valence
  int irregularInterior = 0, irregularBoundary = 0;
  float meanEdgeLength = 0;  // of the cage's edges: how far the overlay is lifted toward the eye
  size_t edgeCount() const { return edges.size() / kSegmentFloats; }
  size_t irregularCount() const { return irregular.size() / kPointFloats; }
};

// Pure (no GL). Isolated vertices are skipped. The colour of an irregular vertex is the
// field overlay's singularity colour of the same index: style::singularityRGB8(4 -
// valence) inside, (3 - valence) on the boundary.
CageDrawData makeCageDrawData(const PolyMesh& cage);

// Three unshared corners (xyz, 9 floats) per listed triangle of mesh, in the list's
// order; duplicates and ids outside the mesh are skipped.
std::vector<float> makeDefectTriangles(const TriMesh& mesh, const std::vector<int>& triangles);

struct RemeshOutput {
  FieldSettings fieldSettings;
  ParamSettings settings;
  std::shared_ptr<const PolyMesh> cage;  // what "Save cage" writes and the subdivision preview refines
  CageDrawData draw;
  std::vector<float> defects;  // makeDefectTriangles(input, report.defectTriangles)
  size_t inputFaces = 0;
  double edgeLength = 0;   // h core used for the map
  int singularities = 0;   // of the field under the map
  int mapFlipped = 0;      // core's measureMapQuality
  extract::ExtractionStats extraction;
  bool clean = true;       // core's QuadExtractionResult::clean()
  size_t defectTriangles = 0;
  std::vector<std::string> warnings;  // the extractor's
  QuadMeshQuality quality;            // core's measureQuadMeshQuality against the input
  // Seconds per stage: field = geometry + constraints + cross field; map = combing +
  // assembly + solve + stiffening (core's); extraction and quality (the viewer's
  // clock around core's calls); total also holds the map quality and the draw data.
  double secondsField = 0, secondsCut = 0, secondsMap = 0, secondsExtraction = 0, secondsQuality = 0;
  double secondsTotal = 0;
};

// Synchronous: runFieldStage, runMiqStage, measureMapQuality, runQuadExtraction (relaxed),
// measureQuadMeshQuality, then the draw data. Throws what core throws,
// std::invalid_argument for a scale that is not positive, std::runtime_error when the
// extraction gives no face at all.
RemeshOutput computeRemeshView(const TriMesh& mesh, const FieldSettings& fieldSettings, const ParamSettings& settings,
                               const QuadMeshQualityOptions& qualityOptions = {});

// "3 failed traces, 2 faces not built, 1 non-quads, 0 unwanted holes, ..." (only the
// non-zero counts of what makes an extraction unclean) and the defect triangles.
std::string extractionDefects(const extract::ExtractionStats& stats, size_t defectTriangles);
// "field 0.10 s, cut 0.01 s, map 0.50 s, extraction 0.05 s, quality 0.30 s; total 1.00 s"
std::string remeshTimings(const RemeshOutput& out);
// One line for the terminal: "remesh: F faces, Q non-quads, I irregular (...), ...".
std::string remeshSummary(const RemeshOutput& out);

}  // namespace quadcage::viewer
