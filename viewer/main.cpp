// quadcage-viewer [MESH] [--screenshot OUT.png] [--size WxH] [--view front|side|top|iso]
//                 [--shading flat|smooth] [--wireframe] [--subdiv LEVEL] [--limit]
//                 [--ui-screenshot OUT.png] [--field [miq|complex]] [--no-features]
//                 [--feature-angle DEG] [--no-curvature] [--curvature-threshold T] [--no-boundary]
//                 [--orbit YAW,PITCH] [--target X,Y,Z] [--zoom FACTOR]
//                 [--param [N]] [--param-edge-length L] [--param-features]
//                 [--param-style lines|checker|both] [--remesh [N]] [--cage over|alone]
//                 [--smooth [N]] [--smooth-iterations K] [--smooth-finish]
//                 [--bake FOLDER [--bake-map NAME]]
//                 [--session S.qcs] [--replay EVENTS.json [--save-session OUT.qcs]]
//
// Exit codes: 0 ok, 1 bad input (mesh cannot be loaded, subdivided or get a field, map or
// cage, PNG cannot be written), 2 bad usage, 3 no window / OpenGL failure (run under `xvfb-run -a`).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "ViewerApp.h"

namespace {

using quadcage::viewer::kExitUsage;

bool parseSize(const std::string& text, int* width, int* height) {
  static const std::regex pattern(R"(^\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*$)");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) return false;
  *width = std::stoi(match[1].str());
  *height = std::stoi(match[2].str());
  return *width > 0 && *height > 0 && *width <= 16384 && *height <= 16384;
}

bool endsWithPng(const std::string& path) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".png";
}

std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

