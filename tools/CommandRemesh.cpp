// quadcage remesh IN -o OUT: load -> validate -> field -> cut -> MIQ map -> extract ->
// quality report; with --method smooth the map is the smooth Newton schedule plus its
// exact integer-grid finish (seed 000, no cross field). Progress and per-stage time on stderr; the cage and the report are
// written atomically, and only when every stage succeeded.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CagePipeline.h"
#include "MapSizeReport.h"
#include "Commands.h"
#include "io/AtomicFile.h"
#include "mesh/MeshIO.h"
#include "quality/ConeTurning.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"
#include "session/SessionFile.h"
#include "session/SmoothMapStage.h"

namespace quadcage::cli {

namespace {
struct RemeshOptions {
  std::string input, output, report;
  std::string session;  // --save-session
  CageScale scale;
  bool json = false;
  bool quiet = false;
  std::string method = "miq";
  bool eigenSolver = true;  // smooth: Eigen's SimplicialLLT (faster than CHOLMOD on these systems)
  bool relax = true;        // near-degenerate quads relaxed (session/CageRelaxation.h)
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json extractionJson(const extract::ExtractionStats& s, size_t defectTriangles, size_t repairedTriangles) {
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
          {"collapsed_edges", s.collapsedEdges},
          {"collinear_flips", s.collinearFlips},
          {"collinear_dropped", s.collinearDropped},
          {"glued_grid_points", s.gluedGridPoints},
          {"unglued_grid_points", s.ungluedGridPoints},
          {"removed_spurs", s.removedSpurs},
          {"merged_odd_polygons", s.mergedOddPolygons},
          {"split_diagonals", s.splitDiagonals},
          {"repaired_triangles", repairedTriangles},
          {"flipped_triangles", s.flippedTriangles},
          {"degenerate_triangles", s.degenerateTriangles},
          {"non_seamless_edges", s.nonSeamlessEdges},
          {"singular_vertices", s.singularVertices},
          {"defect_triangles", defectTriangles},
          {"seconds", {{"prepare", s.secondsPrepare},
                       {"grid_vertices", s.secondsGridVertices},
                       {"trace", s.secondsTrace},
                       {"faces", s.secondsFaces}}}};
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
  if (!o.session.empty() && o.method != "miq")
    throw std::invalid_argument("--save-session " + o.session + ": sessions hold a cross field (use --method miq)");
  if (!o.session.empty() && o.scale.adaptive > 1)
    throw std::invalid_argument("--save-session " + o.session +
                                ": local remeshing keeps one quad size (--adaptive is for remesh, bake and report)");
  if (o.method != "miq" && o.scale.adaptive > 1)
    throw std::invalid_argument("--adaptive: only --method miq sizes quads by curvature");
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  // A session refers to edges and halfedges by index: the pipeline runs on the mesh
  // rebuilt from the lists the session file stores, so a loaded session numbers them alike.
  std::vector<Vec3> sessionPoints;
  std::vector<std::array<int, 3>> sessionTriangles;
  if (!o.session.empty()) {
    sessionMeshLists(load.mesh, sessionPoints, sessionTriangles);
    load.mesh = buildSessionMesh(sessionPoints, sessionTriangles);
  }
  std::vector<char> featureEdges;
  std::unique_ptr<FieldStage> sessionField;
  std::unique_ptr<MapStage> sessionMap;
  const double secondsLoad = since(t);
  progress("load", secondsLoad);

