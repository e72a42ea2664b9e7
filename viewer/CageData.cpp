#include "CageData.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include "Style.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace quadcage::viewer {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void push3(std::vector<float>& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
}

}  // namespace

CageDrawData makeCageDrawData(const PolyMesh& cage) {
  CageDrawData out;
  out.faces = makeRenderData(cage);

  const std::array<float, 3> edgeColour = style::toFloat(style::kCageEdgeRGB8);
  out.edges.reserve(kSegmentFloats * cage.n_edges());
  double lengthSum = 0;
  for (auto e : cage.edges()) {
    const auto h = e.h0();
    const Vec3 a = cage.point(h.from()), b = cage.point(h.to());
    push3(out.edges, a);
    push3(out.edges, b);
    out.edges.insert(out.edges.end(), edgeColour.begin(), edgeColour.end());
    out.edges.push_back(1.0f);
    lengthSum += (b - a).norm();
  }
  if (cage.n_edges() > 0) out.meanEdgeLength = static_cast<float>(lengthSum / static_cast<double>(cage.n_edges()));

  std::map<std::pair<bool, int>, int> counts;  // (boundary, valence) -> vertices
  for (auto v : cage.vertices()) {
    if (cage.is_isolated(v)) continue;
    const int valence = static_cast<int>(v.valence());
    const bool boundary = v.is_boundary();
    if (valence == (boundary ? 3 : 4)) continue;
    ++counts[{boundary, valence}];
    ++(boundary ? out.irregularBoundary : out.irregularInterior);
    push3(out.irregular, cage.point(v));
    const std::array<float, 3> c = style::toFloat(style::singularityRGB8(boundary ? 3 - valence : 4 - valence));
    out.irregular.insert(out.irregular.end(), c.begin(), c.end());
    out.irregular.push_back(boundary ? kPointSquare : kPointDisc);
  }
  for (const auto& [key, count] : counts) out.irregularCounts.push_back({key.second, key.first, count});
  return out;
}

std::vector<float> makeDefectTriangles(const TriMesh& mesh, const std::vector<int>& triangles) {
  std::vector<float> out;
  std::vector<char> seen(mesh.n_faces(), 0);
  out.reserve(9 * triangles.size());
  for (int t : triangles) {
    if (t < 0 || static_cast<size_t>(t) >= mesh.n_faces() || seen[t]) continue;
    seen[t] = 1;
    for (auto v : mesh.fv_range(TriMesh::FaceHandle(t))) push3(out, mesh.point(v));
  }
  return out;
}

RemeshOutput computeRemeshView(const TriMesh& mesh, const FieldSettings& fieldSettings, const ParamSettings& settings,
                               const QuadMeshQualityOptions& qualityOptions) {
  if (!(settings.edgeLength > 0) && settings.targetFaces <= 0)
    throw std::invalid_argument("the remesh needs a positive target face count or edge length");
  if (!std::isfinite(settings.edgeLength)) throw std::invalid_argument("the remesh's edge length must be finite");
  const auto start = Clock::now();
  RemeshOutput out;
  out.fieldSettings = fieldSettings;
  out.settings = settings;
  out.inputFaces = mesh.n_faces();

  const FieldStage stage = runFieldStageWithCancellation(mesh, fieldSettings, settings.targetFaces, settings.edgeLength);
  out.secondsField = stage.secondsGeometry + stage.secondsConstraints + stage.secondsField + stage.cancellation.seconds;
  out.secondsCut = stage.secondsCut;
  out.singularities = static_cast<int>(stage.singularVertices.size());

  MiqOptions miq;
  miq.targetFaces = settings.targetFaces;
  miq.edgeLength = settings.edgeLength > 0 ? settings.edgeLength : 0.0;
  const MiqResult map = runMiqStage(mesh, stage, miq, settings.features);
  out.secondsMap = map.seconds.combing + map.seconds.assembly + map.seconds.solve + map.seconds.stiffening;
  out.edgeLength = map.edgeLength;
  out.mapFlipped = measureMapQuality(mesh, map.map, stage.singularVertices).flipped;

  auto t = Clock::now();
  QuadExtractionStage quads = runQuadExtraction(mesh, map.map);
  // Near-degenerate quads relaxed as `quadcage remesh` does, so the button gives its cage.
  CageRelaxationOptions relax;
  if (settings.features) relax.featureEdges = stage.constraints.featureEdge;
  relaxQuadExtraction(mesh, quads, relax);
  out.secondsExtraction = since(t);
  out.extraction = quads.report.stats;
  out.clean = quads.report.clean();
  out.warnings = quads.report.warnings;
  out.defects = makeDefectTriangles(mesh, quads.report.defectTriangles);
  out.defectTriangles = out.defects.size() / 9;
  if (quads.quads.n_faces() == 0)
    throw std::runtime_error("the extraction produced no faces (" + std::to_string(out.defectTriangles) +
                             " defect triangles; map had " + std::to_string(out.mapFlipped) + " flipped triangles)");

  t = Clock::now();
  out.quality = measureQuadMeshQuality(quads.quads, &mesh, qualityOptions);
  out.secondsQuality = since(t);

  auto cage = std::make_shared<PolyMesh>(std::move(quads.quads));
  out.draw = makeCageDrawData(*cage);
  out.cage = std::move(cage);
  out.secondsTotal = since(start);
  return out;
}

