// quadcage comb SESSION --stroke STROKE.json: one brush operation of the comb tool
// (thesis 3.5) on a saved session. The stroke file holds world-space points in drawing
// order ({"points": [[x,y,z], ...], "radius": R}), each projected to the closest
// surface point. The region (faces within geodesic radius R of the stroke) is
// remeshed locally, validated, grown and retried, or rolled back. Every input is read
// and checked before any work; the session (in place, or -o) and the --export cage are
// written atomically and only when the operation succeeded.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Commands.h"
#include "SessionOutcome.h"
#include "StrokeFile.h"
#include "io/AtomicFile.h"
#include "io/InputFileError.h"
#include "mesh/MeshIO.h"
#include "session/SessionFile.h"

namespace quadcage::cli {

namespace {
struct CombOptions {
  std::string session, stroke, output, exportPath;
  double radius = 0;
  bool clear = false;
  std::string brush = "comb";
  bool json = false;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }


int runComb(const CombOptions& o) {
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
  std::vector<SurfaceSample> samples = projectStroke(session.mesh, session.projector.of(session.mesh), stroke.points);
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

  const SessionOutcomePaths paths{o.session, o.output, o.exportPath};
  const std::string output = paths.written();
  const double secondsSave = writeSessionOutcome(session, m, paths);
  nlohmann::json j = sessionOutcomeJson(session, m, paths, secondsLoad, secondsSave);
  j.update({{"brush", toString(brush.kind)},
            {"keep_constraints", brush.keepConstraints},
            {"samples", samples.size()},
            {"radius", r.radius},
            {"path_faces", r.region.pathFaces.size()},
            {"constrained_faces", r.directions.size()},
            {"cleared_constraints", r.clearedConstraints},
            {"user_constraints", session.state.constraints.count(ConstraintSource::User)}});
  j["seconds"]["project"] = secondsProject;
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
}  // namespace

void addCombCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<CombOptions>();
  CLI::App* cmd = app.add_subcommand("comb", "Brush the edge flow of a session (quadcage remesh --save-session)");
  cmd->add_option("session", o->session, "Session file")->required();
  cmd->add_option("--stroke", o->stroke, "Stroke: {\"points\": [[x,y,z], ...], \"radius\": R} (JSON)")->required();
  cmd->add_option("--radius", o->radius, "Region radius in mesh units (default: the stroke's, else 12 target edge lengths)")
      ->check(CLI::PositiveNumber);
  auto keep = cmd->add_flag("--keep", "Keep the region's earlier stroke constraints (default)");
  cmd->add_flag("--clear", o->clear, "Clear the region's earlier stroke constraints first")->excludes(keep);
  cmd->add_option("--brush", o->brush, "comb (default), erase (clear stroke constraints) or reparameterize")
      ->check(CLI::IsMember({"comb", "erase", "reparameterize"}));
  cmd->add_option("-o,--output", o->output, "Session to write (default: the input session, replaced atomically)");
  cmd->add_option("--export", o->exportPath, "Write the new quad cage (.obj, .ply, .off)");
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runComb(*o); }; });
}

}  // namespace quadcage::cli