  // The map: MIQ (field -> cut -> MIQ) or smooth (Newton schedule -> exact finish).
  IntegerGridMap gridMap;
  nlohmann::json mapJson, secondsJson;
  double edgeLength = 0;
  size_t singularities = 0;
  std::vector<int> singularVertexList;
  double secondsMap = 0;
  if (o.method == "smooth") {
    // Feature alignment in the smooth schedule is measured worse than none (see
    // SmoothOptions::alignBoundary), so --features stays MIQ's.
    if (o.scale.features) std::cerr << "note: --features is not used by --method smooth (feature alignment does not pay yet)\n";
    SmoothMapStageOptions smooth;
    smooth.smooth.targetFaces = o.scale.faces;
    smooth.smooth.edgeLength = o.scale.edgeLength;
    if (o.eigenSolver) smooth.smooth.linearSolver = SmoothOptions::LinearSolver::EigenSimplicial;
    t = Clock::now();
    SmoothMapStage stage = runSmoothMapStage(load.mesh, smooth);
    const SmoothResult& r = stage.smooth;
    const SmoothFinishResult& f = stage.finish;
    double assembly = 0, factorization = 0, solve = 0, lineSearch = 0;
    for (const auto& it : r.history) {
      assembly += it.secondsAssembly;
      factorization += it.secondsFactorization;
      solve += it.secondsSolve;
      lineSearch += it.secondsLineSearch;
    }
    progress("smooth schedule (" + std::to_string(r.totalIterations) + " Newton iterations in " +
                 std::to_string(r.stages.size()) + " stages, " + std::to_string(r.maxFlipped) + " flipped)",
             stage.secondsSmooth);
    progress("finish (" + std::to_string(f.singularVertices.size()) + " singularities, " +
                 std::to_string(f.flippedBeforeRepair) + " flipped before repair, " + std::to_string(f.flipped) + " after)",
             stage.secondsFinish);
    MapQuality mapQuality = measureMapQuality(load.mesh, f.map, f.singularVertices);
    secondsMap = since(t);
    gridMap = f.map;
    edgeLength = r.edgeLength;
    singularities = f.singularVertices.size();
    singularVertexList.assign(f.singularVertices.begin(), f.singularVertices.end());
    mapJson = {{"method", "smooth"},
               {"flipped", mapQuality.flipped},
               {"flipped_before_repair", f.flippedBeforeRepair},
               {"repair_rounds", f.repair.rounds},
               {"degenerate", mapQuality.degenerate},
               {"seamless_residual", mapQuality.seamlessResidual},
               {"integer_residual", mapQuality.integerResidual},
               {"newton_iterations", r.totalIterations},
               {"stages", r.stages.size()},
               {"max_flipped_iterate", r.maxFlipped},
               {"before_finish",
                {{"angle_degrees", r.residuals.maxAngleDegrees},
                 {"length_ratio", r.residuals.maxLengthRatio},
                 {"translation", r.residuals.maxTranslation},
                 {"singularity", r.residuals.maxSingularity}}},
               {"finish",
                {{"seam_segments", f.seamSegments},
                 {"free_integers", f.freeIntegers},
                 {"translation_rounding", f.translationRounding},
                 {"cone_rounding", f.coneRounding},
                 {"max_uv_change", f.maxUvChange},
                 {"seamless_residual", f.seamlessResidual},
                 {"integer_residual", f.integerResidual},
                 {"cones_before_cancellation", f.conesBeforeCancellation},
                 {"cancelled_dipoles", f.cancelledDipoles},
                 {"cones", f.singularVertices.size()},
                 {"index_sum4", f.indexSum4},
                 {"separated_cone_pairs", f.separatedConePairs}}},
               {"seconds_newton",
                {{"assembly", assembly}, {"factorization", factorization}, {"solve", solve}, {"line_search", lineSearch}}}};
    secondsJson = {{"load", secondsLoad}, {"smooth", stage.secondsSmooth}, {"finish", stage.secondsFinish}, {"map", secondsMap}};
  } else {
    MiqCage cage = runMiqMap(load.mesh, o.scale, progress);
    FieldStage& stage = cage.field;
    MapStage& mapStage = cage.map;
    const MiqResult& map = mapStage.miq;
    const MapQuality& mapQuality = cage.mapQuality;
    secondsMap = cage.secondsMap;
    gridMap = map.map;
    edgeLength = map.edgeLength;
    singularities = stage.singularVertices.size();
    singularVertexList.assign(stage.singularVertices.begin(), stage.singularVertices.end());
    mapJson = {{"method", "miq"},
               {"flipped", mapQuality.flipped},
               {"adaptive", {{"max_ratio", o.scale.adaptive},
                             {"smallest_edge_factor", cage.sizing.smallestEdgeFactor},
                             {"largest_edge_factor", cage.sizing.largestEdgeFactor}}},
               {"cancelled_pairs", stage.cancellation.plan.pairs.size()},
               {"singularities_before_cancellation", stage.cancellation.singularitiesBefore},
               {"flipped_before_stiffening", map.flippedBeforeStiffening},
               {"separated_singular_pairs", map.separatedSingularPairs},
               {"wrong_turning_cones", measureConeTurning(load.mesh, map.map, stage.singularVertices, stage.field.indices.index4).wrongTurning.size()},
               {"cone_turning_repair", {{"wrong_before", map.coneTurning.wrongBefore}, {"repaired", map.coneTurning.repaired}, {"refused", map.coneTurning.refused}, {"solves", map.coneTurning.solves}, {"seconds", map.coneTurning.seconds}}},
               {"size", toJson(mapStage.size)},
               {"separated_boundary_pieces", map.separatedBoundaryPieces},
               {"flipped_before_repair", mapStage.repair.flippedBefore},
               {"repair_rounds", mapStage.repair.rounds},
               {"degenerate", mapQuality.degenerate},
               {"seamless_residual", mapQuality.seamlessResidual},
               {"integer_residual", mapQuality.integerResidual}};
    secondsJson = {{"load", secondsLoad},
                   {"field", stage.secondsGeometry + stage.secondsConstraints + stage.secondsField +
                                 stage.cancellation.seconds},
                   {"cut", stage.secondsCut},
                   {"map", secondsMap}};
    // The edges the map put on iso-lines: relaxed vertices slide along them.
    if (o.scale.features) featureEdges = stage.constraints.featureEdge;
    if (!o.session.empty()) {
      sessionField = std::make_unique<FieldStage>(std::move(stage));
      sessionMap = std::make_unique<MapStage>(std::move(mapStage));
    }
  }