int usageError(const CLI::App& app, const std::string& message) {
  std::cerr << "quadcage-viewer: " << message << "\n" << "Run with --help for more information.\n";
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  quadcage::viewer::ViewerOptions options;
  std::string size;
  std::string view = "iso";
  std::string shading = "smooth";
  std::string fieldSolver;
  std::vector<float> orbit, target;
  bool noFeatures = false, noCurvature = false, noBoundary = false;
  std::string paramFaces, paramStyle = "lines";
  double paramEdgeLength = 0;
  std::string remeshFaces, cageMode = "over";

  CLI::App app{"quadcage-viewer: look at a mesh, its validation report, its Catmull-Clark subdivision, its cross field and "
               "its integer-grid map and its quad cage.\n"
               "Without --screenshot it opens a window (left drag orbit, right/middle drag pan, wheel zoom, F fit).\n"
               "Exit codes: 0 ok, 1 bad input, 2 bad usage, 3 no window/OpenGL (run under xvfb-run -a)."};
  app.add_option("mesh", options.meshPath, "mesh file (.obj .off .ply .stl)");
  app.add_option("--screenshot", options.screenshotPath, "render one frame off-screen, write it to OUT.png, exit")
      ->type_name("OUT.png");
  app.add_option("--ui-screenshot", options.uiScreenshotPath,
                 "open the window, write it with its panel to OUT.png after the first frames, exit")
      ->type_name("OUT.png");
  app.add_option("--size", size, "image size (screenshot, default 1024x768) or window size")->type_name("WxH");
  app.add_option("--view", view, "camera preset (default iso)")
      ->check(CLI::IsMember({"front", "side", "top", "iso"}));
  app.add_option("--shading", shading, "surface shading (default smooth)")->check(CLI::IsMember({"flat", "smooth"}));
  app.add_flag("--wireframe", options.wireframe, "draw the mesh edges (polygon edges for polygon meshes)");
  app.add_option("--subdiv", options.subdivLevel, "Catmull-Clark levels through core (0-4)")
      ->check(CLI::Range(0, 4))
      ->type_name("LEVEL");
  app.add_flag("--limit", options.limit, "project the subdivided mesh onto the limit surface");
  app.add_option("--orbit", orbit, "camera direction instead of --view: yaw about +Y (0 = from +Z, 90 = from +X) "
                                   "and pitch (90 = from +Y), in degrees")
      ->delimiter(',')
      ->expected(2)
      ->type_name("YAW,PITCH");
  app.add_option("--target", target, "look at this point (after the fit; default the box centre)")
      ->delimiter(',')
      ->expected(3)
      ->type_name("X,Y,Z");
  app.add_option("--zoom", options.zoom, "magnify the fitted view by this factor (default 1)")
      ->check(CLI::Range(0.01, 1000.0))
      ->type_name("FACTOR");
  CLI::Option* field =
      app.add_option("--field", fieldSolver,
                     "compute and show core's cross field (solver miq, the default, or complex), its singularities "
                     "and cut graph; triangle meshes only")
          ->expected(0, 1)
          ->type_name("[miq|complex]")
          ->check(CLI::IsMember({"miq", "complex"}));
  // The field switches need --field or --param (checked after parsing).
  std::vector<CLI::Option*> fieldSwitches;
  fieldSwitches.push_back(app.add_flag("--no-features", noFeatures, "field: do not align to sharp features"));
  fieldSwitches.push_back(app.add_option("--feature-angle", options.fieldSettings.featureAngleDegrees,
                                         "field: dihedral angle of sharp feature edges in degrees (default: core's, " +
                                             shortNumber(options.fieldSettings.featureAngleDegrees) + ")")
                              ->check(CLI::Range(0.0, 180.0))
                              ->type_name("DEG"));
  fieldSwitches.push_back(app.add_flag("--no-curvature", noCurvature, "field: no principal-curvature constraints"));
  fieldSwitches.push_back(
      app.add_option("--curvature-threshold", options.fieldSettings.curvatureThreshold,
                     "field: anisotropy a face needs for a curvature constraint (default: core's, " +
                         shortNumber(options.fieldSettings.curvatureThreshold) + ")")
          ->check(CLI::NonNegativeNumber)
          ->type_name("T"));
  fieldSwitches.push_back(app.add_flag("--no-boundary", noBoundary, "field: do not align to mesh boundaries"));
  CLI::Option* cancelPairs =
      app.add_option("--cancel-pairs", options.fieldSettings.cancelPairs,
                     "field: cancel opposite singularity pairs closer than D target edge lengths of the map "
                     "(--param / --remesh N or --param-edge-length; default 2000 quads), as remesh --cancel-pairs "
                     "(default " + shortNumber(options.fieldSettings.cancelPairs) + "); MIQ only")
          ->check(CLI::NonNegativeNumber)
          ->type_name("D");
  fieldSwitches.push_back(cancelPairs);
  fieldSwitches.push_back(app.add_flag_callback("--no-cancel-pairs", [&options] { options.fieldSettings.cancelPairs = 0; },
                                                "field: keep every singularity (as remesh --no-cancel-pairs)")
                              ->excludes(cancelPairs));
  CLI::Option* param =
      app.add_option("--param", paramFaces,
                     "compute and show core's MIQ integer-grid map at about N quads (default 2000) on the field "
                     "(the field switches apply); triangle meshes only")
          ->expected(0, 1)
          ->type_name("[N]");
  // --param-edge-length and --param-features need --param or --remesh (checked after parsing).
  CLI::Option* paramEdge = app.add_option("--param-edge-length", paramEdgeLength,
                                          "map (and cage): target quad edge length in mesh units instead of N")
                               ->check(CLI::PositiveNumber)
                               ->type_name("L");
  bool paramFeatures = false;
  CLI::Option* paramFeaturesOption =
      app.add_flag("--param-features", paramFeatures, "map (and cage): sharp feature edges on iso-lines too");
  app.add_option("--param-style", paramStyle, "map: integer grid lines (default), checkerboard or both")
      ->check(CLI::IsMember({"lines", "checker", "both"}))
      ->type_name("lines|checker|both");
  CLI::Option* remesh =
      app.add_option("--remesh", remeshFaces,
                     "compute and show core's quad cage at about N quads (default 2000): field, map, extraction and "
                     "quality (the field and map switches apply); with it --subdiv / --limit refine the cage; "
                     "triangle meshes only")
          ->expected(0, 1)
          ->type_name("[N]");
  std::string smoothFaces;
  CLI::Option* smooth =
      app.add_option("--smooth", smoothFaces,
                     "compute and show the smooth optimizer's map (issue 6) at about N quads (default 2000) as a "
                     "checkerboard (--param-style changes it); interactive: the Smooth optimizer panel, started; "
                     "triangle meshes only")
          ->expected(0, 1)
          ->type_name("[N]");
  app.add_option("--smooth-iterations", options.smoothSettings.iterations,
                 "smooth map: stop after K Newton iterations (default: the whole schedule)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("K")
      ->needs(smooth);
  app.add_flag("--smooth-finish", options.smoothSettings.finish,
               "smooth map: then the exact integer-grid finish, shown instead of the iterate")
      ->needs(smooth);
  app.add_option("--cage", cageMode, "cage: edges over the surface (default) or the cage alone, shaded flat")
      ->check(CLI::IsMember({"over", "alone"}))
      ->type_name("over|alone")
      ->needs(remesh);

  CLI::Option* bake = app.add_option("--bake", options.bakeFolder,
                                     "show a folder written by `quadcage bake`: its cage.obj textured with a baked map "
                                     "and the map's colour legend (no MESH: the folder's cage is the mesh)")
                          ->type_name("FOLDER");
  app.add_option("--bake-map", options.bakeMap,
                 "the baked map shown first (dirichlet, conformal, area, flip, deviation; default the first in "
                 "maps.json)")
      ->type_name("NAME")
      ->needs(bake);

  CLI::Option* sessionOption =
      app.add_option("--session", options.sessionPath,
                     "open a session file (`quadcage remesh --save-session`) to brush in the Comb section (no MESH: "
                     "the session's mesh is the mesh)")
          ->type_name("S.qcs");
  CLI::Option* replayOption =
      app.add_option("--replay", options.replayPath,
                     "feed the window a JSON file of mouse / keyboard events, then exit (with --screenshot: the scene "
                     "after the last event)")
          ->type_name("EVENTS.json");
  app.add_option("--save-session", options.saveSessionPath, "with --replay: write the session after the last event")
      ->type_name("OUT.qcs")
      ->needs(replayOption);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }

  if (!size.empty()) {
    if (!parseSize(size, &options.width, &options.height))
      return usageError(app, "--size must be WxH with 1..16384 pixels each, got '" + size + "'");
    options.sizeGiven = true;
  }
  options.view = *quadcage::viewer::parseViewPreset(view);
  options.shading = shading == "flat" ? quadcage::viewer::Shading::Flat : quadcage::viewer::Shading::Smooth;
  if (orbit.size() == 2) options.orbitDegrees = Eigen::Vector2f(orbit[0], orbit[1]);
  if (target.size() == 3) options.target = Eigen::Vector3f(target[0], target[1], target[2]);
  const bool wantRemesh = remesh->count() > 0;
  if (field->count() > 0 || param->count() > 0 || wantRemesh) {
    options.field = field->count() > 0;
    options.fieldSettings.solver =
        fieldSolver == "complex" ? quadcage::FieldSolverKind::Complex : quadcage::FieldSolverKind::Miq;
    options.fieldSettings.features = !noFeatures;
    options.fieldSettings.curvature = !noCurvature;
    options.fieldSettings.boundary = !noBoundary;
    // With --remesh the subdivision refines the cage; the overlays stay on the input.
    if ((options.subdivLevel > 0 || options.limit) && !wantRemesh)
      return usageError(app, std::string(options.field ? "--field" : "--param") +
                                 " is drawn on the triangle mesh: it excludes --subdiv and --limit");
  } else {
    for (const CLI::Option* s : fieldSwitches)
      if (s->count() > 0) return usageError(app, s->get_name() + " needs --field, --param or --remesh");
  }
  for (const CLI::Option* s : {paramEdge, paramFeaturesOption})
    if (s->count() > 0 && param->count() == 0 && !wantRemesh)
      return usageError(app, s->get_name() + " needs --param or --remesh");
  static const std::regex positiveCount(R"(^\s*\d{1,9}\s*$)");
  if (param->count() > 0) {
    options.param = true;
    if (!paramFaces.empty()) {
      if (!std::regex_match(paramFaces, positiveCount) || std::stoi(paramFaces) <= 0)
        return usageError(app, "--param takes a positive number of target faces, got '" + paramFaces +
                                   "' (put --param after MESH)");
      if (paramEdge->count() > 0) return usageError(app, "--param N and --param-edge-length exclude each other");
      options.paramSettings.targetFaces = std::stoi(paramFaces);
    }
    if (paramEdge->count() > 0) options.paramSettings.edgeLength = paramEdgeLength;
    options.paramSettings.features = paramFeatures;
    options.paramStyle = paramStyle == "checker" ? quadcage::viewer::ParamStyle::Checker
                         : paramStyle == "both"  ? quadcage::viewer::ParamStyle::Both
                                                 : quadcage::viewer::ParamStyle::Lines;
  }
  CLI::Option* paramStyleOption = app.get_option("--param-style");
  if (paramStyleOption->count() > 0 && param->count() == 0 && smooth->count() == 0)
    return usageError(app, "--param-style needs --param or --smooth");
  if (smooth->count() > 0) {
    if (param->count() > 0 || wantRemesh) return usageError(app, "--smooth excludes --param and --remesh");
    if (options.subdivLevel > 0 || options.limit)
      return usageError(app, "--smooth is drawn on the triangle mesh: it excludes --subdiv and --limit");
    options.smooth = true;
    if (!smoothFaces.empty()) {
      if (!std::regex_match(smoothFaces, positiveCount) || std::stoi(smoothFaces) <= 0)
        return usageError(app, "--smooth takes a positive number of target quads, got '" + smoothFaces +
                                   "' (put --smooth after MESH)");
      options.smoothSettings.targetFaces = std::stoi(smoothFaces);
    }
    options.paramStyle = paramStyle == "lines" ? quadcage::viewer::ParamStyle::Lines
                         : paramStyle == "both" ? quadcage::viewer::ParamStyle::Both
                                                : quadcage::viewer::ParamStyle::Checker;
    if (paramStyleOption->count() == 0) options.paramStyle = quadcage::viewer::ParamStyle::Checker;
  }
  if (wantRemesh) {
    options.remesh = true;
    if (!remeshFaces.empty()) {
      if (!std::regex_match(remeshFaces, positiveCount) || std::stoi(remeshFaces) <= 0)
        return usageError(app, "--remesh takes a positive number of target quads, got '" + remeshFaces +
                                   "' (put --remesh after MESH)");
      if (paramEdge->count() > 0) return usageError(app, "--remesh N and --param-edge-length exclude each other");
      options.remeshSettings.targetFaces = std::stoi(remeshFaces);
    }
    if (paramEdge->count() > 0) options.remeshSettings.edgeLength = paramEdgeLength;
    options.remeshSettings.features = paramFeatures;
    options.cageMode = cageMode == "alone" ? quadcage::viewer::CageMode::Alone : quadcage::viewer::CageMode::Over;
  }
  // The cancellation's target edge: the map's or the cage's scale.
  const quadcage::viewer::ParamSettings& scale = options.remesh && !options.param ? options.remeshSettings : options.paramSettings;
  options.fieldSettings.mapFaces = scale.targetFaces;
  options.fieldSettings.mapEdgeLength = scale.edgeLength;
  if (bake->count() > 0) {
    if (!options.meshPath.empty()) return usageError(app, "--bake shows the folder's own cage.obj: give no MESH");
    if (field->count() > 0 || param->count() > 0 || wantRemesh || smooth->count() > 0 || options.subdivLevel > 0 ||
        options.limit)
      return usageError(app, "--bake shows baked maps on their cage: it excludes --field, --param, --remesh, --smooth, "
                             "--subdiv and --limit");
    options.meshPath = (std::filesystem::path(options.bakeFolder) / "cage.obj").string();
  }
  if (sessionOption->count() > 0) {
    if (!options.meshPath.empty() || bake->count() > 0)
      return usageError(app, "--session brings its own mesh: give no MESH or --bake");
    if (field->count() > 0 || param->count() > 0 || wantRemesh || smooth->count() > 0 || options.subdivLevel > 0 ||
        options.limit)
      return usageError(app, "--session shows the session's cage: it excludes --field, --param, --remesh, --smooth, "
                             "--subdiv and --limit");
    options.meshPath = options.sessionPath;
  }
  if (sessionOption->count() > 0 && !options.screenshotPath.empty() && replayOption->count() == 0)
    return usageError(app, "--session with --screenshot needs --replay (the image is taken after the events)");
  if (replayOption->count() > 0 && !options.uiScreenshotPath.empty())
    return usageError(app, "--replay writes its image with --screenshot, not --ui-screenshot");
  if (!options.screenshotPath.empty()) {
    if (options.meshPath.empty()) return usageError(app, "--screenshot needs a MESH file (or --bake FOLDER)");
    if (!options.uiScreenshotPath.empty()) return usageError(app, "--screenshot and --ui-screenshot exclude each other");
  }
  for (const std::string* path : {&options.screenshotPath, &options.uiScreenshotPath})
    if (!path->empty() && !endsWithPng(*path))
      return usageError(app, "screenshots are PNG files: the path must end in .png, got '" + *path + "'");
  return quadcage::viewer::runViewer(options);
}
