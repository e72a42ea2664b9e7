// quadcage comb SESSION --stroke STROKE.json: one brush operation of the comb tool
// (thesis 3.5) on a saved session. The stroke file holds world-space points in drawing
// order ({"points": [[x,y,z], ...], "radius": R}), each projected to the closest
// surface point. The region (faces within geodesic radius R of the stroke) is
// remeshed locally, validated, grown and retried, or rolled back. Every input is read
// and checked before any work; the session (in place, or -o) and the --export cage are
// written atomically and only when the operation succeeded.
// quadcage comb SESSION --feature-line LINE.json [--hard]: a drawn feature line
// (comb/FeatureLine.h; same file format) instead of a brush stroke (temporary home
// until the edit command takes it).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Commands.h"
#include "io/AtomicFile.h"
#include "io/InputFileError.h"
#include "mesh/MeshIO.h"
#include "session/SessionFeatureLine.h"
#include "session/SessionFile.h"

namespace quadcage::cli {

namespace {
struct CombOptions {
  std::string session, stroke, featureLine, output, exportPath;
  bool hard = false;
  double radius = 0;
  bool clear = false;
  std::string brush = "comb";
  bool json = false;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Stroke {
  std::vector<Vec3> points;
  double radius = 0;  // 0: not given
};

Stroke readStroke(const std::string& path, const std::string& what = "stroke") {
  std::ifstream in(path);
  if (!in) throw InputFileError(path, "cannot open the " + what + " file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputFileError(path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
    throw InputFileError(path, "a " + what + " is {\"points\": [[x,y,z], ...], \"radius\": R}");
  Stroke s;
  const auto& points = j["points"];
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputFileError(path, "point " + std::to_string(i) + " is not [x, y, z]");
    Vec3 v(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      throw InputFileError(path, "point " + std::to_string(i) + " is not finite");
    s.points.push_back(v);
  }
  if (s.points.size() < 2) throw InputFileError(path, "a " + what + " needs at least 2 points");
  if (j.contains("radius")) {
    if (!j["radius"].is_number() || !(j["radius"].get<double>() > 0) || !std::isfinite(j["radius"].get<double>()))
      throw InputFileError(path, "radius must be a positive number");
    s.radius = j["radius"].get<double>();
  }
  return s;
}

int runFeatureLine(const CombOptions& o);

int runComb(const CombOptions& o) {
  if (!o.featureLine.empty()) return runFeatureLine(o);
  if (o.stroke.empty()) throw std::invalid_argument("comb needs --stroke STROKE.json or --feature-line LINE.json");
  if (!o.exportPath.empty() && !isSupportedMeshExtension(o.exportPath))
    throw std::invalid_argument("--export " + o.exportPath + ": unsupported mesh format (use .obj, .ply, .off or .stl)");
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  const Stroke stroke = readStroke(o.stroke);
  Session session = loadSession(o.session);
  const double secondsLoad = since(t);
  progress("load", secondsLoad);

  t = Clock::now();
  SurfaceProjector projector(session.mesh);
  std::vector<SurfaceSample> samples = projectStroke(session.mesh, projector, stroke.points);
  const double secondsProject = since(t);

  BrushOptions brush;
  brush.kind = o.brush == "erase" ? BrushKind::Erase : o.brush == "reparameterize" ? BrushKind::Reparameterize : BrushKind::Comb;
  brush.radius = o.radius > 0 ? o.radius : stroke.radius;
  brush.keepConstraints = !o.clear;
  BrushResult r;
  try {
    r = applyBrush(session, samples, brush);
  } catch (const std::invalid_argument& e) {
    throw InputFileError(o.stroke, e.what());  // a stroke without a direction: bad input, not usage
  }
  const LocalRemeshResult& m = r.remesh;
  progress(std::string(toString(brush.kind)) + " (region " + std::to_string(m.regionFaces) + " faces, grown " +
               std::to_string(m.grown) + ")",
           m.seconds.total);

  const std::string output = o.output.empty() ? o.session : o.output;
  double secondsSave = 0;
  if (m.success) {
    t = Clock::now();
    saveSession(session, output);
    if (!o.exportPath.empty()) writeMesh(session.quads, o.exportPath);
    secondsSave = since(t);
  }
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : m.failures) failures.push_back(f);
  nlohmann::json j = {{"session", o.session},
                      {"output", m.success ? nlohmann::json(output) : nlohmann::json(nullptr)},
                      {"export", m.success && !o.exportPath.empty() ? nlohmann::json(o.exportPath) : nlohmann::json(nullptr)},
                      {"brush", toString(brush.kind)},
                      {"keep_constraints", brush.keepConstraints},
                      {"samples", samples.size()},
                      {"radius", r.radius},
                      {"path_faces", r.region.pathFaces.size()},
                      {"constrained_faces", r.directions.size()},
                      {"cleared_constraints", r.clearedConstraints},
                      {"region_faces", m.regionFaces},
                      {"grown", m.grown},
                      {"rolled_back", m.rolledBack},
                      {"success", m.success},
                      {"message", m.message},
                      {"failures", failures},
                      {"singularities", session.state.singularVertices.size()},
                      {"user_constraints", session.state.constraints.count(ConstraintSource::User)},
                      {"quads", {{"faces", session.quads.n_faces()}, {"non_quads", session.state.nonQuadFaces}}},
                      {"seconds",
                       {{"load", secondsLoad},
                        {"project", secondsProject},
                        {"region", m.seconds.region},
                        {"field", m.seconds.field},
                        {"cut", m.seconds.cut},
                        {"param", m.seconds.param},
                        {"extraction", m.seconds.extraction},
                        {"validation", m.seconds.validation},
                        {"remesh", m.seconds.total},
                        {"save", secondsSave}}}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else if (m.success) {
    std::cout << output << ": " << m.message << "; " << r.directions.size() << " constrained faces, "
              << session.quads.n_faces() << " quads\n";
  }
  if (!m.success) {
    std::cerr << "error: " << o.stroke << ": " << m.message << " (nothing written)\n";
    return kBadInput;
  }
  return kOk;
}
int runFeatureLine(const CombOptions& o) {
  if (!o.exportPath.empty() && !isSupportedMeshExtension(o.exportPath))
    throw std::invalid_argument("--export " + o.exportPath + ": unsupported mesh format (use .obj, .ply, .off or .stl)");
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  const Stroke line = readStroke(o.featureLine, "feature line");
  Session session = loadSession(o.session);
  const double secondsLoad = since(t);
  progress("load", secondsLoad);

  // Snapping: projection (points farther than 4 target edges from the surface are a
  // mistake), nearest vertices, shortest edge paths; a loop when the ends are within
  // one target edge.
  t = Clock::now();
  const double h = 1.0 / session.state.map.scale;
  FeatureLinePath path;
  try {
    SurfaceProjector projector(session.mesh);
    FeatureLineSnapOptions snap;
    snap.closeDistance = h;
    path = snapFeatureLine(session.mesh, projectFeatureLine(session.mesh, projector, line.points, 4 * h), snap);
  } catch (const std::invalid_argument& e) {
    throw InputFileError(o.featureLine, e.what());
  }
  const double secondsSnap = since(t);
  progress("snap (" + std::to_string(path.edges.size()) + " edges" + (path.closed ? ", closed" : "") + ")", secondsSnap);

  FeatureLineOptions options;
  options.hard = o.hard;
  options.radius = o.radius > 0 ? o.radius : line.radius;
  options.keepConstraints = !o.clear;
  FeatureLineResult r = applyFeatureLine(session, path, options);
  const LocalRemeshResult& m = r.remesh;
  progress(std::string(o.hard ? "hard" : "soft") + " feature line (region " + std::to_string(m.regionFaces) +
               " faces, grown " + std::to_string(m.grown) + ")",
           m.seconds.total);

  const std::string output = o.output.empty() ? o.session : o.output;
  double secondsSave = 0;
  if (m.success) {
    t = Clock::now();
    saveSession(session, output);
    if (!o.exportPath.empty()) writeMesh(session.quads, o.exportPath);
    secondsSave = since(t);
  }
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : m.failures) failures.push_back(f);
  nlohmann::json j = {{"session", o.session},
                      {"output", m.success ? nlohmann::json(output) : nlohmann::json(nullptr)},
                      {"export", m.success && !o.exportPath.empty() ? nlohmann::json(o.exportPath) : nlohmann::json(nullptr)},
                      {"feature_line", o.featureLine},
                      {"hard", o.hard},
                      {"keep_constraints", options.keepConstraints},
                      {"points", line.points.size()},
                      {"path_edges", path.edges.size()},
                      {"path_vertices", path.vertices.size()},
                      {"closed", path.closed},
                      {"radius", r.radius},
                      {"constrained_faces", r.directions.size()},
                      {"new_line_edges", r.newLineEdges},
                      {"cleared_constraints", r.clearedConstraints},
                      {"region_faces", m.regionFaces},
                      {"grown", m.grown},
                      {"rolled_back", m.rolledBack},
                      {"success", m.success},
                      {"message", m.message},
                      {"failures", failures},
                      {"line_residual", m.validation.lineResidual},
                      {"singularities", session.state.singularVertices.size()},
                      {"line_edges", session.state.constraints.lineEdges()},
                      {"feature_line_constraints", session.state.constraints.count(ConstraintSource::FeatureLine)},
                      {"quads", {{"faces", session.quads.n_faces()}, {"non_quads", session.state.nonQuadFaces}}},
                      {"seconds",
                       {{"load", secondsLoad},
                        {"snap", secondsSnap},
                        {"region", m.seconds.region},
                        {"field", m.seconds.field},
                        {"cut", m.seconds.cut},
                        {"param", m.seconds.param},
                        {"extraction", m.seconds.extraction},
                        {"validation", m.seconds.validation},
                        {"remesh", m.seconds.total},
                        {"save", secondsSave}}}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else if (m.success) {
    std::cout << output << ": " << m.message << "; " << (o.hard ? "hard" : "soft") << " feature line of "
              << path.edges.size() << " edges" << (path.closed ? " (closed)" : "") << ", " << session.quads.n_faces()
              << " quads\n";
  }
  if (!m.success) {
    std::cerr << "error: " << o.featureLine << ": " << m.message << " (nothing written)\n";
    return kBadInput;
  }
  return kOk;
}
}  // namespace

void addCombCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<CombOptions>();
  CLI::App* cmd = app.add_subcommand("comb", "Brush the edge flow of a session (quadcage remesh --save-session)");
  cmd->add_option("session", o->session, "Session file")->required();
  auto stroke = cmd->add_option("--stroke", o->stroke, "Stroke: {\"points\": [[x,y,z], ...], \"radius\": R} (JSON)");
  auto line = cmd->add_option("--feature-line", o->featureLine,
                              "Feature line instead of a stroke (same format; a loop when its ends meet): the field "
                              "along it")
                  ->excludes(stroke);
  cmd->add_flag("--hard", o->hard, "With --feature-line: the line's edges also on iso-lines of the map (cage edges)")
      ->needs(line);
  cmd->add_option("--radius", o->radius, "Region radius in mesh units (default: the stroke's, else 12 target edge lengths)")
      ->check(CLI::PositiveNumber);
  auto keep = cmd->add_flag("--keep", "Keep the region's earlier stroke constraints (default)");
  cmd->add_flag("--clear", o->clear, "Clear the region's earlier stroke constraints first")->excludes(keep);
  cmd->add_option("--brush", o->brush, "comb (default), erase (clear stroke constraints) or reparameterize")
      ->check(CLI::IsMember({"comb", "erase", "reparameterize"}))
      ->excludes(line);
  cmd->add_option("-o,--output", o->output, "Session to write (default: the input session, replaced atomically)");
  cmd->add_option("--export", o->exportPath, "Write the new quad cage (.obj, .ply, .off)");
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runComb(*o); }; });
}

}  // namespace quadcage::cli