  t = Clock::now();
  QuadExtractionStage quads = runQuadExtraction(load.mesh, gridMap);
  const double secondsExtract = since(t);
  progress("extract (" + std::to_string(quads.quads.n_faces()) + " faces)", secondsExtract);
  CageRelaxationOptions relaxOptions;
  relaxOptions.enabled = o.relax;
  relaxOptions.featureEdges = featureEdges;
  const CageRelaxationResult& relaxed = relaxQuadExtraction(load.mesh, quads, relaxOptions);
  if (relaxed.ran)
    progress("relax (" + std::to_string(relaxed.nearDegenerateBefore) + " -> " +
                 std::to_string(relaxed.nearDegenerateAfter) + " near-degenerate quads, " +
                 std::to_string(relaxed.movedVertices.size()) + " vertices moved)",
             relaxed.seconds);

  t = Clock::now();
  QuadMeshQuality quality = measureQuadMeshQuality(quads.quads, &load.mesh, {});
  const double secondsQuality = since(t);
  progress("quality", secondsQuality);
  if (quads.quads.n_faces() == 0)
    throw std::runtime_error(o.input + ": extraction produced no faces (" +
                             std::to_string(quads.report.defectTriangles.size()) + " defect triangles)");

  const auto& rs = quads.report.stats;
  const IrregularVertexOrigin irregular = classifyIrregularVertices(load.mesh, quads, singularVertexList);
  secondsJson["extract"] = secondsExtract;
  secondsJson["quality"] = secondsQuality;
  secondsJson["relax"] = relaxed.seconds;
  nlohmann::json j = {{"file", o.input},
                      {"output", o.output},
                      {"method", o.method},
                      {"target_faces", o.scale.edgeLength > 0 ? 0 : o.scale.faces},
                      {"edge_length", edgeLength},
                      {"singularities", singularities},
                      {"map", mapJson},
                      {"extraction", extractionJson(rs, quads.report.defectTriangles.size(), quads.report.repairedTriangles.size())},
                      {"quality", qualityJson(quality)},
                      {"relaxation",
                       {{"enabled", o.relax},
                        {"near_degenerate_before", relaxed.nearDegenerateBefore},
                        {"near_degenerate_after", relaxed.nearDegenerateAfter},
                        {"moved_vertices", relaxed.movedVertices.size()},
                        {"sliding_vertices", relaxed.slidingVertices},
                        {"fixed_vertices", relaxed.fixedVertices},
                        {"accepted_moves", relaxed.acceptedMoves},
                        {"largest_deviation_before", relaxed.largestDeviationBefore},
                        {"largest_deviation_after", relaxed.largestDeviationAfter}}},
                      {"irregular_origin",
                       {{"at_singularities", irregular.atSingularities},
                        {"near_repairs", irregular.nearRepairs},
                        {"elsewhere", irregular.elsewhere}}},
                      {"seconds", secondsJson}};
  if (!o.session.empty()) {
    t = Clock::now();
    SessionSettings settings;
    settings.targetFaces = o.scale.faces;
    settings.edgeLength = o.scale.edgeLength;
    settings.features = o.scale.features;
    settings.cancelPairs = o.scale.cancelPairs;
    settings.relaxCage = o.relax;
    Session session = sessionFromStages(std::move(sessionPoints), std::move(sessionTriangles), load.mesh, settings,
                                        *sessionField, *sessionMap, quads);
    saveSession(session, o.session);
    secondsJson["session"] = since(t);
    j["seconds"] = secondsJson;
    j["session"] = o.session;
  }
  writeMesh(quads.quads, o.output);
  if (!o.report.empty()) writeTextFileAtomically(o.report, j.dump(2) + "\n");
  if (!quads.report.clean())
    std::cerr << "warning: " << o.input << ": extraction left defects near " << quads.report.defectTriangles.size()
              << " triangles (" << rs.abortedFaces + rs.rejectedFaces << " faces not built, " << rs.nonQuads
              << " non-quads, " << rs.unwantedHoles << " holes; map had " << mapJson["flipped"].get<int>()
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
  CLI::App* cmd = app.add_subcommand("remesh", "Triangle mesh -> pure-quad cage (MIQ or smooth map + extraction)");
  cmd->add_option("mesh", o->input, "Triangle mesh")->required();
  cmd->add_option("-o,--output", o->output, "Quad mesh to write (.obj, .ply, .off)")->required();
  addCageScaleOptions(*cmd, o->scale, "Sharp feature edges become edge loops (miq)");
  cmd->add_option("--method", o->method, "Map: miq (cross field + mixed-integer map, default) or smooth "
                                         "(Newton schedule of seed 000 + exact integer-grid finish)")
      ->check(CLI::IsMember({"miq", "smooth"}));
  cmd->add_flag("!--cholmod", o->eigenSolver, "smooth: CHOLMOD instead of Eigen's SimplicialLLT for the Newton systems");
  cmd->add_flag("!--no-relax", o->relax, "Keep near-degenerate quads at their grid points (no relaxation)");
  cmd->add_option("--report", o->report, "Write the quality report (.json)");
  cmd->add_option("--save-session", o->session, "Write an editing session for quadcage comb (miq; binary .qcs)");
  cmd->add_flag("--json", o->json, "Print the report as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runRemesh(*o); }; });
}

}  // namespace quadcage::cli
