#pragma once
// The viewer application: screenshot mode (one frame off-screen, written as a PNG) and
// interactive mode (window, Dear ImGui panel, mouse navigation). Everything it shows
// comes from core: loading and validation (mesh/MeshIO.h), subdivision (subdiv/), the
// cross field, its singularities and the cut graph (field/, cut/), the MIQ integer-grid
// map and its quality (session/Pipeline.h, quality/), the quad cage and its quality
// (session/QuadExtractionStage.h, quality/QuadMeshQuality.h).
#include <Eigen/Core>
#include <optional>
#include <string>

#include "Camera.h"
#include "FieldData.h"
#include "MeshRenderer.h"
#include "ParamData.h"
#include "SmoothOptimizerData.h"

namespace quadcage::viewer {

// Exit codes of quadcage-viewer.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,   // the mesh cannot be loaded, subdivided or get a field, map or cage, the PNG cannot be written
  kExitUsage = 2,      // bad command line
  kExitNoWindow = 3,   // no display, no OpenGL 3.3 context, GL failure
};

struct ViewerOptions {
  std::string meshPath;        // empty: start with no mesh (interactive only)
  std::string screenshotPath;  // non-empty: screenshot mode
  std::string uiScreenshotPath;  // non-empty: interactive mode that writes the whole window
                                 // (panel included) after its first frames, then exits
  int width = 1024;            // screenshot size; initial window size otherwise
  int height = 768;
  bool sizeGiven = false;
  ViewPreset view = ViewPreset::Iso;
  // Camera adjustments after the fit (for close-ups): direction, look-at point, zoom.
  std::optional<Eigen::Vector2f> orbitDegrees;  // yaw, pitch; replaces the preset's direction
  std::optional<Eigen::Vector3f> target;
  float zoom = 1.0f;
  Shading shading = Shading::Smooth;
  bool wireframe = false;
  int subdivLevel = 0;         // 0..4
  bool limit = false;
  bool field = false;          // compute and show the cross field, singularities and cut graph
  FieldSettings fieldSettings;    // also the field under the map
  bool param = false;             // compute and show the MIQ integer-grid map
  ParamSettings paramSettings;
  ParamStyle paramStyle = ParamStyle::Lines;
  // Compute the quad cage (field + map + extraction + quality) and draw it; with it
  // subdivLevel / limit refine the cage, not the input.
  bool remesh = false;
  ParamSettings remeshSettings;
  CageMode cageMode = CageMode::Over;
  // The smooth optimizer's map (issue 6) after some iterations, drawn like the MIQ map;
  // interactive: the Smooth optimizer panel opened and stepped that far.
  bool smooth = false;
  SmoothViewSettings smoothSettings;
  // A folder written by `quadcage bake`: its cage.obj is the mesh, textured with the map
  // named bakeMap (empty: the first in maps.json).
  std::string bakeFolder;
  std::string bakeMap;
  // Comb (issue 7): a session file to brush (its mesh is the mesh), a file of input
  // events fed through the window's input handlers (then screenshotPath is the scene
  // after the last event, and the window closes), and where to write the session then.
  std::string sessionPath;
  std::string replayPath;
  std::string saveSessionPath;
};

// Runs the viewer; returns one of the exit codes. Messages go to stderr.
int runViewer(const ViewerOptions& options);

}  // namespace quadcage::viewer
