// quadcage edit SESSION --move-singularity A B | --merge V1,V2,... [--at V] |
// --split V [--to A,B] | --delete-pair A B | --pin | --unpin | --feature-line LINE.json
// [--hard] [--free-singularities] [--loop-placements circle,spread,...]: one operation on a saved session (issue 9): on its singularities, each a
// local remeshing operation with index targets (edit/SingularityEdit.h), or a drawn
// feature line (comb/FeatureLine.h), that validates, grows and retries, or rolls back. A vertex is an id or a point "x,y,z" snapped to the nearest mesh vertex (in a
// list, points are separated by ';'). Every input is read and checked before any
// work; the session (in place, or -o) and the --export cage are written atomically and
// only when the operation succeeded.
//
// Adding an operation: one more flag in addEditCommand, one more branch in
// runOperation that fills an Outcome (its LocalRemeshResult, its EditKind and its own
// JSON fields); loading, saving, export and the common JSON are shared.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "SessionOutcome.h"
#include "StrokeFile.h"
#include "edit/SurfacePaths.h"
#include "field/CrossFieldSolver.h"
#include "io/InputFileError.h"
#include "mesh/MeshIO.h"
#include "session/SessionFeatureLine.h"
#include "session/SessionFile.h"

namespace quadcage::cli {

namespace {
struct EditOptions {
  std::string session, output, exportPath;
  std::vector<std::string> move, deletePair;
  std::string merge, at, split, to;
  bool pin = false, unpin = false;
  std::string featureLine, loopPlacements;
  bool hard = false, clear = false, freeSingularities = false;
  double radius = 0;
  bool json = false, quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::string> splitOn(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

bool parseInteger(const std::string& s, long& value) {
  if (s.empty()) return false;
  size_t used = 0;
  try {
    value = std::stol(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size();
}

// A vertex given on the command line: an id, or "x,y,z" snapped to the nearest vertex.
struct VertexArgument {
  int vertex = -1;
  bool snapped = false;
  double snapDistance = 0;
};

VertexArgument parseVertex(const Session& s, const std::string& option, const std::string& text) {
  VertexArgument v;
  long id = 0;
  if (parseInteger(text, id)) {
    if (id < 0 || id >= static_cast<long>(s.mesh.n_vertices()))
      throw std::invalid_argument(option + " " + text + ": no vertex " + text + " (the session's mesh has " +
                                  std::to_string(s.mesh.n_vertices()) + " vertices)");
    v.vertex = static_cast<int>(id);
    return v;
  }
  const std::vector<std::string> parts = splitOn(text, ',');
  Vec3 p;
  bool ok = parts.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    size_t used = 0;
    try {
      p[i] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && used == parts[i].size() && std::isfinite(p[i]);
  }
  if (!ok) throw std::invalid_argument(option + " " + text + ": a vertex is an id or a point x,y,z");
  v.vertex = nearestVertex(s.mesh, p);
  v.snapped = true;
  v.snapDistance = (s.mesh.point(s.mesh.vertex_handle(v.vertex)) - p).norm();
  return v;
}

// A list: ids separated by ',' or points separated by ';'.
std::vector<VertexArgument> parseVertexList(const Session& s, const std::string& option, const std::string& text) {
  std::vector<std::string> items = splitOn(text, text.find(';') != std::string::npos ? ';' : ',');
  if (text.find(';') == std::string::npos) {
    long id = 0;
    bool ids = true;
    for (const std::string& item : items) ids = ids && parseInteger(item, id);
    if (!ids) items = {text};  // one point
  }
  std::vector<VertexArgument> out;
  for (const std::string& item : items) out.push_back(parseVertex(s, option, item));
  return out;
}

nlohmann::json vertexJson(const VertexArgument& v) {
  nlohmann::json j = {{"vertex", v.vertex}};
  if (v.snapped) j["snap_distance"] = v.snapDistance;
  return j;
}

// What one operation did, for the shared output.
struct Outcome {
  EditKind kind = EditKind::MoveSingularity;
  LocalRemeshResult remesh;
  nlohmann::json details = nlohmann::json::object();
  double snapSeconds = -1;  // feature lines: snapping the points to an edge path
};

Outcome runSingularityEdit(Session& session, const EditOptions& o) {
  SingularityEditOptions edit;
  edit.corridorRadius = o.radius;
  nlohmann::json given = nlohmann::json::array();
  auto take = [&](const std::string& option, const std::string& text) {
    VertexArgument v = parseVertex(session, option, text);
    given.push_back(vertexJson(v));
    return v.vertex;
  };
  if (!o.move.empty()) {
    edit.kind = SingularityEditKind::Move;
    edit.vertices = {take("--move-singularity", o.move[0]), take("--move-singularity", o.move[1])};
  } else if (!o.merge.empty()) {
    edit.kind = SingularityEditKind::Merge;
    for (const VertexArgument& v : parseVertexList(session, "--merge", o.merge)) {
      edit.vertices.push_back(v.vertex);
      given.push_back(vertexJson(v));
    }
    if (!o.at.empty()) edit.mergeAt = parseVertex(session, "--at", o.at).vertex;
  } else if (!o.split.empty()) {
    edit.kind = SingularityEditKind::Split;
    edit.vertices = {take("--split", o.split)};
    if (!o.to.empty())
      for (const VertexArgument& v : parseVertexList(session, "--to", o.to)) edit.splitTo.push_back(v.vertex);
  } else if (!o.deletePair.empty()) {
    edit.kind = SingularityEditKind::DeletePair;
    edit.vertices = {take("--delete-pair", o.deletePair[0]), take("--delete-pair", o.deletePair[1])};
  } else {
    edit.kind = o.pin ? SingularityEditKind::Pin : SingularityEditKind::Unpin;
  }
  SingularityEditResult r = editSingularities(session, edit);  // invalid_argument: usage (exit 2)
  Outcome out;
  out.kind = editKindOf(edit.kind);
  nlohmann::json targets = nlohmann::json::array();
  for (const IndexTarget& t : r.targets) targets.push_back({{"vertex", t.vertex}, {"index", t.index4 / 4.0}, {"index4", t.index4}});
  out.details = {{"vertices", given}, {"targets", targets}, {"path_vertices", r.path.size()}};
  if (edit.kind == SingularityEditKind::Merge) out.details["merge_at"] = r.mergeAt;
  if (edit.kind == SingularityEditKind::Split) out.details["split_to"] = r.splitTo;
  if (edit.kind == SingularityEditKind::Pin) {
    out.details["pinned"] = r.pinned;
    out.details["boundary_singularities"] = r.boundarySingularities;
  }
  if (edit.kind == SingularityEditKind::Unpin) out.details["unpinned"] = r.unpinned;
  out.remesh = std::move(r.remesh);
  return out;
}

// Snapping (projection: points farther than 4 target edges from the surface are a
// mistake; nearest vertices; shortest edge paths; a loop when the ends are within one
// target edge), then the line as a local operation.
Outcome runFeatureLineEdit(Session& session, const EditOptions& o, const Stroke& line) {
  auto t = Clock::now();
  const double h = 1.0 / session.state.map.scale;
  FeatureLinePath path;
  try {
    FeatureLineSnapOptions snap;
    snap.closeDistance = h;
    path = snapFeatureLine(session.mesh,
                           projectFeatureLine(session.mesh, session.projector.of(session.mesh), line.points, 4 * h),
                           snap);
  } catch (const std::invalid_argument& e) {
    throw InputFileError(o.featureLine, e.what());
  }
  const double secondsSnap = since(t);
  FeatureLineOptions options;
  options.hard = o.hard;
  options.radius = o.radius > 0 ? o.radius : line.radius;
  options.keepConstraints = !o.clear;
  options.keepSingularities = !o.freeSingularities;
  if (!o.loopPlacements.empty()) {
    std::string why;
    if (!parseLoopPlacements(o.loopPlacements, options.loopPlacements, why))
      throw std::invalid_argument("--loop-placements " + o.loopPlacements + ": " + why);
  }
  FeatureLineResult r = applyFeatureLine(session, path, options);
  Outcome out;
  out.kind = EditKind::FeatureLine;
  out.details = {{"feature_line", o.featureLine},
                 {"hard", o.hard},
                 {"keep_constraints", options.keepConstraints},
                 {"points", line.points.size()},
                 {"path_edges", path.edges.size()},
                 {"path_vertices", path.vertices.size()},
                 {"closed", path.closed},
                 {"radius", r.radius},
                 {"constrained_faces", r.directions.size()},
                 {"directions", r.directionsKind},
                 {"directions_tried", r.directionTries},
                 {"new_line_edges", r.newLineEdges},
                 {"cleared_constraints", r.clearedConstraints},
                 {"line_residual", r.remesh.validation.lineResidual},
                 {"line_edges", session.state.constraints.lineEdges()},
                 {"feature_line_constraints", session.state.constraints.count(ConstraintSource::FeatureLine)}};
  nlohmann::json allowed = nlohmann::json::array();
  for (LoopPlacement p : options.loopPlacements) allowed.push_back(toString(p));
  if (r.loop)
    out.details["loop"] = {{"placements_allowed", allowed},
                           {"index", quarterIndexString(r.loopIndex4)},
                           {"singularities", r.loopSingularities},
                           {"singularity_index4", r.loopSingularIndex4},
                           {"placement", r.loopPlacement},
                           {"placements_tried", r.loopPlacements},
                           {"index_targets", r.loopTargets.size()},
                           {"message", r.loopMessage}};
  out.snapSeconds = secondsSnap;
  out.remesh = std::move(r.remesh);
  return out;
}

int operationCount(const EditOptions& o) {
  return !o.move.empty() + !o.merge.empty() + !o.split.empty() + !o.deletePair.empty() + o.pin + o.unpin +
         !o.featureLine.empty();
}

int runEdit(const EditOptions& o) {
  if (operationCount(o) != 1)
    throw std::invalid_argument(
        "give exactly one operation (--move-singularity, --merge, --split, --delete-pair, --pin, --unpin, --feature-line)");
  if (o.hard && o.featureLine.empty()) throw std::invalid_argument("--hard goes with --feature-line");
  if (o.clear && o.featureLine.empty()) throw std::invalid_argument("--clear goes with --feature-line");
  if (o.freeSingularities && o.featureLine.empty()) throw std::invalid_argument("--free-singularities goes with --feature-line");
  if (!o.loopPlacements.empty() && (o.featureLine.empty() || !o.hard))
    throw std::invalid_argument("--loop-placements goes with --feature-line --hard");
  if (!o.loopPlacements.empty()) {  // checked before the heavy load
    std::vector<LoopPlacement> placements;
    std::string why;
    if (!parseLoopPlacements(o.loopPlacements, placements, why))
      throw std::invalid_argument("--loop-placements " + o.loopPlacements + ": " + why);
  }
  if (!o.at.empty() && o.merge.empty()) throw std::invalid_argument("--at goes with --merge");
  if (!o.to.empty() && o.split.empty()) throw std::invalid_argument("--to goes with --split");
  if (!o.exportPath.empty() && !isSupportedMeshExtension(o.exportPath))
    throw std::invalid_argument("--export " + o.exportPath + ": unsupported mesh format (use .obj, .ply, .off or .stl)");
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  Stroke line;
  if (!o.featureLine.empty()) line = readStroke(o.featureLine, "feature line");  // checked before the heavy load
  Session session = loadSession(o.session);
  const double secondsLoad = since(t);
  progress("load", secondsLoad);

  Outcome out = o.featureLine.empty() ? runSingularityEdit(session, o) : runFeatureLineEdit(session, o, line);
  if (out.snapSeconds >= 0)
    progress("snap (" + std::to_string(out.details["path_edges"].get<size_t>()) + " edges" +
                 (out.details["closed"].get<bool>() ? ", closed" : "") + ")",
             out.snapSeconds);
  const LocalRemeshResult& m = out.remesh;
  progress(std::string(toString(out.kind)) + " (region " + std::to_string(m.regionFaces) + " faces, grown " +
               std::to_string(m.grown) + ")",
           m.seconds.total);

  const SessionOutcomePaths paths{o.session, o.output, o.exportPath};
  const std::string output = paths.written();
  const double secondsSave = writeSessionOutcome(session, m, paths);
  nlohmann::json j = sessionOutcomeJson(session, m, paths, secondsLoad, secondsSave);
  j["operation"] = toString(out.kind);
  j["index_targets"] = userIndexTargets(session).size();  // the user's; not the pair cancellation's
  j["cancellation_targets"] = standingCancellationTargets(session).size();
  j.update(out.details);
  if (out.snapSeconds >= 0) j["seconds"]["snap"] = out.snapSeconds;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else if (m.success) {
    std::cout << output << ": " << toString(out.kind) << ": " << m.message << "; "
              << session.state.singularVertices.size() << " singularities, " << session.quads.n_faces() << " quads\n";
  }
  if (!m.success) {
    std::cerr << "error: " << o.session << ": " << toString(out.kind) << ": " << m.message << " (nothing written)\n";
    return kBadInput;
  }
  return kOk;
}
}  // namespace

void addEditCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<EditOptions>();
  CLI::App* cmd = app.add_subcommand(
      "edit", "Move, merge, split, delete or pin the singularities of a session, or draw a feature line on it");
  cmd->add_option("session", o->session, "Session file (quadcage remesh --save-session)")->required();
  auto move = cmd->add_option("--move-singularity", o->move, "Move the singularity at vertex A to vertex B (id or x,y,z)")
                  ->expected(2);
  auto merge = cmd->add_option("--merge", o->merge, "Merge singularities V1,V2,... (ids; points separated by ';')");
  cmd->add_option("--at", o->at, "--merge: the vertex to merge into (default: nearest the geodesic centre)");
  auto split = cmd->add_option("--split", o->split, "Split the singularity at V (|index| >= 1/2) into two");
  cmd->add_option("--to", o->to, "--split: the two vertices A,B (default: along the field, one target edge either side)");
  auto pair = cmd->add_option("--delete-pair", o->deletePair, "Cancel the singularities at A and B (opposite indices)")
                  ->expected(2);
  auto pin = cmd->add_flag("--pin", o->pin, "Pin every singularity (later strokes cannot move them)");
  auto unpin = cmd->add_flag("--unpin", o->unpin, "Clear every index target");
  auto line = cmd->add_option("--feature-line", o->featureLine,
                              "Draw a feature line ({\"points\": [[x,y,z], ...]}, a loop when its ends meet): the "
                              "field along it");
  cmd->add_flag("--hard", o->hard, "--feature-line: its edges also on iso-lines of the map (a chain of cage edges)");
  auto keep = cmd->add_flag("--keep", "--feature-line: keep the region's earlier stroke constraints (default)");
  cmd->add_flag("--clear", o->clear, "--feature-line: clear the region's earlier stroke constraints first")->excludes(keep);
  cmd->add_flag("--free-singularities", o->freeSingularities,
                "--feature-line: the line may move or cancel any singularity of its region (default: only those within one "
                "target edge of it)");
  cmd->add_option("--loop-placements", o->loopPlacements,
                  "--feature-line --hard, a loop: where its interior's singularities may go, tried in this order "
                  "(circle, spread, merged, inset; default circle,spread,inset: merged puts valence-2 or valence-6 "
                  "vertices in the cage)");
  std::vector<CLI::Option*> ops = {move, merge, split, pair, pin, unpin, line};
  for (CLI::Option* a : ops)
    for (CLI::Option* b : ops)
      if (a != b) a->excludes(b);
  cmd->add_option("--radius", o->radius,
                  "Region radius around the path in mesh units (default: 2.5 target edge lengths for singularity "
                  "operations; for a feature line the file's radius, else 12)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", o->output, "Session to write (default: the input session, replaced atomically)");
  cmd->add_option("--export", o->exportPath, "Write the new quad cage (.obj, .ply, .off)");
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runEdit(*o); }; });
}

}  // namespace quadcage::cli
