// quadcage remesh IN -o OUT: load -> validate -> field -> cut -> MIQ map -> extract ->
// quality report. Progress and per-stage time on stderr; the cage and the report are
// written atomically, and only when every stage succeeded.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Commands.h"
#include "io/AtomicFile.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace quadcage::cli {

namespace {
struct RemeshOptions {
  std::string input, output, report;
  int faces = 2000;
  double edgeLength = 0;
  bool features = false;
  bool json = false;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json extractionJson(const extract::ExtractionStats& s, size_t defectTriangles) {
  return {{"grid_vertices", s.gridVerticesInFaces + s.gridVerticesOnEdges + s.gridVerticesOnVertices},
          {"traced_edges", s.tracedEdges},
          {"failed_traces", s.failedTraces},
          {"failed_at_fold", s.failedAtFold},
          {"failed_at_boundary", s.failedAtBoundary},
          {"failed_at_degeneracy", s.failedAtDegeneracy},
          {"failed_no_target", s.failedNoTarget},
          {"asymmetric_traces", s.asymmetricTraces},
          {"aborted_faces", s.abortedFaces},
          {"rejected_faces", s.rejectedFaces},
          {"unwanted_holes", s.unwantedHoles},
          {"split_vertices", s.splitVertices},
          {"flipped_triangles", s.flippedTriangles},
          {"degenerate_triangles", s.degenerateTriangles},
          {"non_seamless_edges", s.nonSeamlessEdges},
          {"singular_vertices", s.singularVertices},
          {"defect_triangles", defectTriangles}};
}

nlohmann::json qualityJson(const QuadMeshQuality& q) {
  nlohmann::json sizes = nlohmann::json::object(), valences = nlohmann::json::object();
  for (auto [k, n] : q.faceSizeHistogram) sizes[std::to_string(k)] = n;
  for (auto [k, n] : q.valenceHistogramInterior) valences[std::to_string(k)] = n;
  return {{"faces", q.topology.faces},
          {"vertices", q.topology.vertices},
          {"non_quads", q.nonQuads},
          {"face_size_histogram", sizes},
          {"manifold", q.topology.manifold},
          {"genus", q.topology.genus},
          {"boundary_loops", q.topology.boundaryLoops},
          {"genus_reference", q.referenceTopology.genus},
          {"boundary_loops_reference", q.referenceTopology.boundaryLoops},
          {"valence_histogram", valences},
          {"irregular_vertices", q.irregularVertices},
          {"angle_deviation", {{"mean", q.angleDeviationMean}, {"p95", q.angleDeviationP95}, {"max", q.angleDeviationMax}}},
          {"near_degenerate_quads", q.nearDegenerateQuads},
          {"scaled_jacobian", {{"min", q.scaledJacobianMin}, {"mean", q.scaledJacobianMean}}},
          {"hausdorff", q.hausdorff},
          {"rms", q.rms}};
}

int runRemesh(const RemeshOptions& o) {
  if (!isSupportedMeshExtension(o.output))
    throw std::invalid_argument("-o " + o.output + ": unsupported mesh format (use .obj, .ply, .off or .stl)");
  if (!o.report.empty() && std::filesystem::path(o.report).extension() != ".json")
    throw std::invalid_argument("--report " + o.report + ": the report is JSON (use .json)");
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  const double secondsLoad = since(t);
  progress("load", secondsLoad);

  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  FieldStage stage = runFieldStage(load.mesh, fieldOptions);
  progress("field + cut (" + std::to_string(stage.singularVertices.size()) + " singularities)",
           stage.secondsGeometry + stage.secondsConstraints + stage.secondsField + stage.secondsCut);

  MiqOptions miq;
  miq.targetFaces = o.faces;
  miq.edgeLength = o.edgeLength;
  t = Clock::now();
  MapStage mapStage = runMapStage(load.mesh, stage, miq, o.features);
  const MiqResult& map = mapStage.miq;
  MapQuality mapQuality = measureMapQuality(load.mesh, map.map, stage.singularVertices);
  const double secondsMap = since(t);
  progress("map (" + std::to_string(mapQuality.flipped) + " flipped)", secondsMap);

  t = Clock::now();
  QuadExtractionStage quads = runQuadExtraction(load.mesh, map.map);
  const double secondsExtract = since(t);
  progress("extract (" + std::to_string(quads.quads.n_faces()) + " faces)", secondsExtract);

  t = Clock::now();
  QuadMeshQuality quality = measureQuadMeshQuality(quads.quads, &load.mesh, {});
  const double secondsQuality = since(t);
  progress("quality", secondsQuality);
  if (quads.quads.n_faces() == 0)
    throw std::runtime_error(o.input + ": extraction produced no faces (" +
                             std::to_string(quads.report.defectTriangles.size()) + " defect triangles)");

  const auto& rs = quads.report.stats;
  nlohmann::json j = {{"file", o.input},
                      {"output", o.output},
                      {"target_faces", o.edgeLength > 0 ? 0 : o.faces},
                      {"edge_length", map.edgeLength},
                      {"singularities", stage.singularVertices.size()},
                      {"map", {{"flipped", mapQuality.flipped},
                               {"flipped_before_stiffening", map.flippedBeforeStiffening},
                               {"separated_singular_pairs", map.separatedSingularPairs},
                               {"flipped_before_repair", mapStage.repair.flippedBefore},
                               {"repair_rounds", mapStage.repair.rounds},
                               {"degenerate", mapQuality.degenerate},
                               {"seamless_residual", mapQuality.seamlessResidual},
                               {"integer_residual", mapQuality.integerResidual}}},
                      {"extraction", extractionJson(rs, quads.report.defectTriangles.size())},
                      {"quality", qualityJson(quality)},
                      {"seconds",
                       {{"load", secondsLoad},
                        {"field", stage.secondsGeometry + stage.secondsConstraints + stage.secondsField},
                        {"cut", stage.secondsCut},
                        {"map", secondsMap},
                        {"extract", secondsExtract},
                        {"quality", secondsQuality}}}};
  writeMesh(quads.quads, o.output);
  if (!o.report.empty()) writeTextFileAtomically(o.report, j.dump(2) + "\n");
  if (!quads.report.clean())
    std::cerr << "warning: " << o.input << ": extraction left defects near " << quads.report.defectTriangles.size()
              << " triangles (" << rs.abortedFaces + rs.rejectedFaces << " faces not built, " << rs.nonQuads
              << " non-quads, " << rs.unwantedHoles << " holes; map had " << mapQuality.flipped
              << " flipped triangles)\n";
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.output << ": " << quality.topology.faces << " faces (" << quality.nonQuads << " non-quads), "
              << quality.topology.vertices << " vertices, " << quality.irregularVertices << " irregular, genus "
              << quality.topology.genus << " (input " << quality.referenceTopology.genus << "), Hausdorff "
              << quality.hausdorff << " of the diagonal\n";
  }
  return kOk;
}
}  // namespace

void addRemeshCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<RemeshOptions>();
  CLI::App* cmd = app.add_subcommand("remesh", "Triangle mesh -> pure-quad cage (MIQ map + extraction)");
  cmd->add_option("mesh", o->input, "Triangle mesh")->required();
  cmd->add_option("-o,--output", o->output, "Quad mesh to write (.obj, .ply, .off)")->required();
  auto faces = cmd->add_option("--faces", o->faces, "Target number of quads (default 2000)")->check(CLI::PositiveNumber);
  cmd->add_option("--edge-length", o->edgeLength, "Target quad edge length in mesh units")
      ->check(CLI::PositiveNumber)
      ->excludes(faces);
  cmd->add_flag("--features", o->features, "Sharp feature edges become edge loops");
  cmd->add_option("--report", o->report, "Write the quality report (.json)");
  cmd->add_flag("--json", o->json, "Print the report as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runRemesh(*o); }; });
}

}  // namespace quadcage::cli