std::string extractionDefects(const extract::ExtractionStats& s, size_t defectTriangles) {
  std::string text;
  auto add = [&](int count, const char* what) {
    if (count == 0) return;
    if (!text.empty()) text += ", ";
    text += std::to_string(count) + " " + what;
  };
  add(s.failedTraces, "failed traces");
  add(s.asymmetricTraces, "asymmetric traces");
  add(s.abortedFaces, "aborted faces");
  add(s.rejectedFaces, "rejected faces");
  add(s.nonQuads, "non-quads");
  add(s.unwantedHoles, "unwanted holes");
  add(s.nonSeamlessEdges, "non-seamless edges");
  add(s.inconsistentHolonomies, "inconsistent holonomies");
  if (!text.empty()) text += "; ";
  return text + std::to_string(defectTriangles) + " defect triangles";
}

std::string remeshTimings(const RemeshOutput& out) {
  char text[256];
  std::snprintf(text, sizeof text,
                "field %.2f s, cut %.2f s, map %.2f s, extraction %.2f s, quality %.2f s; total %.2f s", out.secondsField,
                out.secondsCut, out.secondsMap, out.secondsExtraction, out.secondsQuality, out.secondsTotal);
  return text;
}

std::string remeshSummary(const RemeshOutput& out) {
  const QuadMeshQuality& q = out.quality;
  std::string valences;
  for (const auto& [valence, count] : q.valenceHistogramInterior)
    if (valence != 4) valences += (valences.empty() ? "" : ", ") + ("valence " + std::to_string(valence)) + ": " +
                                  std::to_string(count);
  char text[640];
  std::snprintf(text, sizeof text,
                "remesh: %d faces, %d non-quads, %d irregular%s%s%s, %d irregular on the boundary, %d vertices, genus "
                "%d (input %d), Hausdorff %.3g %% of the diagonal (RMS %.3g %%), angle deviation mean %.1f / p95 %.1f "
                "deg, scaled Jacobian min %.2f; edge length %.4g, %d singularities, %d flipped in the map; ",
                q.topology.faces, q.nonQuads, q.irregularVertices, valences.empty() ? "" : " (", valences.c_str(),
                valences.empty() ? "" : ")", q.irregularBoundaryVertices, q.topology.vertices, q.topology.genus,
                q.referenceTopology.genus, 100.0 * q.hausdorff, 100.0 * q.rms, q.angleDeviationMean,
                q.angleDeviationP95, q.scaledJacobianMin, out.edgeLength, out.singularities, out.mapFlipped);
  std::string line = text;
  line += out.clean ? "extraction clean; " : "extraction NOT clean: " + extractionDefects(out.extraction, out.defectTriangles) + "; ";
  return line + remeshTimings(out);
}

}  // namespace quadcage::viewer
