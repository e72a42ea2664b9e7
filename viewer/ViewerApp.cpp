#include "ViewerApp.h"

// GL first (prototypes), then GLFW without its own GL include.
#include "GL.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <future>
#include <iterator>
#include <sstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "BakeData.h"
#include "BakeRenderer.h"
#include "BrushData.h"
#include "BrushRenderer.h"
#include "CageRenderer.h"
#include "EditData.h"
#include "LiveBrush.h"
#include "FieldPreview.h"
#include "LoadedMesh.h"
#include "Offscreen.h"
#include "ParamPreview.h"
#include "SmoothOptimizer.h"
#include "ParamRenderer.h"
#include "RemeshPreview.h"
#include "Scene.h"
#include "Screenshot.h"
#include "SelectionRenderer.h"
#include "Style.h"
#include "SubdivisionPreview.h"
#include "Window.h"
#include "mesh/MeshIO.h"
#include "mesh/PolygonSoup.h"
#include "mesh/Validation.h"
#include "comb/FeatureLine.h"
#include "edit/SingularityEdit.h"
#include "session/SessionFeatureLine.h"
#include "session/SessionFile.h"

namespace quadcage::viewer {

namespace {

std::string baseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

SubdivisionSettings settingsFrom(const ViewerOptions& options) { return {options.subdivLevel, options.limit}; }

// The camera of the command line: preset (or --orbit) direction, fitted to the box,
// then --target and --zoom.
void setupCamera(Camera& camera, const ViewerOptions& options, const RenderData& box, float aspect) {
  camera.setPreset(options.view);
  if (options.orbitDegrees) camera.setOrbit(options.orbitDegrees->x(), options.orbitDegrees->y());
  camera.fit(box.boxMin, box.boxMax, aspect);
  if (options.target) camera.setTarget(*options.target);
  camera.magnify(options.zoom);
}

std::string indexText(int index4) {
  if (index4 % 4 == 0) return (index4 > 0 ? "+" : "") + std::to_string(index4 / 4);
  return (index4 > 0 ? "+" : "-") + std::to_string(std::abs(index4)) + "/4";
}

// "valence 3 (index +1/4)" for interior singularities, "boundary, index -1/4" otherwise.
std::string singularityLabel(const SingularityCount& c) {
  if (c.boundary) return "boundary, index " + indexText(c.index4);
  return "valence " + std::to_string(valenceOfIndex4(c.index4)) + " (index " + indexText(c.index4) + ")";
}

// One line for the terminal after a --field screenshot.
std::string fieldSummary(const std::string& path, const FieldOutput& f) {
  char text[256];
  std::snprintf(text, sizeof text, "%s: field (%s) on %zu faces: energy %.6g, %d singularities, index sum %.4g",
                baseName(path).c_str(), toString(f.settings.solver), f.faces, f.energy, f.singularities, f.indexSum);
  std::string line = text;
  for (const SingularityCount& c : f.counts) line += "; " + singularityLabel(c) + ": " + std::to_string(c.count);
  std::snprintf(text, sizeof text,
                "; constraints: boundary %d, feature %d, curvature %d; cut: %d disk + %d singularity edges; %.2f s",
                f.constraintBoundary, f.constraintFeature, f.constraintCurvature, f.diskCutEdges,
                f.singularityCutEdges, f.totalSeconds);
  line += text;
  if (f.settings.cancelPairs > 0) {
    std::snprintf(text, sizeof text, "; close pairs (< %g h at %d quads) cancelled: %d (%d singularities before)",
                  static_cast<double>(f.settings.cancelPairs), f.settings.mapFaces, f.cancelledPairs,
                  f.singularitiesBeforeCancellation);
    line += text;
    if (!f.cancellationMessage.empty()) line += " (refused: " + f.cancellationMessage + ")";
  }
  return line;
}

// One line for the terminal after a --param screenshot.
std::string paramSummary(const std::string& path, const ParamOutput& p) {
  char text[512];
  std::snprintf(text, sizeof text,
                "%s: map on %zu faces, edge length %.4g (%.0f grid cells), %d singularities: %d flipped (%d before "
                "stiffening, %d rounds), %d degenerate, seamless residual %.3g, integer residual %.3g; ",
                baseName(path).c_str(), p.faces, p.edgeLength, p.mapArea, p.field.singularities, p.flipped,
                p.flippedBeforeStiffening, p.stiffeningRounds, p.degenerate, p.seamlessResidual, p.integerResidual);
  return text + paramTimings(p);
}

// One line for the terminal after a --smooth screenshot.
std::string smoothSummary(const std::string& path, const SmoothSnapshot& sm) {
  char text[512];
  std::snprintf(text, sizeof text,
                "%s: smooth map after %d iterations (stage %d/%d %s%s), edge length %.4g: %d flipped (max over "
                "iterates %d), min det J %.3g, seam angle %.3g deg, translation %.3g, %d cones off grid %.3g",
                baseName(path).c_str(), sm.iterations, std::min(sm.stage + 1, sm.stageCount), sm.stageCount, sm.stageName.c_str(),
                sm.finished ? ", schedule done" : "", sm.edgeLength, sm.flipped, sm.maxFlippedIterate, sm.minDet,
                sm.residuals.maxAngleDegrees, sm.residuals.maxTranslation, sm.residuals.singularVertices,
                sm.residuals.maxSingularity);
  std::string line = text;
  if (sm.exact) {
    std::snprintf(text, sizeof text, "; exact finish: %d cones, seamless %.2g, integral %.2g, %d folded before repair",
                  sm.exactCones, sm.exactSeamless, sm.exactInteger, sm.exactFlippedBeforeRepair);
    line += text;
  }
  return line;
}

// The bake folder and the map shown first: exit code, message on stderr. Unknown map
// names are a usage error (the folder lists the ones it has).
int loadBake(const ViewerOptions& options, std::optional<BakeView>* bake, int* mapIndex, MapTexture* texture) {
  try {
    *bake = loadBakeView(options.bakeFolder);
  } catch (const std::exception& e) {
    std::cerr << "cannot show the bake " << options.bakeFolder << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  *mapIndex = options.bakeMap.empty() ? 0 : (*bake)->findMap(options.bakeMap);
  if (*mapIndex < 0) {
    std::cerr << "quadcage-viewer: --bake-map " << options.bakeMap << ": " << options.bakeFolder << " has "
              << (*bake)->mapNames() << "\n";
    return kExitUsage;
  }
  try {
    *texture = loadMapTexture((*bake)->maps[static_cast<size_t>(*mapIndex)]);
  } catch (const std::exception& e) {
    std::cerr << "cannot show the bake " << options.bakeFolder << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// A session's mesh as the viewer's LoadedMesh, with core's validation report of the
// session's vertex / triangle lists (what a mesh file would have given).
LoadedMesh sessionMesh(const Session& session, const std::string& path) {
  LoadedMesh mesh;
  mesh.path = path;
  mesh.tri = session.mesh;
  PolygonSoup soup;
  soup.sourcePath = path;
  for (const Vec3& p : session.points) soup.positions.push_back({p[0], p[1], p[2]});
  for (const auto& t : session.triangles) soup.faces.push_back({t[0], t[1], t[2]});
  mesh.report = validateSoup(soup);
  return mesh;
}

// ---------------------------------------------------------------------------------
// Screenshot mode
// ---------------------------------------------------------------------------------

int runScreenshot(const ViewerOptions& options) {
  // Input first: a bad file is exit 1 even where no window can be opened.
  std::optional<LoadedMesh> mesh;
  try {
    mesh = loadMesh(options.meshPath);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const RenderData cageData = mesh->renderData();
  std::optional<FieldOutput> field;
  std::optional<ParamOutput> param;
  if (options.param) {
    if (!mesh->tri) {
      std::cerr << "cannot compute an integer-grid map of " << options.meshPath
                << ": it has polygons; maps are computed on triangle meshes only\n";
      return kExitBadInput;
    }
    try {
      param = computeParamView(*mesh->tri, options.fieldSettings, options.paramSettings);
    } catch (const std::exception& e) {
      std::cerr << "cannot compute the integer-grid map of " << options.meshPath << ": " << e.what() << "\n";
      return kExitBadInput;
    }
    if (options.field) field = param->field;  // the overlay of the field under the map
    std::cout << paramSummary(options.meshPath, *param) << "\n";
  }
  std::optional<SmoothSnapshot> smooth;
  if (options.smooth) {
    if (!mesh->tri) {
      std::cerr << "cannot compute a smooth map of " << options.meshPath
                << ": it has polygons; maps are computed on triangle meshes only\n";
      return kExitBadInput;
    }
    try {
      smooth = computeSmoothView(*mesh->tri, options.smoothSettings);
    } catch (const std::exception& e) {
      std::cerr << "cannot compute the smooth map of " << options.meshPath << ": " << e.what() << "\n";
      return kExitBadInput;
    }
    std::cout << smoothSummary(options.meshPath, *smooth) << "\n";
  }
  if (options.field && !param) {
    if (!mesh->tri) {
      std::cerr << "cannot compute a cross field of " << options.meshPath
                << ": it has polygons; fields are computed on triangle meshes only\n";
      return kExitBadInput;
    }
    try {
      field = computeFieldView(*mesh->tri, options.fieldSettings);
    } catch (const std::exception& e) {
      std::cerr << "cannot compute the cross field of " << options.meshPath << ": " << e.what() << "\n";
      return kExitBadInput;
    }
    std::cout << fieldSummary(options.meshPath, *field) << "\n";
  }
  std::optional<RemeshOutput> remesh;
  if (options.remesh) {
    if (!mesh->tri) {
      std::cerr << "cannot remesh " << options.meshPath
                << ": it has polygons; quad cages are computed from triangle meshes only\n";
      return kExitBadInput;
    }
    try {
      remesh = computeRemeshView(*mesh->tri, options.fieldSettings, options.remeshSettings);
    } catch (const std::exception& e) {
      std::cerr << "cannot remesh " << options.meshPath << ": " << e.what() << "\n";
      return kExitBadInput;
    }
    std::cout << baseName(options.meshPath) << ": " << remeshSummary(*remesh) << "\n";
  }
  std::optional<BakeView> bake;
  int bakeMap = 0;
  MapTexture bakeTexture;
  if (!options.bakeFolder.empty()) {
    if (int code = loadBake(options, &bake, &bakeMap, &bakeTexture); code != kExitOk) return code;
    std::cout << baseName(options.bakeFolder) << ": " << bake->draw.faces << " faces, map "
              << legendSummary(bake->maps[static_cast<size_t>(bakeMap)]) << "\n";
  }
  // --subdiv / --limit refine the cage when there is one, else the loaded mesh.
  std::optional<SubdivisionOutput> subdivided;
  const SubdivisionSettings settings = settingsFrom(options);
  if (!settings.isIdentity()) {
    try {
      subdivided = computeSubdivision(remesh ? *remesh->cage : *mesh->cage(), settings);
    } catch (const std::exception& e) {
      std::cerr << "cannot subdivide " << (remesh ? "the cage of " : "") << options.meshPath << ": " << e.what()
                << "\n";
      return kExitBadInput;
    }
  }

  Image image;
  try {
    WindowOptions windowOptions;
    windowOptions.width = 64;  // the image is rendered off-screen at the requested size
    windowOptions.height = 64;
    windowOptions.visible = false;
    windowOptions.samples = 0;
    Window window(windowOptions);
    MeshRenderer renderer;
    renderer.upload(subdivided && !remesh ? subdivided->render : cageData);
    std::optional<FieldRenderer> fieldRenderer;
    if (field) {
      fieldRenderer.emplace();
      fieldRenderer->upload(field->draw);
    }
    std::optional<ParamRenderer> paramRenderer;
    if (param || smooth) {
      paramRenderer.emplace();
      paramRenderer->upload(param ? param->draw : smooth->draw);
    }
    std::optional<CageRenderer> cageRenderer;
    if (remesh) {
      cageRenderer.emplace();
      cageRenderer->upload(remesh->draw, remesh->defects);
      if (subdivided) cageRenderer->uploadSubdivision(subdivided->render);
    }
    std::optional<BakeRenderer> bakeRenderer;
    if (bake) {
      bakeRenderer.emplace();
      bakeRenderer->upload(bake->draw);
      bakeRenderer->setMap(bakeTexture, legendColours(bake->maps[static_cast<size_t>(bakeMap)].colormap, 64));
    }
    Camera camera;
    setupCamera(camera, options, cageData, static_cast<float>(options.width) / static_cast<float>(options.height));
    DrawOptions draw;
    draw.shading = options.shading;
    draw.wireframe = options.wireframe;
    draw.paramStyle = options.paramStyle;
    draw.cage = options.cageMode;
    image = renderImage(renderer, fieldRenderer ? &*fieldRenderer : nullptr, paramRenderer ? &*paramRenderer : nullptr,
                        cageRenderer ? &*cageRenderer : nullptr, camera, draw, options.width, options.height,
                        bakeRenderer ? &*bakeRenderer : nullptr);
  } catch (const WindowError& e) {
    std::cerr << "quadcage-viewer: " << e.what() << "\n";
    return kExitNoWindow;
  } catch (const std::exception& e) {
    std::cerr << "quadcage-viewer: OpenGL failure: " << e.what() << "\n";
    return kExitNoWindow;
  }

  try {
    writePng(options.screenshotPath, image);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// ---------------------------------------------------------------------------------
// Interactive mode
// ---------------------------------------------------------------------------------

// Dear ImGui context + GLFW/OpenGL3 backends for one window, torn down in order.
class ImGuiLayer {
 public:
  explicit ImGuiLayer(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(window, true) || !ImGui_ImplOpenGL3_Init("#version 330 core")) {
      ImGui::DestroyContext();
      throw WindowError("cannot initialise Dear ImGui's GLFW/OpenGL3 backends");
    }
  }
  ~ImGuiLayer() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;
};

const ImVec4 kRed(1.0f, 0.45f, 0.40f, 1.0f);
const ImVec4 kYellow(1.0f, 0.85f, 0.35f, 1.0f);
const ImVec4 kGrey(0.65f, 0.65f, 0.68f, 1.0f);
const ImVec4 kGreen(0.55f, 0.90f, 0.55f, 1.0f);

ImVec4 severityColour(Severity severity) {
  // Error: refused; Repaired: fixed while loading; anything else (warnings): kept as is.
  if (severity == Severity::Error) return kRed;
  if (severity == Severity::Repaired) return kYellow;
  return kGrey;
}

void reportRow(const char* name, const std::string& value) {
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  ImGui::TextUnformatted(name);
  ImGui::TableSetColumnIndex(1);
  ImGui::TextUnformatted(value.c_str());
}

std::string yesNo(bool value) { return value ? "yes" : "no"; }

std::string formatDouble(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// Core's validation report, as is.
void drawReport(const ValidationReport& report) {
  if (ImGui::BeginTable("report", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    reportRow("file vertices / faces", std::to_string(report.fileVertices) + " / " + std::to_string(report.fileFaces));
    reportRow("vertices", std::to_string(report.vertices));
    reportRow("edges", std::to_string(report.edges));
    reportRow("triangles", std::to_string(report.faces));
    reportRow("components", std::to_string(report.components));
    reportRow("boundary loops", std::to_string(report.boundaryLoops));
    reportRow("Euler characteristic", std::to_string(report.eulerCharacteristic));
    reportRow("genus", std::to_string(report.genus));
    reportRow("manifold", yesNo(report.manifold));
    reportRow("orientable", yesNo(report.orientable));
    reportRow("signed volume", formatDouble(report.signedVolume));
    reportRow("bbox diagonal", formatDouble(report.bboxDiagonal));
    ImGui::EndTable();
  }
  if (report.problems.empty()) {
    ImGui::TextColored(kGreen, "no problems");
    return;
  }
  ImGui::Text("problems (%d):", static_cast<int>(report.problems.size()));
  if (ImGui::BeginTable("problems", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("kind");
    ImGui::TableSetupColumn("severity");
    ImGui::TableSetupColumn("count");
    ImGui::TableSetupColumn("first");
    ImGui::TableHeadersRow();
    for (const MeshProblem& problem : report.problems) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(severityColour(problem.severity), "%s", describeProblem(problem).c_str());
      ImGui::TableSetColumnIndex(1);
      ImGui::TextColored(severityColour(problem.severity), "%s", toString(problem.severity));
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%lld", static_cast<long long>(problem.count));
      ImGui::TableSetColumnIndex(3);
      if (problem.firstIndex >= 0)
        ImGui::Text("%s %lld", problem.element.c_str(), static_cast<long long>(problem.firstIndex));
    }
    ImGui::EndTable();
  }
}

class App {
 public:
  App(const ViewerOptions& options, std::optional<LoadedMesh> initial, std::optional<BakeView> bake = std::nullopt,
      int bakeMap = 0, const MapTexture* bakeTexture = nullptr, std::optional<Session> session = std::nullopt,
      std::vector<ReplayEvent> replay = {})
      : options_(options), window_(windowOptions(options)), imgui_(window_.handle()), replay_(std::move(replay)) {
    renderer_ = std::make_unique<MeshRenderer>();
    brushRenderer_ = std::make_unique<BrushRenderer>();
    lineRenderer_ = std::make_unique<BrushRenderer>();
    selectionRenderer_ = std::make_unique<SelectionRenderer>();
    if (bake && bakeTexture) {
      bake_ = std::move(bake);
      bakeRenderer_ = std::make_unique<BakeRenderer>();
      bakeRenderer_->upload(bake_->draw);
      showBakeMap(bakeMap, *bakeTexture);
    }
    fieldRenderer_ = std::make_unique<FieldRenderer>();
    paramRenderer_ = std::make_unique<ParamRenderer>();
    cageRenderer_ = std::make_unique<CageRenderer>();
    fieldUi_ = options.fieldSettings;
    if (fieldUi_.cancelPairs > 0) cancelPairsUi_ = fieldUi_.cancelPairs;
    draw_.shading = options.shading;
    draw_.wireframe = options.wireframe;
    draw_.paramStyle = options.paramStyle;
    draw_.cage = options.cageMode;
    camera_.setPreset(options.view);
    glfwSetWindowUserPointer(window_.handle(), this);
    glfwSetDropCallback(window_.handle(), &App::onDrop);
    // ImGui's backend installed its button and key callbacks: ours chain to them. The
    // replay calls the same mouseButton / cursorMoved / keyEvent handlers.
    glfwSetCursorPosCallback(window_.handle(), &App::onCursorPos);
    imguiMouseButton_ = glfwSetMouseButtonCallback(window_.handle(), &App::onMouseButton);
    imguiKey_ = glfwSetKeyCallback(window_.handle(), &App::onKey);
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    glInfo_ = std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
    if (initial) {
      pathInput_ = initial->path;
      setMesh(std::move(*initial));
      int width = 0, height = 0;
      window_.framebufferSize(&width, &height);
      setupCamera(camera_, options, cageRender_,
                  width > 0 && height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f);
      // With --remesh, --subdiv / --limit refine the cage (once it has arrived).
      if (options.remesh) {
        cageSubdivUi_ = settingsFrom(options);
        subdivideCage_ = !cageSubdivUi_.isIdentity();
      } else {
        subdivUi_ = settingsFrom(options);
      }
      requestSubdivision();
      // The Parametrization inputs (the Remesh section uses them too) start at --param's
      // scale, or --remesh's without --param.
      const ParamSettings& scale = options.param || !options.remesh ? options.paramSettings : options.remeshSettings;
      if (scale.edgeLength > 0) {
        paramByEdge_ = true;
        paramEdgeUi_ = static_cast<float>(scale.edgeLength);
      }
      paramFacesUi_ = scale.targetFaces;
      paramFeaturesUi_ = scale.features;
      if (options.remesh && remesh_) remesh_->request({fieldUi_, options.remeshSettings});
      // With --param the map's own field stage gives the overlay: no second field job.
      // Like a screenshot, --param without --field starts with the overlay switched
      // off (the Cross field toggles bring it back).
      if (options.param) {
        requestParam();
        if (!options.field) draw_.crosses = draw_.singularities = draw_.cut = false;
      } else if (options.field) {
        requestField();
      }
      // --smooth: the Smooth optimizer panel started and stepped K times (or run
      // through the schedule), the finish asked for once the steps are done.
      if (options.smooth && smooth_) {
        smoothFacesUi_ = options.smoothSettings.targetFaces;
        smooth_->restart({smoothFacesUi_, 0.0});
        smoothShown_ = true;
        smoothPanelOpen_ = true;
        if (options.smoothSettings.iterations < 0) smooth_->run();
        for (int i = 0; i < options.smoothSettings.iterations; ++i) smooth_->step();
        smoothFinishPending_ = options.smoothSettings.finish;
      }
      if (session) {
        sessionPathUi_ = options.sessionPath;  // Save writes it back in place
        adoptSession(std::move(*session), "opened " + baseName(options.sessionPath));
      }
    }
  }

  int run() {
    int eagerFrames = 3;
    int idleFrames = 0;
    const bool snapshotRun = !options_.uiScreenshotPath.empty();
    const bool replayRun = !options_.replayPath.empty();
    for (int frame = 0; !window_.shouldClose(); ++frame) {
      if (preview_ && preview_->poll()) refreshUpload();
      if (field_ && field_->poll()) {
        fieldFromMap_ = false;
        uploadField();
      }
      if (param_ && param_->poll()) uploadParam();
      if (smooth_ && smooth_->poll()) uploadSmooth();
      if (smoothFinishPending_ && smooth_ && !smooth_->busy()) {
        smooth_->finish();
        smoothFinishPending_ = false;
      }
      if (remesh_ && remesh_->poll()) uploadRemesh();
      if (cagePreview_ && cagePreview_->poll()) refreshCageUpload();
      pollComb();
      pollLive();
      if (replayRun && replayStep(frame)) {
        int width = 0, height = 0;
        window_.framebufferSize(&width, &height);
        return finishReplay(width, height);
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      handleInput();
      drawPanel();
      drawSelectionBox();
      ImGui::Render();
      int width = 0, height = 0;
      window_.framebufferSize(&width, &height);
      if (width > 0 && height > 0) {
        drawScene(*renderer_, fieldShown(), paramShown(), cageShown(), camera_, draw_, width, height, bakeShown());
        drawEditOverlays(width, height);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        // The window as the user sees it, once ImGui has laid out its panel and any
        // subdivision or field asked for on the command line has arrived.
        // The panel fits new content a frame or two late: a few idle frames first.
        const bool busy = working();
        idleFrames = busy ? 0 : idleFrames + 1;
        if (snapshotRun && frame >= 4 && idleFrames >= 3) return writeWindowSnapshot(width, height);
        window_.swap();
      }
      if (!pendingOpen_.empty()) {
        std::string path;
        path.swap(pendingOpen_);
        pathInput_ = path;
        open(path);
      }
      // Sleep while nothing happens; a few frames after every wake-up let ImGui settle.
      if (eagerFrames > 0 || snapshotRun || replayRun) {
        glfwPollEvents();
        --eagerFrames;
      } else {
        glfwWaitEventsTimeout(working() ? 0.05 : 1.0);
        eagerFrames = 2;
      }
    }
    return kExitOk;
  }

 private:
  static WindowOptions windowOptions(const ViewerOptions& options) {
    WindowOptions w;
    w.width = options.sizeGiven ? options.width : 1280;
    w.height = options.sizeGiven ? options.height : 800;
    w.title = options.meshPath.empty() ? "quadcage-viewer" : "quadcage-viewer - " + baseName(options.meshPath);
    return w;
  }

  int writeWindowSnapshot(int width, int height) {
    try {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
      glReadBuffer(GL_BACK);
      writePng(options_.uiScreenshotPath, readPixels(width, height));
      return kExitOk;
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    }
  }

  static void onDrop(GLFWwindow* window, int count, const char** paths) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(window));
    if (app && count > 0 && paths[0]) app->pendingOpen_ = paths[0];
  }

  // Never throws: errors (and, when the file parses, core's report of it) go to the panel.
  void open(const std::string& path) {
    try {
      LoadedMesh mesh = loadMesh(path);
      loadError_.clear();
      failedReport_.reset();
      setMesh(std::move(mesh));
      subdivUi_ = {};
      requestSubdivision();
    } catch (const std::exception& e) {
      loadError_ = e.what();
      failedReport_ = validateFile(path);
    }
  }

  void setMesh(LoadedMesh mesh) {
    dropSession();     // the session belongs to the old mesh (waits for its job)
    preview_.reset();  // waits for a job on the old cage
    field_.reset();    // and for a field job on the old mesh
    param_.reset();    // and for a map job (core's solver cannot be interrupted)
    smooth_.reset();   // and for the optimizer's running iteration
    smoothShown_ = false;
    remesh_.reset();   // and for a remesh job
    cagePreview_.reset();
    fieldRenderer_->clear();
    paramRenderer_->clear();
    cageRenderer_->clear();
    cageUploaded_ = SubdivisionSettings{};
    cageSaveStatus_.clear();
    fieldFromMap_ = false;
    // The bake's maps belong to its own cage.obj: another mesh drops them.
    std::error_code ec;
    if (bake_ && !std::filesystem::equivalent(std::filesystem::path(bake_->folder) / "cage.obj", mesh.path, ec)) {
      bake_.reset();
      bakeRenderer_.reset();
    }
    mesh_ = std::make_unique<LoadedMesh>(std::move(mesh));
    cageRender_ = mesh_->renderData();
    maxValence_ = mesh_->maxFaceValence();
    faceCorners_ = 0;
    cageFaces_ = mesh_->poly ? mesh_->poly->n_faces() : mesh_->tri->n_faces();
    if (mesh_->poly)
      for (auto fh : mesh_->poly->faces()) faceCorners_ += mesh_->poly->valence(fh);
    else
      faceCorners_ = 3 * mesh_->tri->n_faces();
    preview_ = std::make_unique<SubdivisionPreview>(mesh_->cage());
    if (mesh_->tri) {
      auto tri = std::make_shared<const TriMesh>(*mesh_->tri);
      field_ = std::make_unique<FieldPreview>(tri);
      param_ = std::make_unique<ParamPreview>(tri);
      smooth_ = std::make_unique<SmoothOptimizer>(tri);
      remesh_ = std::make_unique<RemeshPreview>(tri);
      // The edge length field starts at the scale of the default face count.
      double area = 0;
      for (auto f : tri->faces()) {
        const auto h = f.halfedge();
        area += 0.5 * cross(tri->point(h.to()) - tri->point(h.from()), tri->point(h.next().to()) - tri->point(h.from()))
                          .norm();
      }
      const double h = std::sqrt(area / static_cast<double>(ParamSettings{}.targetFaces));
      paramEdgeUi_ = h > 0 && std::isfinite(h) ? static_cast<float>(h) : 1.0f;
    }
    renderer_->upload(cageRender_);
    uploaded_ = SubdivisionSettings{};
    shownFaces_ = cageFaces_;
    cagePath_ = std::filesystem::path(mesh_->path).stem().string() + "-cage.obj";
    fit();
    window_.setTitle("quadcage-viewer - " + baseName(mesh_->path));
  }

  void fit() {
    if (!mesh_) return;
    int width = 0, height = 0;
    window_.framebufferSize(&width, &height);
    camera_.fit(cageRender_.boxMin, cageRender_.boxMax,
                width > 0 && height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f);
  }

  void requestSubdivision() {
    if (!preview_) return;
    preview_->request(subdivUi_);
    refreshUpload();
  }

  // Shows the cage at level 0, the subdivided mesh once core has computed it.
  void refreshUpload() {
    if (!mesh_) return;
    if (subdivUi_.isIdentity()) {
      if (!uploaded_.isIdentity()) {
        renderer_->upload(cageRender_);
        uploaded_ = subdivUi_;
        shownFaces_ = cageFaces_;
      }
      return;
    }
    const auto& result = preview_->result();
    if (result && result->settings == subdivUi_ && uploaded_ != subdivUi_) {
      renderer_->upload(result->render);
      uploaded_ = subdivUi_;
      shownFaces_ = result->faces;
    }
  }

  // The pair cancellation measures in the map's target edge: the Parametrization
  // panel's scale goes with every field request.
  void syncFieldScale() {
    const ParamSettings p = paramSettingsUi();
    fieldUi_.mapFaces = p.targetFaces;
    fieldUi_.mapEdgeLength = p.edgeLength;
  }

  void requestField() {
    syncFieldScale();
    if (field_) field_->request(fieldUi_);
  }

  // The field overlay and the panel's numbers: the last field that arrived, from
  // "Compute field" or under the last map (so the crosses match the grid drawn).
  const FieldOutput* shownFieldOutput() const {
    if (fieldFromMap_) return param_ && param_->result() ? &param_->result()->field : nullptr;
    return field_ && field_->result() ? &*field_->result() : nullptr;
  }

  void uploadField() {
    if (const FieldOutput* f = shownFieldOutput())
      fieldRenderer_->upload(f->draw);
    else
      fieldRenderer_->clear();
  }

  ParamSettings paramSettingsUi() const {
    ParamSettings p;
    p.targetFaces = std::max(1, paramFacesUi_);
    p.edgeLength = paramByEdge_ ? static_cast<double>(paramEdgeUi_) : 0.0;
    p.features = paramFeaturesUi_;
    return p;
  }

  void requestParam() {
    syncFieldScale();
    if (param_) param_->request({fieldUi_, paramSettingsUi()});
  }

  // A new map (or error): its draw data, and its field becomes the overlay.
  void uploadParam() {
    smoothShown_ = false;  // the MIQ map replaces the optimizer's on the surface
    if (param_ && param_->result()) {
      paramRenderer_->upload(param_->result()->draw);
      fieldFromMap_ = true;
    } else {
      paramRenderer_->clear();
      if (fieldFromMap_) fieldFromMap_ = false;
    }
    uploadField();
  }

  const ParamRenderer* paramShown() const {
    if (!mesh_ || !uploaded_.isIdentity() || !subdivUi_.isIdentity() || paramRenderer_->empty()) return nullptr;
    return paramRenderer_.get();
  }

  bool working() const {
    return (preview_ && preview_->busy()) || (field_ && field_->busy()) || (param_ && param_->busy()) ||
           (smooth_ && smooth_->busy()) ||
           (remesh_ && remesh_->busy()) || (cagePreview_ && cagePreview_->busy()) || combJob_.valid() ||
           live_.busy();
  }

  void requestRemesh() {
    syncFieldScale();
    if (remesh_) remesh_->request({fieldUi_, paramSettingsUi()});
  }

  // A new cage (or error): its draw data, and a subdivision preview of its own.
  void uploadRemesh() {
    cagePreview_.reset();  // waits for a job on the previous cage
    cageUploaded_ = SubdivisionSettings{};
    cageSaveStatus_.clear();
    if (remesh_ && remesh_->result()) {
      const RemeshOutput& r = *remesh_->result();
      cageRenderer_->upload(r.draw, r.defects);
      cagePreview_ = std::make_unique<SubdivisionPreview>(r.cage);
      requestCageSubdivision();
    } else {
      cageRenderer_->clear();
    }
  }

  SubdivisionSettings cageSubdivisionWanted() const { return subdivideCage_ ? cageSubdivUi_ : SubdivisionSettings{}; }

  void requestCageSubdivision() {
    if (!cagePreview_) return;
    cagePreview_->request(cageSubdivisionWanted());
    refreshCageUpload();
  }

  // Shows the cage itself, or its subdivision once core has computed it.
  void refreshCageUpload() {
    if (!cagePreview_) return;
    const SubdivisionSettings wanted = cageSubdivisionWanted();
    if (wanted.isIdentity()) {
      if (cageRenderer_->subdivided()) cageRenderer_->clearSubdivision();
      cageUploaded_ = wanted;
      return;
    }
    const auto& result = cagePreview_->result();
    if (result && result->settings == wanted && cageUploaded_ != wanted) {
      cageRenderer_->uploadSubdivision(result->render);
      cageUploaded_ = wanted;
    }
  }

  const CageRenderer* cageShown() const {
    if (!mesh_ || cageRenderer_->empty()) return nullptr;
    return cageRenderer_.get();
  }

  void saveCage() {
    const std::optional<RemeshOutput>* result = remesh_ ? &remesh_->result() : nullptr;
    if (!result || !*result || !(*result)->cage) {
      cageSaveStatus_ = "no cage to save: press Remesh";
      cageSaveFailed_ = true;
      return;
    }
    try {
      writeMesh(*(*result)->cage, cagePath_);  // atomic: a failure never leaves a partial file
      cageSaveStatus_ = "wrote " + cagePath_ + " (" + std::to_string((*result)->cage->n_faces()) + " faces)";
      cageSaveFailed_ = false;
    } catch (const std::exception& e) {
      cageSaveStatus_ = e.what();
      cageSaveFailed_ = true;
    }
  }

  // The overlay belongs to the triangle mesh: drawn only while the cage itself is shown.
  const FieldRenderer* fieldShown() const {
    if (!mesh_ || !uploaded_.isIdentity() || !subdivUi_.isIdentity() || fieldRenderer_->empty()) return nullptr;
    return fieldRenderer_.get();
  }

  void handleInput() {
    ImGuiIO& io = ImGui::GetIO();
    int windowWidth = 0, windowHeight = 0;
    window_.windowSize(&windowWidth, &windowHeight);
    if (!io.WantCaptureMouse) {
      const bool panButton = io.MouseDown[1] || io.MouseDown[2] || (io.MouseDown[0] && io.KeyShift);
      if (brushing_ || movingFrom_ || clickConsumed_ || boxFrom_)
        ;  // the drag draws a stroke, moves a singularity or spans the selection box (mouseButton / cursorMoved)
      else if (panButton)
        camera_.pan(io.MouseDelta.x, io.MouseDelta.y, static_cast<float>(windowHeight));
      else if (io.MouseDown[0])
        camera_.orbit(io.MouseDelta.x, io.MouseDelta.y);
      if (io.MouseWheel != 0.0f) camera_.zoom(io.MouseWheel);
    }
    if (!io.WantCaptureKeyboard) {
      if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) fit();
      if (ImGui::IsKeyPressed(GLFW_KEY_W, false)) draw_.wireframe = !draw_.wireframe;
      if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) setView(ViewPreset::Front);
      if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) setView(ViewPreset::Side);
      if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) setView(ViewPreset::Top);
      if (ImGui::IsKeyPressed(GLFW_KEY_4, false)) setView(ViewPreset::Iso);
    }
  }

  void setView(ViewPreset preset) {
    camera_.setPreset(preset);
    fit();
  }

  void drawPanel() {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    // Fits its content as sections open and results arrive, up to the window's height
    // (then it scrolls).
    const float maxHeight = std::max(100.0f, ImGui::GetIO().DisplaySize.y - 20.0f);
    ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(480, maxHeight));
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("quadcage", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    panelFile();
    panelDisplay();
    // A session is what the window is about: its section comes first.
    const bool combFirst = session_.has_value() || combBusy();
    if (combFirst) panelComb();
    panelBake();
    panelReport();
    panelSubdivision();
    panelField();
    panelParam();
    panelSmooth();
    panelRemesh();
    if (!combFirst) panelComb();
    panelScreenshot();
    panelHelp();
    ImGui::End();
  }

  const BakeRenderer* bakeShown() const { return bake_ && bakeRenderer_ ? bakeRenderer_.get() : nullptr; }

  void showBakeMap(int index, const MapTexture& texture) {
    bakeMapIndex_ = index;
    const BakeMapInfo& m = bake_->maps[static_cast<size_t>(index)];
    bakeRenderer_->setMap(texture, legendColours(m.colormap, 64));
    bakeError_.clear();
  }

  // The maps of the bake folder: pick one, its colour map with the value range.
  void panelBake() {
    if (!bake_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Baked maps")) return;
    ImGui::PushID("bake");
    ImGui::TextWrapped("%s: %d faces, atlas %dx%d", bake_->folder.c_str(), bake_->draw.faces, bake_->atlasWidth,
                       bake_->atlasHeight);
    ImGui::Checkbox("show map", &draw_.bakeMap);
    ImGui::SameLine();
    ImGui::Checkbox("legend bar", &draw_.bakeLegend);
    for (size_t i = 0; i < bake_->maps.size(); ++i) {
      if (ImGui::RadioButton(bake_->maps[i].name.c_str(), static_cast<int>(i) == bakeMapIndex_) &&
          static_cast<int>(i) != bakeMapIndex_) {
        try {
          showBakeMap(static_cast<int>(i), loadMapTexture(bake_->maps[i]));
        } catch (const std::exception& e) {
          bakeError_ = e.what();
        }
      }
      if (i + 1 < bake_->maps.size()) ImGui::SameLine();
    }
    if (!bakeError_.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "%s", bakeError_.c_str());
    const BakeMapInfo& m = bake_->maps[static_cast<size_t>(bakeMapIndex_)];
    ImGui::TextWrapped("%s", m.description.c_str());
    // The legend: the colour map drawn in strips, the range's ends and middle under it.
    const std::vector<std::array<uint8_t, 3>> colours = legendColours(m.colormap, 64);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float width = std::max(120.0f, ImGui::GetContentRegionAvail().x), height = 16;
    ImDrawList* list = ImGui::GetWindowDrawList();
    for (size_t k = 0; k < colours.size(); ++k) {
      const float x0 = origin.x + width * static_cast<float>(k) / colours.size();
      const float x1 = origin.x + width * static_cast<float>(k + 1) / colours.size();
      list->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x1, origin.y + height),
                          IM_COL32(colours[k][0], colours[k][1], colours[k][2], 255));
    }
    ImGui::Dummy(ImVec2(width, height));
    char lo[32], mid[32], hi[32];
    std::snprintf(lo, sizeof lo, "%.4g", m.lo);
    std::snprintf(mid, sizeof mid, "%.4g", 0.5 * (m.lo + m.hi));
    std::snprintf(hi, sizeof hi, "%.4g", m.hi);
    ImGui::TextUnformatted(lo);
    ImGui::SameLine(0.5f * width - 0.5f * ImGui::CalcTextSize(mid).x);
    ImGui::TextUnformatted(mid);
    ImGui::SameLine(width - ImGui::CalcTextSize(hi).x);
    ImGui::TextUnformatted(hi);
    ImGui::Text("%s; min %.4g, mean %.4g, max %.4g", m.colormap.c_str(), m.min, m.mean, m.max);
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("values beyond the range are clamped; black: outside every tile, grey: no value");
    ImGui::PopTextWrapPos();
    ImGui::PopID();
  }

  void panelFile() {
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("File")) return;
    bool go = ImGui::InputText("path", &pathInput_, ImGuiInputTextFlags_EnterReturnsTrue);
    go |= ImGui::Button("Open");
    if (mesh_) {
      ImGui::SameLine();
      if (ImGui::Button("Reload")) {
        pathInput_ = mesh_->path;
        go = true;
      }
    }
    if (go) open(pathInput_);
    if (!loadError_.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kRed, "%s", loadError_.c_str());
      ImGui::PopTextWrapPos();
      if (failedReport_ && ImGui::TreeNode("report of the file that failed")) {
        drawReport(*failedReport_);
        ImGui::TreePop();
      }
    }
    if (mesh_) {
      ImGui::TextWrapped("%s", mesh_->path.c_str());
      if (mesh_->polygonal)
        ImGui::Text("polygon mesh: %d faces, up to %d-gons", static_cast<int>(mesh_->poly->n_faces()),
                    static_cast<int>(maxValence_));
      else
        ImGui::Text("triangle mesh: %d triangles", static_cast<int>(mesh_->tri->n_faces()));
      ImGui::Text("showing %d faces", static_cast<int>(shownFaces_));
    } else if (loadError_.empty()) {
      ImGui::TextColored(kGrey, "no mesh: type a path, or drop a file on the window");
    }
  }

  void panelDisplay() {
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Display")) return;
    int shading = draw_.shading == Shading::Flat ? 0 : 1;
    ImGui::RadioButton("flat", &shading, 0);
    ImGui::SameLine();
    ImGui::RadioButton("smooth", &shading, 1);
    draw_.shading = shading == 0 ? Shading::Flat : Shading::Smooth;
    ImGui::SameLine();
    ImGui::Checkbox("wireframe", &draw_.wireframe);
    if (ImGui::Button("front")) setView(ViewPreset::Front);
    ImGui::SameLine();
    if (ImGui::Button("side")) setView(ViewPreset::Side);
    ImGui::SameLine();
    if (ImGui::Button("top")) setView(ViewPreset::Top);
    ImGui::SameLine();
    if (ImGui::Button("iso")) setView(ViewPreset::Iso);
    ImGui::SameLine();
    if (ImGui::Button("fit (F)")) fit();
  }

  void panelReport() {
    if (!mesh_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Validation report")) return;
    drawReport(mesh_->report);
    if (!mesh_->repairs.empty() && ImGui::TreeNode("repairs", "repairs made while loading (%d)",
                                                   static_cast<int>(mesh_->repairs.size()))) {
      for (const std::string& repair : mesh_->repairs) ImGui::BulletText("%s", repair.c_str());
      ImGui::TreePop();
    }
  }

  void panelSubdivision() {
    if (!mesh_ || !preview_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Subdivision preview")) return;
    if (!mesh_->polygonal) ImGui::TextColored(kGrey, "triangle mesh: Catmull-Clark of the triangles");
    bool changed = ImGui::SliderInt("level", &subdivUi_.level, 0, 4);
    changed |= ImGui::Checkbox("limit surface", &subdivUi_.limit);
    if (changed) requestSubdivision();
    if (preview_->busy()) {
      const int level = preview_->wanted().level;
      const double faces = level == 0 ? static_cast<double>(cageFaces_)
                                      : static_cast<double>(faceCorners_) * static_cast<double>(1u << (2 * (level - 1)));
      ImGui::TextColored(kYellow, "computing level %d%s: %.0f faces ...", level,
                         preview_->wanted().limit ? " (limit)" : "", faces);
    } else if (!preview_->error().empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kRed, "subdivision failed: %s", preview_->error().c_str());
      ImGui::PopTextWrapPos();
    } else if (const auto& result = preview_->result(); result && !subdivUi_.isIdentity()) {
      ImGui::Text("%d faces, %d vertices, %.0f ms", static_cast<int>(result->faces),
                  static_cast<int>(result->vertices), result->milliseconds);
    }
  }

  static void swatch(const char* id, const std::array<float, 3>& c) {
    ImGui::ColorButton(id, ImVec4(c[0], c[1], c[2], 1.0f),
                       ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoPicker | ImGuiColorEditFlags_NoDragDrop,
                       ImVec2(ImGui::GetTextLineHeight(), ImGui::GetTextLineHeight()));
    ImGui::SameLine();
  }

  void panelField() {
    if (!mesh_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Cross field")) return;
    if (!field_) {
      ImGui::TextColored(kGrey, "polygon mesh: fields are computed on triangle meshes only");
      return;
    }
    ImGui::PushID("field");
    int solver = fieldUi_.solver == FieldSolverKind::Miq ? 0 : 1;
    ImGui::RadioButton("MIQ", &solver, 0);
    ImGui::SameLine();
    ImGui::RadioButton("complex (smoothest)", &solver, 1);
    fieldUi_.solver = solver == 0 ? FieldSolverKind::Miq : FieldSolverKind::Complex;
    ImGui::Checkbox("align to boundary", &fieldUi_.boundary);
    ImGui::Checkbox("align to features", &fieldUi_.features);
    if (fieldUi_.features) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-FLT_MIN);
      ImGui::SliderFloat("##angle", &fieldUi_.featureAngleDegrees, 5.0f, 120.0f, "angle %.0f deg");
    }
    ImGui::Checkbox("curvature", &fieldUi_.curvature);
    if (fieldUi_.curvature) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-FLT_MIN);
      ImGui::SliderFloat("##threshold", &fieldUi_.curvatureThreshold, 0.05f, 3.0f, "threshold %.2f");
    }
    // Pair cancellation (remesh --cancel-pairs): a change re-runs the preview at once.
    bool cancel = fieldUi_.cancelPairs > 0;
    bool cancelChanged = ImGui::Checkbox("cancel close pairs", &cancel);
    if (cancelChanged) fieldUi_.cancelPairs = cancel ? cancelPairsUi_ : 0.0f;
    if (cancel) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-FLT_MIN);
      if (ImGui::SliderFloat("##cancel", &cancelPairsUi_, 0.5f, 6.0f, "closer than %.1f h")) {
        cancelPairsUi_ = std::max(cancelPairsUi_, 0.5f);
        fieldUi_.cancelPairs = cancelPairsUi_;
        cancelChanged = true;
      }
      if (fieldUi_.solver != FieldSolverKind::Miq) ImGui::TextColored(kGrey, "cancellation needs the MIQ solver");
      else ImGui::TextColored(kGrey, "h: the target edge of the map at %d quads (Parametrization)", paramSettingsUi().targetFaces);
    }
    if (cancelChanged) requestField();
    if (ImGui::Button("Compute field")) requestField();
    const FieldOutput* result = shownFieldOutput();
    if (field_->busy()) {
      ImGui::SameLine();
      ImGui::TextColored(kYellow, "computing (%s)%s ...", toString(field_->running().solver),
                         field_->queued() ? ", then again" : "");
    }
    if (!field_->error().empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kRed, "field failed: %s", field_->error().c_str());
      ImGui::PopTextWrapPos();
    }
    if (result) {
      if (fieldFromMap_) ImGui::TextColored(kGrey, "shown: the field under the map (Parametrization)");
      const FieldSettings& shown = result->settings;
      if (shown != fieldUi_) {
        char text[200];
        std::snprintf(text, sizeof text, "shown: %s, boundary %s, features %s, curvature %s, cancel pairs %s",
                      toString(shown.solver), shown.boundary ? "on" : "off",
                      shown.features ? (std::to_string(static_cast<int>(shown.featureAngleDegrees)) + " deg").c_str()
                                     : "off",
                      shown.curvature ? formatDouble(shown.curvatureThreshold).c_str() : "off",
                      shown.cancelPairs > 0 ? (formatDouble(shown.cancelPairs) + " h").c_str() : "off");
        ImGui::TextColored(kGrey, "%s", text);
      }
      ImGui::Text("%.2f s (field %.2f s), energy %s", result->totalSeconds, result->fieldSeconds,
                  formatDouble(result->energy).c_str());
      ImGui::Text("%d singularities, index sum %s", result->singularities, formatDouble(result->indexSum).c_str());
      if (shown.cancelPairs > 0)
        ImGui::Text("close pairs cancelled: %d (%d singularities before)", result->cancelledPairs,
                    result->singularitiesBeforeCancellation);
      if (!result->cancellationMessage.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(kYellow, "cancellation refused: %s", result->cancellationMessage.c_str());
        ImGui::PopTextWrapPos();
      }
      ImGui::Text("constraints: boundary %d, feature %d, curvature %d", result->constraintBoundary,
                  result->constraintFeature, result->constraintCurvature);
      if (result->draw.crossFaces < result->faces)
        ImGui::TextColored(kGrey, "crosses on %zu of %zu faces (evenly spread)", result->draw.crossFaces,
                           result->faces);
      if (!subdivUi_.isIdentity()) ImGui::TextColored(kYellow, "drawn on the triangle mesh: set subdivision level 0");

      ImGui::Checkbox("crosses", &draw_.crosses);
      ImGui::SameLine();
      ImGui::Checkbox("singularities", &draw_.singularities);
      ImGui::SameLine();
      ImGui::Checkbox("cut", &draw_.cut);
      ImGui::SameLine();
      ImGui::Checkbox("sharp edges", &draw_.featureEdges);

      if (ImGui::TreeNodeEx("legend", ImGuiTreeNodeFlags_DefaultOpen)) {
        for (const SingularityCount& c : result->counts) {
          const std::string id = "##s" + std::to_string(c.index4) + (c.boundary ? "b" : "i");
          swatch(id.c_str(), style::toFloat(style::singularityRGB8(c.index4)));
          ImGui::Text("%s%s: %d", c.boundary ? "[square] " : "", singularityLabel(c).c_str(), c.count);
        }
        if (result->counts.empty()) ImGui::TextColored(kGrey, "no singularities");
        swatch("##disk", style::kCutDisk);
        ImGui::Text("disk cut: %d edges", result->diskCutEdges);
        swatch("##singcut", style::kCutSingularity);
        ImGui::Text("singularity cut: %d edges", result->singularityCutEdges);
        swatch("##free", style::kCrossFree);
        ImGui::Text("free cross");
        ImGui::SameLine();
        swatch("##feature", style::kCrossFeature);
        ImGui::Text("feature (%d sharp edges)", result->featureEdges);
        swatch("##curvature", style::kCrossCurvature);
        ImGui::Text("curvature");
        ImGui::SameLine();
        swatch("##boundary", style::kCrossBoundary);
        ImGui::Text("boundary");
        ImGui::TreePop();
      }
    } else if (!field_->busy() && field_->error().empty()) {
      ImGui::TextColored(kGrey, "no field yet: press Compute field");
    }
    ImGui::PopID();
  }

  void panelParam() {
    if (!mesh_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Parametrization")) return;
    if (!param_) {
      ImGui::TextColored(kGrey, "polygon mesh: maps are computed on triangle meshes only");
      return;
    }
    ImGui::PushID("param");
    int scale = paramByEdge_ ? 1 : 0;
    ImGui::RadioButton("target faces", &scale, 0);
    ImGui::SameLine();
    ImGui::RadioButton("edge length", &scale, 1);
    paramByEdge_ = scale == 1;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-FLT_MIN);
    if (paramByEdge_) {
      ImGui::InputFloat("##edge", &paramEdgeUi_, 0.0f, 0.0f, "%.4g");
      if (!(paramEdgeUi_ > 0.0f) || !std::isfinite(paramEdgeUi_)) paramEdgeUi_ = 1e-3f;
    } else {
      ImGui::InputInt("##faces", &paramFacesUi_, 100, 1000);
      paramFacesUi_ = std::clamp(paramFacesUi_, 1, 10000000);
    }
    ImGui::Checkbox("sharp features on iso-lines", &paramFeaturesUi_);
    if (paramFeaturesUi_ && !fieldUi_.features) {
      ImGui::SameLine();
      ImGui::TextColored(kGrey, "(needs align to features)");
    }
    if (ImGui::Button("Compute map")) requestParam();
    ImGui::SameLine();
    ImGui::TextColored(kGrey, "field + MIQ with the Cross field settings");
    if (param_->busy()) {
      const ParamRequest& r = param_->running();
      if (r.param.edgeLength > 0)
        ImGui::TextColored(kYellow, "computing (edge length %s)%s ...", formatDouble(r.param.edgeLength).c_str(),
                           param_->queued() ? ", then again" : "");
      else
        ImGui::TextColored(kYellow, "computing (%d faces)%s ...", r.param.targetFaces,
                           param_->queued() ? ", then again" : "");
    }
    if (!param_->error().empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kRed, "map failed: %s", param_->error().c_str());
      ImGui::PopTextWrapPos();
    }
    const std::optional<ParamOutput>& result = param_->result();
    if (!result) {
      if (!param_->busy() && param_->error().empty()) ImGui::TextColored(kGrey, "no map yet: press Compute map");
      ImGui::PopID();
      return;
    }
    const ParamOutput& p = *result;
    if (p.settings != paramSettingsUi() || p.fieldSettings != fieldUi_)
      ImGui::TextColored(kGrey, "shown: %s, field %s%s", p.settings.edgeLength > 0
                                                              ? ("edge length " + formatDouble(p.settings.edgeLength)).c_str()
                                                              : (std::to_string(p.settings.targetFaces) + " faces").c_str(),
                         toString(p.fieldSettings.solver), p.settings.features ? ", features on iso-lines" : "");
    ImGui::Text("edge length %.4g, %.0f grid cells, %d singularities", p.edgeLength, p.mapArea, p.field.singularities);
    ImGui::TextColored(p.flipped > 0 ? kRed : kGreen, "%d flipped", p.flipped);
    ImGui::SameLine();
    ImGui::Text("(before stiffening %d, %d rounds)", p.flippedBeforeStiffening, p.stiffeningRounds);
    ImGui::Text("seamless residual %s, integer residual %s", formatDouble(p.seamlessResidual).c_str(),
                formatDouble(p.integerResidual).c_str());
    if (ImGui::BeginTable("seconds", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      const std::pair<const char*, double> stages[] = {
          {"geometry", p.secondsGeometry},   {"constraints", p.secondsConstraints}, {"field", p.secondsField},
          {"cut", p.secondsCut},             {"combing", p.secondsCombing},         {"assembly", p.secondsAssembly},
          {"solve", p.secondsSolve},         {"stiffening", p.secondsStiffening},   {"quality", p.secondsQuality},
          {"total", p.secondsTotal}};
      for (size_t i = 0; i < std::size(stages); ++i) {
        if (i % 2 == 0) ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(static_cast<int>(2 * (i % 2)));
        ImGui::TextUnformatted(stages[i].first);
        ImGui::TableSetColumnIndex(static_cast<int>(2 * (i % 2) + 1));
        ImGui::Text("%.2f s", stages[i].second);
      }
      ImGui::EndTable();
    }
    if (!subdivUi_.isIdentity()) ImGui::TextColored(kYellow, "drawn on the triangle mesh: set subdivision level 0");
    ImGui::Checkbox("show map", &draw_.paramMap);
    ImGui::SameLine();
    int mode = draw_.paramStyle == ParamStyle::Lines ? 0 : draw_.paramStyle == ParamStyle::Checker ? 1 : 2;
    ImGui::RadioButton("lines", &mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("checker", &mode, 1);
    ImGui::SameLine();
    ImGui::RadioButton("both", &mode, 2);
    draw_.paramStyle = mode == 0 ? ParamStyle::Lines : mode == 1 ? ParamStyle::Checker : ParamStyle::Both;
    // Legend: the drawn triangles' own classification (core's rule, see ParamData.h).
    swatch("##flipped", style::toFloat(style::kParamFlippedRGB8));
    ImGui::Text("%d flipped,", p.draw.flipped);
    ImGui::SameLine();
    swatch("##degenerate", style::toFloat(style::kParamDegenerateRGB8));
    ImGui::Text("%d degenerate", p.draw.degenerate);
    swatch("##line", style::toFloat(style::kParamLineRGB8));
    ImGui::Text("integer grid lines (the future quad edges)");
    ImGui::PopID();
  }


  // The optimizer's map on the surface (the same checkerboard / grid shader as MIQ's),
  // every iteration while "show on the surface" is on.
  void uploadSmooth() {
    if (!smoothShown_ || !smooth_ || !smooth_->snapshot()) return;
    paramRenderer_->upload(smooth_->snapshot()->draw);
  }

  // Issue 6 item 6: the smooth direct parametrization, steered live.
  void panelSmooth() {
    if (!mesh_) return;
    if (smoothPanelOpen_) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (!ImGui::CollapsingHeader("Smooth optimizer")) return;
    if (!smooth_) {
      ImGui::TextColored(kGrey, "polygon mesh: maps are computed on triangle meshes only");
      return;
    }
    ImGui::PushID("smooth");
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("target faces", &smoothFacesUi_, 100, 1000);
    smoothFacesUi_ = std::clamp(smoothFacesUi_, 1, 10000000);
    ImGui::SameLine();
    if (ImGui::Button(smooth_->snapshot() ? "Restart" : "Start")) {
      smooth_->restart({smoothFacesUi_, 0.0});
      smoothShown_ = true;
    }
    const std::optional<SmoothSnapshot>& snap = smooth_->snapshot();
    const bool running = smooth_->running();
    ImGui::BeginDisabled(!snap || snap->finished);
    if (ImGui::Button(running ? "Pause" : "Run")) running ? smooth_->pause() : smooth_->run();
    ImGui::SameLine();
    ImGui::BeginDisabled(running);
    if (ImGui::Button("Single step")) smooth_->step();
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!snap || running);
    if (ImGui::Button("Finish (exact map)")) smooth_->finish();
    ImGui::EndDisabled();
    const std::string error = smooth_->error();
    if (!error.empty()) ImGui::TextColored(kRed, "%s", error.c_str());
    if (!snap) {
      ImGui::TextColored(kGrey, "press Start: tree layout of the cut mesh, then Newton iterations");
      ImGui::PopID();
      return;
    }
    ImGui::Text("stage %d / %d %s, %d iterations%s", std::min(snap->stage + 1, snap->stageCount), snap->stageCount, snap->stageName.c_str(),
                snap->iterations, snap->finished ? " (schedule done)" : "");
    // The sliders show the weights in effect; an edit is sent to the worker and takes
    // effect at its next iteration (a stage change brings the schedule's weights).
    if (!smoothWeightsEdited_ || snap->stage != smoothWeightsStage_) {
      smoothWeightsUi_ = snap->weights;
      smoothWeightsStage_ = snap->stage;
      smoothWeightsEdited_ = false;
    }
    bool changed = false;
    auto slider = [&](const char* label, double& value) {
      float v = static_cast<float>(value);
      ImGui::SetNextItemWidth(200);
      if (ImGui::SliderFloat(label, &v, 0.0f, 1e4f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
        value = v;
        changed = true;
      }
    };
    slider("symmetric Dirichlet", smoothWeightsUi_.dirichlet);
    slider("angle", smoothWeightsUi_.angle);
    slider("length", smoothWeightsUi_.length);
    slider("translation", smoothWeightsUi_.translation);
    slider("singularity", smoothWeightsUi_.singularity);
    slider("direction (comb)", smoothWeightsUi_.direction);
    if (smoothWeightsUi_.dirichlet <= 0) smoothWeightsUi_.dirichlet = 1e-4;  // the barrier must stay on
    if (changed) {
      smooth_->setWeights(smoothWeightsUi_);
      smoothWeightsEdited_ = true;
    }
    ImGui::TextColored(snap->flipped > 0 || snap->maxFlippedIterate > 0 ? kRed : kGreen,
                       "%d flipped triangles (max over iterates %d), min det J %.3g", snap->flipped,
                       snap->maxFlippedIterate, snap->minDet);
    const SmoothResiduals& r = snap->residuals;
    ImGui::Text("seams: angle %.3g deg, translation %.3g; cones %d, off grid %.3g", r.maxAngleDegrees, r.maxTranslation,
                r.singularVertices, r.maxSingularity);
    ImGui::Text("last iteration: assembly %.1f, factor %.1f, solve %.1f, line search %.1f ms", snap->msAssembly,
                snap->msFactorization, snap->msSolve, snap->msLineSearch);
    if (snap->exact)
      ImGui::TextColored(snap->flipped > 0 ? kYellow : kGreen,
                         "exact map: %d cones, seamless %.2g, integral %.2g, %d folded before repair", snap->exactCones,
                         snap->exactSeamless, snap->exactInteger, snap->exactFlippedBeforeRepair);
    const SmoothEnergySeries& e = snap->series;
    if (e.size() > 0) {
      const std::pair<const char*, const std::vector<float>*> curves[] = {
          {"total", &e.total},         {"dirichlet", &e.dirichlet},     {"angle", &e.angle},
          {"length", &e.length},       {"translation", &e.translation}, {"singularity", &e.singularity},
          {"direction", &e.direction}};
      ImGui::TextColored(kGrey, "log10 energy per iteration (weighted)");
      for (const auto& [name, values] : curves) {
        const float last = values->back();
        if (last <= kSmoothPlotFloor && name != std::string("total")) continue;  // term off
        ImGui::PlotLines(name, values->data(), static_cast<int>(values->size()), 0,
                         (std::string("10^") + formatDouble(last)).c_str(), FLT_MAX, FLT_MAX, ImVec2(260, 40));
      }
    }
    if (ImGui::Checkbox("show on the surface", &smoothShown_)) {
      if (smoothShown_) uploadSmooth();
      else uploadParam();
    }
    ImGui::PopID();
  }

  void panelRemesh() {
    if (!mesh_) return;
    ImGui::SetNextItemOpen(true, ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Remesh")) return;
    if (!remesh_) {
      ImGui::TextColored(kGrey, "polygon mesh: quad cages are computed from triangle meshes only");
      return;
    }
    ImGui::PushID("remesh");
    if (ImGui::Button("Remesh")) requestRemesh();
    ImGui::SameLine();
    const ParamSettings ui = paramSettingsUi();
    ImGui::TextColored(kGrey, "at %s: field + map + quads",
                       ui.edgeLength > 0 ? ("edge length " + formatDouble(ui.edgeLength)).c_str()
                                         : (std::to_string(ui.targetFaces) + " faces").c_str());
    ImGui::TextColored(kGrey, "(settings of the Cross field and Parametrization sections)");
    if (remesh_->busy()) {
      const RemeshRequest& r = remesh_->running();
      ImGui::TextColored(kYellow, "computing (%s)%s ...",
                         r.param.edgeLength > 0 ? ("edge length " + formatDouble(r.param.edgeLength)).c_str()
                                                : (std::to_string(r.param.targetFaces) + " faces").c_str(),
                         remesh_->queued() ? ", then again" : "");
    }
    if (!remesh_->error().empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kRed, "remesh failed: %s", remesh_->error().c_str());
      ImGui::PopTextWrapPos();
    }
    const std::optional<RemeshOutput>& result = remesh_->result();
    if (!result) {
      if (!remesh_->busy() && remesh_->error().empty()) ImGui::TextColored(kGrey, "no cage yet: press Remesh");
      ImGui::PopID();
      return;
    }
    const RemeshOutput& r = *result;
    const QuadMeshQuality& q = r.quality;
    if (r.settings != ui || r.fieldSettings != fieldUi_)
      ImGui::TextColored(kGrey, "shown: %s, field %s%s",
                         r.settings.edgeLength > 0 ? ("edge length " + formatDouble(r.settings.edgeLength)).c_str()
                                                   : (std::to_string(r.settings.targetFaces) + " faces").c_str(),
                         toString(r.fieldSettings.solver), r.settings.features ? ", features on iso-lines" : "");
    ImGui::Text("%d faces, %d vertices,", q.topology.faces, q.topology.vertices);
    ImGui::SameLine();
    ImGui::TextColored(q.nonQuads > 0 ? kRed : kGreen, "%d non-quads", q.nonQuads);
    std::string valences;
    for (const auto& [valence, count] : q.valenceHistogramInterior)
      if (valence != 4)
        valences += (valences.empty() ? "" : ", ") + std::to_string(count) + " of valence " + std::to_string(valence);
    ImGui::Text("%d irregular vertices%s%s%s", q.irregularVertices, valences.empty() ? "" : " (", valences.c_str(),
                valences.empty() ? "" : ")");
    if (q.topology.boundaryLoops > 0 || q.irregularBoundaryVertices > 0)
      ImGui::Text("%d boundary loops, %d irregular boundary vertices", q.topology.boundaryLoops,
                  q.irregularBoundaryVertices);
    ImGui::Text("Hausdorff %.3g %% of the diagonal (RMS %.3g %%)", 100.0 * q.hausdorff, 100.0 * q.rms);
    ImGui::Text("angles off 90 deg: mean %.1f, p95 %.1f, max %.1f", q.angleDeviationMean, q.angleDeviationP95,
                q.angleDeviationMax);
    ImGui::Text("scaled Jacobian min %.2f, mean %.2f", q.scaledJacobianMin, q.scaledJacobianMean);
    ImGui::TextColored(q.topology.genus == q.referenceTopology.genus ? kGrey : kRed, "genus %d (input %d),",
                       q.topology.genus, q.referenceTopology.genus);
    ImGui::SameLine();
    ImGui::TextColored(kGrey, "edge length %.4g, %d singularities", r.edgeLength, r.singularities);
    if (r.clean) {
      ImGui::TextColored(kGreen, "extraction clean");
    } else {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kYellow, "extraction not clean: %s (map: %d flipped)",
                         extractionDefects(r.extraction, r.defectTriangles).c_str(), r.mapFlipped);
      ImGui::PopTextWrapPos();
      if (!r.warnings.empty() && ImGui::TreeNode("warnings", "extractor warnings (%d)",
                                                 static_cast<int>(r.warnings.size()))) {
        for (const std::string& w : r.warnings) ImGui::BulletText("%s", w.c_str());
        ImGui::TreePop();
      }
    }
    if (ImGui::BeginTable("seconds", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      const std::pair<const char*, double> stages[] = {{"field", r.secondsField},
                                                       {"cut", r.secondsCut},
                                                       {"map", r.secondsMap},
                                                       {"extraction", r.secondsExtraction},
                                                       {"quality", r.secondsQuality},
                                                       {"total", r.secondsTotal}};
      for (size_t i = 0; i < std::size(stages); ++i) {
        if (i % 2 == 0) ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(static_cast<int>(2 * (i % 2)));
        ImGui::TextUnformatted(stages[i].first);
        ImGui::TableSetColumnIndex(static_cast<int>(2 * (i % 2) + 1));
        ImGui::Text("%.2f s", stages[i].second);
      }
      ImGui::EndTable();
    }

    int mode = draw_.cage == CageMode::Over ? 0 : draw_.cage == CageMode::Alone ? 1 : 2;
    ImGui::RadioButton("cage over surface", &mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("cage alone", &mode, 1);
    ImGui::SameLine();
    ImGui::RadioButton("hidden", &mode, 2);
    draw_.cage = mode == 0 ? CageMode::Over : mode == 1 ? CageMode::Alone : CageMode::Hidden;
    ImGui::Checkbox("irregular vertices", &draw_.cageIrregular);
    ImGui::SameLine();
    ImGui::Checkbox("defect triangles", &draw_.cageDefects);

    bool changed = ImGui::Checkbox("subdivide cage", &subdivideCage_);
    if (subdivideCage_) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120.0f);
      changed |= ImGui::SliderInt("##cagelevel", &cageSubdivUi_.level, 0, 4, "level %d");
      ImGui::SameLine();
      changed |= ImGui::Checkbox("limit", &cageSubdivUi_.limit);
    }
    if (changed) requestCageSubdivision();
    if (subdivideCage_ && cagePreview_) {
      if (cagePreview_->busy()) {
        ImGui::TextColored(kYellow, "subdividing the cage (level %d%s) ...", cagePreview_->wanted().level,
                           cagePreview_->wanted().limit ? ", limit" : "");
      } else if (!cagePreview_->error().empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(kRed, "cage subdivision failed: %s", cagePreview_->error().c_str());
        ImGui::PopTextWrapPos();
      } else if (const auto& sub = cagePreview_->result(); sub && !cageSubdivUi_.isIdentity()) {
        ImGui::Text("subdivided cage: %d faces, %.0f ms", static_cast<int>(sub->faces), sub->milliseconds);
      }
      if (draw_.cage == CageMode::Hidden) ImGui::TextColored(kGrey, "(shown with cage over surface or alone)");
    }

    if (ImGui::TreeNodeEx("legend##cage", ImGuiTreeNodeFlags_DefaultOpen)) {
      swatch("##edge", style::toFloat(style::kCageEdgeRGB8));
      ImGui::Text("cage edges");
      ImGui::SameLine();
      swatch("##defect", style::toFloat(style::kCageDefectRGB8));
      ImGui::Text("%zu defect triangles", r.defectTriangles);
      for (const CageValenceCount& c : r.draw.irregularCounts) {
        const std::string id = "##v" + std::to_string(c.valence) + (c.boundary ? "b" : "i");
        swatch(id.c_str(), style::toFloat(style::singularityRGB8(c.boundary ? 3 - c.valence : 4 - c.valence)));
        ImGui::Text("%svalence %d: %d", c.boundary ? "[square] boundary, " : "", c.valence, c.count);
      }
      ImGui::TreePop();
    }

    bool save = ImGui::InputText("##cagepath", &cagePath_, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    save |= ImGui::Button("Save cage...");
    if (save) saveCage();
    if (!cageSaveStatus_.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(cageSaveFailed_ ? kRed : kGreen, "%s", cageSaveStatus_.c_str());
      ImGui::PopTextWrapPos();
    }
    ImGui::PopID();
  }

  void panelScreenshot() {
    if (!ImGui::CollapsingHeader("Screenshot")) return;
    ImGui::InputText("png", &screenshotPath_);
    if (ImGui::Button("Save PNG (window size)")) {
      try {
        int width = 0, height = 0;
        window_.framebufferSize(&width, &height);
        writePng(screenshotPath_,
                 renderImage(*renderer_, fieldShown(), paramShown(), cageShown(), camera_, draw_, width, height, bakeShown()));
        screenshotStatus_ = "wrote " + screenshotPath_;
        screenshotFailed_ = false;
      } catch (const std::exception& e) {
        screenshotStatus_ = e.what();
        screenshotFailed_ = true;
      }
    }
    if (!screenshotStatus_.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(screenshotFailed_ ? kRed : kGreen, "%s", screenshotStatus_.c_str());
      ImGui::PopTextWrapPos();
    }
  }

  // ---- Comb (issue 7 item 8): a session, the brushes, undo / redo, the --replay ----

  // What a worker job hands back: the session it owned, and what happened to it.
  struct CombJob {
    std::optional<Session> session;
    std::string error;                 // the job threw (nothing changed)
    std::optional<BrushResult> brush;  // a brush ran (success or rollback)
    BrushKind kind = BrushKind::Comb;  // ... this one
    // What ran (a brush, a feature line, a singularity operation) and its local
    // remeshing result (success or rollback); unset when nothing ran.
    std::string label;
    std::optional<LocalRemeshResult> remesh;
    std::string created;               // a session was created: its description
    CageDrawData draw;                 // of session->quads
    double seconds = 0;
    bool reusedPreview = false;        // a live preview of the same stroke was committed
  };

  // During a --replay the real pointer (Xvfb's sits mid-screen and reports a motion
  // when the window maps) must not reach the handlers: the replay alone drives them.
  bool liveInput() const { return options_.replayPath.empty(); }
  static void onCursorPos(GLFWwindow* window, double x, double y) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(window));
    if (app && app->liveInput()) app->cursorMoved(x, y);
  }
  static void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(window));
    if (app && app->imguiMouseButton_) app->imguiMouseButton_(window, button, action, mods);
    if (app && app->liveInput()) app->mouseButton(button, action, mods);
  }
  static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods) {
    auto* app = static_cast<App*>(glfwGetWindowUserPointer(window));
    if (app && app->imguiKey_) app->imguiKey_(window, key, scancode, action, mods);
    if (app && app->liveInput()) app->keyEvent(key, action, mods);
  }

  // A live preview reads the session: nothing may change or move it meanwhile.
  bool combBusy() const { return combJob_.valid() || live_.busy(); }
  bool canBrush() const { return session_.has_value() && !combBusy() && picker_; }

  double brushRadius() const { return combRadiusUi_ > 0 ? combRadiusUi_ : defaultRadius_; }

  void mouseButton(int button, int action, int mods) {
    if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      boxSelectButton(action, mods);
      return;
    }
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    if (action == GLFW_PRESS) {
      const bool wanted = brushMode_ || (mods & GLFW_MOD_CONTROL);
      // Alt+drag moves a singularity whatever the tool; so does the brush gesture
      // with the "move singularity" tool.
      const bool moveWanted = (mods & GLFW_MOD_ALT) || (wanted && combToolUi_ == kToolMoveSingularity);
      if (!(wanted || moveWanted) || !canBrush() || ImGui::GetIO().WantCaptureMouse) return;
      if ((mods & GLFW_MOD_ALT) && (mods & GLFW_MOD_SHIFT)) {
        toggleMergeSelection();  // a click, not a drag: the camera stays until the release
        clickConsumed_ = true;
        return;
      }
      if (moveWanted) {
        beginSingularityDrag();
        return;
      }
      brushing_ = true;
      releasePending_ = false;
      live_.reset();
      livePreviewShown_ = false;
      stroke_.clear();
      lastPixel_ = {static_cast<int>(std::floor(cursorX_)), static_cast<int>(std::floor(cursorY_))};
      addStrokePixel(lastPixel_[0], lastPixel_[1]);
      refreshStrokePreview();
    } else if (action == GLFW_RELEASE && brushing_) {
      brushing_ = false;
      // A running preview still reads the session: the release waits for it (pollLive),
      // cancelled unless it runs on the final stroke (then it is the one committed).
      if (live_.busy()) {
        if (live_.runningSamples() != stroke_.size()) live_.cancel();
        releasePending_ = true;
      } else {
        finishStroke();
      }
    } else if (action == GLFW_RELEASE && movingFrom_) {
      endSingularityDrag();
    } else if (action == GLFW_RELEASE) {
      clickConsumed_ = false;
    }
  }

  void cursorMoved(double x, double y) {
    cursorX_ = x;
    cursorY_ = y;
    if (boxFrom_) return;  // the box follows the cursor (drawSelectionBox)
    if (movingFrom_) {
      updateMoveTarget();
      return;
    }
    if (!brushing_) return;
    const std::array<int, 2> pixel = {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
    if (pixel == lastPixel_) return;
    // A fast drag skips pixels: cast a ray through each pixel in between.
    const auto line = bresenhamLine(lastPixel_[0], lastPixel_[1], pixel[0], pixel[1]);
    for (size_t i = 1; i < line.size(); ++i) addStrokePixel(line[i][0], line[i][1]);
    lastPixel_ = pixel;
    refreshStrokePreview();
    startLivePreview();
  }

  void finishStroke() {
    if (combToolUi_ == kToolFeatureLine)
      runFeatureLine();
    else
      runBrush();
  }

  // ---- Live update (issue 7 item 8): the local solve re-run while the stroke is drawn ----

  bool liveWanted() const {
    return liveUi_ && brushing_ && session_ && combToolUi_ != kToolFeatureLine && combToolUi_ != kToolMoveSingularity &&
           stroke_.size() >= (brushKind() == BrushKind::Comb ? 2u : 1u);
  }

  BrushOptions strokeBrushOptions() const {
    BrushOptions brush;
    brush.kind = brushKind();
    brush.radius = brushRadius();
    brush.keepConstraints = combKeepUi_;
    return brush;
  }

  void startLivePreview() {
    if (liveWanted()) live_.maybeStart(*session_, stroke_, strokeBrushOptions());
  }

  // A finished preview is shown (its cage; the session stays as it was), the next one
  // starts if the stroke has grown, and a release that waited for it goes ahead.
  void pollLive() {
    const LivePreview* done = live_.poll();
    if (!done) {
      // A cancelled preview ended (or none runs): the next one starts on the stroke as
      // it is now, and a release that waited goes ahead.
      if (live_.busy()) return;
      if (brushing_) startLivePreview();
      if (releasePending_ && !live_.busy()) {
        releasePending_ = false;
        finishStroke();
      }
      return;
    }
    const LocalRemeshResult& m = done->preview.result.remesh;
    const bool applied = done->error.empty() && m.success;
    if (done->draw && brushing_) {
      cageRenderer_->upload(*done->draw, {});
      livePreviewShown_ = true;
    }
    // The field overlay, when one is shown, follows the preview too.
    if (done->field && brushing_ && (liveFieldShown_ || !fieldRenderer_->empty())) {
      fieldRenderer_->upload(*done->field);
      liveFieldShown_ = true;
    }
    liveStatus_ = !done->error.empty() ? done->error
                  : applied           ? "region " + std::to_string(m.regionFaces) + " faces"
                                      : "would roll back: " + m.message;
    std::cout << "live preview " << live_.totalPreviews() << ": " << done->preview.samples.size() << " samples, "
              << (done->error.empty() ? std::string(applied ? "applied" : "rolled back") : "error: " + done->error)
              << ", region " << m.regionFaces << " faces, solve " << m.seconds.total << " s, job " << done->seconds
              << " s\n";
    if (brushing_) startLivePreview();
    if (releasePending_ && !live_.busy()) {
      releasePending_ = false;
      finishStroke();
    }
  }

  void keyEvent(int key, int action, int mods) {
    if (action != GLFW_PRESS || ImGui::GetIO().WantTextInput) return;
    // C / E / R / L / M pick the tool (comb, eraser, reparameterize, feature line, move
    // singularity) like the radio buttons; H toggles hard feature lines; S splits the
    // singularity under the cursor, G merges the selection. (F is taken: fit.)
    if (!(mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT))) {
      if (key == GLFW_KEY_C) combToolUi_ = kToolComb;
      if (key == GLFW_KEY_E) combToolUi_ = kToolErase;
      if (key == GLFW_KEY_R) combToolUi_ = kToolReparameterize;
      if (key == GLFW_KEY_L) combToolUi_ = kToolFeatureLine;
      if (key == GLFW_KEY_M) combToolUi_ = kToolMoveSingularity;
      if (key == GLFW_KEY_H) featureHardUi_ = !featureHardUi_;
      if (key == GLFW_KEY_V) liveUi_ = !liveUi_;
      if (key == GLFW_KEY_S) splitSingularityUnderCursor();
      if (key == GLFW_KEY_G) mergeSelection();
      return;
    }
    if (!(mods & GLFW_MOD_CONTROL) || key != GLFW_KEY_Z) return;
    if (mods & GLFW_MOD_SHIFT)
      redoEdit();
    else
      undoEdit();
  }

  void addStrokePixel(int x, int y) {
    int width = 0, height = 0;
    window_.windowSize(&width, &height);
    if (width <= 0 || height <= 0) return;
    const Ray ray = screenRay(camera_.view(), camera_.projection(static_cast<float>(width) / static_cast<float>(height)),
                              x, y, width, height);
    const std::optional<PickHit> hit = picker_->pick(ray);
    if (!hit) return;  // off the surface: the stroke continues where it comes back
    if (!stroke_.empty() && stroke_.back().face == hit->sample.face && stroke_.back().bary == hit->sample.bary) return;
    stroke_.push_back(hit->sample);
  }

  void refreshStrokePreview() {
    if (!combMesh_) return;
    std::vector<float> region;
    if (!stroke_.empty()) region = regionTriangles(*combMesh_, strokeRegion(*combMesh_, stroke_, brushRadius()).faces);
    brushRenderer_->upload(strokeSegments(*combMesh_, stroke_), region, static_cast<float>(0.05 * defaultRadius_ / 12.0));
  }

  BrushKind brushKind() const {
    return combToolUi_ == kToolErase           ? BrushKind::Erase
           : combToolUi_ == kToolReparameterize ? BrushKind::Reparameterize
                                                : BrushKind::Comb;
  }

  void runBrush() {
    const BrushKind kind = brushKind();
    if (stroke_.size() < (kind == BrushKind::Comb ? 2u : 1u)) {
      combStatus_ = stroke_.empty() ? "the stroke missed the surface" : "a comb stroke needs two samples on the surface";
      combFailed_ = true;
      brushRenderer_->clear();
      return;
    }
    const BrushOptions brush = strokeBrushOptions();
    combStatus_ = std::string(toString(kind)) + ": " + std::to_string(stroke_.size()) + " samples ...";
    combFailed_ = false;
    // The last live preview ran on exactly this stroke: commit it instead of solving again.
    if (std::optional<BrushPreview> preview = live_.takeMatching(stroke_, brush)) {
      startCombJob([s = std::move(*session_), p = std::move(*preview)]() mutable {
        CombJob job;
        job.kind = p.options.kind;
        job.label = toString(p.options.kind);
        job.reusedPreview = true;
        const auto t = std::chrono::steady_clock::now();
        job.brush = commitBrushPreview(s, std::move(p));
        job.remesh = job.brush->remesh;
        if (job.remesh->success) job.draw = makeCageDrawData(s.quads);
        job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        job.session = std::move(s);
        return job;
      });
      session_.reset();
      return;
    }
    startCombJob([s = std::move(*session_), samples = stroke_, brush]() mutable {
      CombJob job;
      job.kind = brush.kind;
      job.label = toString(brush.kind);
      const auto t = std::chrono::steady_clock::now();
      try {
        job.brush = applyBrush(s, samples, brush);
        job.remesh = job.brush->remesh;
        job.draw = makeCageDrawData(s.quads);
      } catch (const std::exception& e) {
        job.error = e.what();
      }
      job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      job.session = std::move(s);
      return job;
    });
    session_.reset();
  }

  template <class F>
  void startCombJob(F&& f) {
    combJob_ = std::async(std::launch::async, std::forward<F>(f));
  }

  void pollComb() {
    if (!combJob_.valid() || combJob_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    CombJob job = combJob_.get();
    brushRenderer_->clear();
    setMergeSelection({});  // its vertices may no longer be singular
    if (!job.created.empty()) {
      if (!job.error.empty() || !job.session) {
        combStatus_ = "session failed: " + job.error;
        combFailed_ = true;
        return;
      }
      adoptSession(std::move(*job.session), job.created + " in " + formatDouble(job.seconds) + " s");
      return;
    }
    session_ = std::move(job.session);
    if (!job.error.empty()) {
      combStatus_ = job.error;
      combFailed_ = true;
      return;
    }
    lastRemesh_ = job.remesh;
    const LocalRemeshResult& m = *job.remesh;
    combFailed_ = !m.success;
    combStatus_ = job.label + (m.success ? ": " : " rolled back: ") + m.message;
    if (m.success) {
      cageRenderer_->upload(job.draw, {});
      uploadLineEdges();
    } else if (livePreviewShown_) {
      cageRenderer_->upload(makeCageDrawData(session_->quads), {});  // the preview's cage goes
    }
    if (liveFieldShown_) {  // the overlay a preview drew: the session's field, or as before the stroke
      if (m.success)
        fieldRenderer_->upload(makeSessionFieldDraw(session_->mesh, session_->geometry, session_->state));
      else
        uploadField();
    }
    livePreviewShown_ = false;
    liveFieldShown_ = false;
    std::cout << "comb: " << job.label << " region " << m.regionFaces
              << " faces, grown " << m.grown << ", " << (m.success ? "applied" : "rolled back") << ", "
              << m.seconds.total << " s (" << m.message << ")" << (job.reusedPreview ? " [live preview committed]" : "")
              << "\n";
  }

  // A session (created, opened or loaded with --session) becomes the one brushed; the
  // shown cage is its quad mesh.
  void adoptSession(Session session, const std::string& status) {
    combMesh_ = std::make_shared<const TriMesh>(session.mesh);
    picker_ = std::make_unique<TrianglePicker>(*combMesh_);
    const double h = session.state.map.scale > 0 ? 1.0 / session.state.map.scale : 0;
    defaultRadius_ = defaultStrokeRadius(h);
    combRadiusUi_ = static_cast<float>(defaultRadius_);
    edgeLength_ = h;
    session_ = std::move(session);
    lastRemesh_.reset();
    uploadSessionCage();
    combStatus_ = status;
    combFailed_ = false;
  }

  void uploadSessionCage() {
    cagePreview_.reset();
    cageUploaded_ = SubdivisionSettings{};
    cageRenderer_->upload(makeCageDrawData(session_->quads), {});
    uploadLineEdges();
    setMergeSelection({});  // undo / redo / a new session: its vertices may no longer be singular
  }

  void dropSession() {
    if (combJob_.valid()) combJob_.wait();
    live_.reset();
    releasePending_ = false;
    combJob_ = {};
    session_.reset();
    combMesh_.reset();
    picker_.reset();
    brushing_ = false;
    movingFrom_.reset();
    stroke_.clear();
    if (brushRenderer_) brushRenderer_->clear();
    if (lineRenderer_) lineRenderer_->clear();
    boxFrom_.reset();
    setMergeSelection({});
  }

  void startSession() {
    if (!mesh_ || !mesh_->tri || combBusy()) return;
    dropSession();
    SessionSettings settings;
    settings.targetFaces = combFacesUi_;
    // The field panel's pair cancellation goes into the session (and its file).
    if (fieldUi_.solver == FieldSolverKind::Miq) settings.cancelPairs = fieldUi_.cancelPairs;
    combStatus_ = "creating a session at " + std::to_string(combFacesUi_) + " faces ...";
    combFailed_ = false;
    startCombJob([mesh = *mesh_->tri, settings]() {
      CombJob job;
      const auto t = std::chrono::steady_clock::now();
      job.created = "session at " + std::to_string(settings.targetFaces) + " faces";
      try {
        job.session = createSession(mesh, settings);
      } catch (const std::exception& e) {
        job.error = e.what();
      }
      job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      return job;
    });
  }

  void openSession(const std::string& path) {
    if (combBusy()) return;
    try {
      Session session = loadSession(path);
      setMesh(sessionMesh(session, path));
      pathInput_ = path;
      adoptSession(std::move(session), "opened " + baseName(path));
    } catch (const std::exception& e) {
      combStatus_ = e.what();
      combFailed_ = true;
    }
  }

  void undoEdit() {
    if (!session_ || combBusy()) return;
    if (undo(*session_)) {
      uploadSessionCage();
      combStatus_ = "undone";
    } else {
      combStatus_ = "nothing to undo";
    }
    combFailed_ = false;
  }

  void redoEdit() {
    if (!session_ || combBusy()) return;
    if (redo(*session_)) {
      uploadSessionCage();
      combStatus_ = "redone";
    } else {
      combStatus_ = "nothing to redo";
    }
    combFailed_ = false;
  }

  void saveSessionTo(const std::string& path) {
    if (!session_) return;
    try {
      saveSession(*session_, path);  // atomic
      combStatus_ = "wrote " + path;
      combFailed_ = false;
    } catch (const std::exception& e) {
      combStatus_ = e.what();
      combFailed_ = true;
    }
  }

  // ---- Edits (issue 9): the feature-line pen and singularity operations ----

  void drawEditOverlays(int width, int height) {
    const Eigen::Matrix4f view = camera_.view();
    const Eigen::Matrix4f projection = camera_.projection(static_cast<float>(width) / static_cast<float>(height));
    if (showLineEdges_) lineRenderer_->draw(view, projection, width, height);
    brushRenderer_->draw(view, projection, width, height);
    selectionRenderer_->draw(view, projection, height);
  }

  // The session's hard line edges (FieldConstraints::lineEdge), over the cage.
  void uploadLineEdges() {
    if (!lineRenderer_ || !session_ || !combMesh_) return;
    lineRenderer_->upload(lineEdgeSegments(*combMesh_, session_->state.constraints.lineEdge), {},
                          static_cast<float>(0.05 * defaultRadius_ / 12.0));
  }

  // The stroke becomes a feature line: snapped to the shortest edge path through its
  // samples (a loop when it ends within one target edge of its start, as the CLI does),
  // then one local operation; undo / redo as for strokes.
  void runFeatureLine() {
    if (stroke_.size() < 2) {
      combStatus_ = stroke_.empty() ? "the stroke missed the surface" : "a feature line needs two samples on the surface";
      combFailed_ = true;
      brushRenderer_->clear();
      return;
    }
    FeatureLineOptions line;
    line.hard = featureHardUi_;
    line.radius = brushRadius();
    line.keepConstraints = combKeepUi_;
    FeatureLineSnapOptions snap;
    snap.closeDistance = edgeLength_;
    const std::string label = line.hard ? "hard feature line" : "soft feature line";
    combStatus_ = label + ": " + std::to_string(stroke_.size()) + " samples ...";
    combFailed_ = false;
    startCombJob([s = std::move(*session_), samples = stroke_, line, snap, label]() mutable {
      CombJob job;
      job.label = label;
      const auto t = std::chrono::steady_clock::now();
      try {
        const FeatureLinePath path = snapFeatureLine(s.mesh, samples, snap);
        job.label += " (" + std::to_string(path.edges.size()) + " edges" + (path.closed ? ", closed" : "") + ")";
        job.remesh = applyFeatureLine(s, path, line).remesh;
        job.draw = makeCageDrawData(s.quads);
      } catch (const std::exception& e) {
        job.error = label + ": " + e.what();
      }
      job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      job.session = std::move(s);
      return job;
    });
    session_.reset();
  }

  // One singularity operation as a worker job (Pin / Unpin run there too: cheap, but
  // the session is owned by one place at a time).
  void runSingularityEdit(SingularityEditOptions edit, const std::string& label) {
    if (!session_ || combBusy()) return;
    combStatus_ = label + " ...";
    combFailed_ = false;
    startCombJob([s = std::move(*session_), edit, label]() mutable {
      CombJob job;
      job.label = label;
      const auto t = std::chrono::steady_clock::now();
      try {
        job.remesh = editSingularities(s, edit).remesh;
        job.draw = makeCageDrawData(s.quads);
      } catch (const std::exception& e) {
        job.error = label + ": " + e.what();  // a request that does not fit: nothing changed
      }
      job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      job.session = std::move(s);
      return job;
    });
    session_.reset();
  }

  // The interior singularity drawn nearest the cursor (within 14 px, not hidden).
  std::optional<int> singularityUnderCursor() const {
    if (!session_ || !combMesh_ || !picker_) return std::nullopt;
    int width = 0, height = 0;
    window_.windowSize(&width, &height);
    if (width <= 0 || height <= 0) return std::nullopt;
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    return pickSingularity(*combMesh_, interiorSingularities(), camera_.view(), camera_.projection(aspect), width, height,
                           cursorX_, cursorY_, visiblePick());
  }

  std::vector<int> interiorSingularities() const {
    std::vector<int> interior;
    for (int v : session_->state.singularVertices)
      if (!combMesh_->is_boundary(combMesh_->vertex_handle(static_cast<unsigned>(v)))) interior.push_back(v);
    return interior;
  }

  // Hidden singularities (behind the surface) are never picked or boxed.
  SingularityPickOptions visiblePick() const {
    SingularityPickOptions pick;
    pick.picker = picker_.get();
    pick.visibleTolerance = 0.5 * edgeLength_;
    return pick;
  }

  void beginSingularityDrag() {
    const std::optional<int> v = singularityUnderCursor();
    if (!v) {
      combStatus_ = "no singularity under the cursor";
      combFailed_ = true;
      return;
    }
    movingFrom_ = *v;
    moveTarget_ = *v;
    combStatus_ = "moving singularity " + std::to_string(*v);
    combFailed_ = false;
    brushRenderer_->clear();
  }

  // The mesh vertex nearest the surface point under the cursor (-1: off the surface),
  // and the edge path the move's corridor follows, drawn as the preview.
  void updateMoveTarget() {
    int width = 0, height = 0;
    window_.windowSize(&width, &height);
    if (width <= 0 || height <= 0 || !combMesh_) return;
    const Ray ray = screenRay(camera_.view(), camera_.projection(static_cast<float>(width) / static_cast<float>(height)),
                              std::floor(cursorX_), std::floor(cursorY_), width, height);
    const std::optional<PickHit> hit = picker_->pick(ray);
    const int target = hit ? nearestVertex(*combMesh_, hit->sample) : -1;
    if (target == moveTarget_) return;
    moveTarget_ = target;
    brushRenderer_->clear();
    if (target < 0 || target == *movingFrom_) return;
    const std::optional<SurfaceSample> a = sampleAtVertex(*combMesh_, *movingFrom_), b = sampleAtVertex(*combMesh_, target);
    if (!a || !b) return;
    try {
      const FeatureLinePath path = snapFeatureLine(*combMesh_, {*a, *b});
      brushRenderer_->upload(vertexPathSegments(*combMesh_, path.vertices, style::kMovePathRGB8), {},
                             static_cast<float>(0.05 * defaultRadius_ / 12.0));
    } catch (const std::invalid_argument&) {
      // no path (another component): no preview; the operation will say why
    }
  }

  void endSingularityDrag() {
    updateMoveTarget();
    const int from = *movingFrom_, to = moveTarget_;
    movingFrom_.reset();
    brushRenderer_->clear();
    if (to < 0) {
      combStatus_ = "released off the surface: the singularity stays";
      combFailed_ = true;
      return;
    }
    if (to == from) {
      combStatus_ = "released on the singularity: it stays";
      combFailed_ = false;
      return;
    }
    SingularityEditOptions edit;
    edit.kind = SingularityEditKind::Move;
    edit.vertices = {from, to};
    runSingularityEdit(edit, "move singularity " + std::to_string(from) + " -> " + std::to_string(to));
  }

  // Alt+shift+click adds the singularity under the cursor to the merge selection (or
  // takes it out again); G merges the selection into one vertex.
  void toggleMergeSelection() {
    const std::optional<int> v = singularityUnderCursor();
    if (!v) {
      combStatus_ = "merge selection: no singularity under the cursor";
      combFailed_ = true;
      return;
    }
    std::vector<int> selection = mergeSelection_;
    const auto at = std::find(selection.begin(), selection.end(), *v);
    if (at == selection.end())
      selection.push_back(*v);
    else
      selection.erase(at);
    setMergeSelection(std::move(selection));
    combStatus_ = "merge selection: " + vertexList(mergeSelection_);
    combFailed_ = false;
  }

  // Shift+right drag spans a box on the screen; on release the visible interior
  // singularities inside it become the merge selection (shift+ctrl: added to it).
  void boxSelectButton(int action, int mods) {
    if (action == GLFW_PRESS) {
      if (!(mods & GLFW_MOD_SHIFT) || !canBrush() || ImGui::GetIO().WantCaptureMouse) return;
      boxFrom_ = Eigen::Vector2d(cursorX_, cursorY_);
      boxAdds_ = (mods & GLFW_MOD_CONTROL) != 0;
      return;
    }
    if (action != GLFW_RELEASE || !boxFrom_) return;
    const Eigen::Vector2d from = *boxFrom_;
    boxFrom_.reset();
    if (!session_ || !combMesh_ || !picker_) return;
    int width = 0, height = 0;
    window_.windowSize(&width, &height);
    if (width <= 0 || height <= 0) return;
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const std::vector<int> inside =
        singularitiesInBox(*combMesh_, interiorSingularities(), camera_.view(), camera_.projection(aspect), width, height,
                           from.x(), from.y(), cursorX_, cursorY_, visiblePick());
    std::vector<int> selection = boxAdds_ ? mergeSelection_ : std::vector<int>{};
    for (int v : inside)
      if (std::find(selection.begin(), selection.end(), v) == selection.end()) selection.push_back(v);
    setMergeSelection(std::move(selection));
    combStatus_ = "merge selection: " + vertexList(mergeSelection_);
    combFailed_ = false;
    std::cout << "comb: box selection " << vertexList(mergeSelection_) << "\n";
  }

  // The box being dragged, on top of everything (ImGui's foreground list).
  void drawSelectionBox() const {
    if (!boxFrom_) return;
    const auto c = style::kSelectionRGB8;
    const ImVec2 a(static_cast<float>(boxFrom_->x()), static_cast<float>(boxFrom_->y()));
    const ImVec2 b(static_cast<float>(cursorX_), static_cast<float>(cursorY_));
    ImDrawList* list = ImGui::GetForegroundDrawList();
    list->AddRectFilled(a, b, IM_COL32(c[0], c[1], c[2], 40));
    list->AddRect(a, b, IM_COL32(c[0], c[1], c[2], 255), 0.0f, 0, 1.5f);
  }

  // The merge selection and its overlay (each selected singularity ringed, its valence
  // disc on top) change together.
  void setMergeSelection(std::vector<int> selection) {
    mergeSelection_ = std::move(selection);
    if (!selectionRenderer_) return;
    if (mergeSelection_.empty() || !session_ || !combMesh_) {
      selectionRenderer_->clear();
      return;
    }
    std::vector<int> index4;
    for (int v : mergeSelection_) index4.push_back(vertexIndex4(session_->mesh, session_->geometry, session_->state.field, v));
    selectionRenderer_->upload(selectionPoints(*combMesh_, mergeSelection_, index4),
                               static_cast<float>(0.6 * edgeLength_));
  }

  static std::string vertexList(const std::vector<int>& vertices) {
    std::string text;
    for (int v : vertices) text += (text.empty() ? "" : ", ") + std::to_string(v);
    return text.empty() ? "empty" : text;
  }

  void mergeSelection() {
    if (!canBrush()) return;
    if (mergeSelection_.size() < 2) {
      combStatus_ = "merge: select two or more singularities (alt+shift+click or shift+right drag)";
      combFailed_ = true;
      return;
    }
    SingularityEditOptions edit;
    edit.kind = SingularityEditKind::Merge;
    edit.vertices = mergeSelection_;
    setMergeSelection({});
    runSingularityEdit(edit, "merge singularities " + vertexList(edit.vertices));
  }

  void splitSingularityUnderCursor() {
    if (!canBrush()) return;
    const std::optional<int> v = singularityUnderCursor();
    if (!v) {
      combStatus_ = "split: no singularity under the cursor";
      combFailed_ = true;
      return;
    }
    SingularityEditOptions edit;
    edit.kind = SingularityEditKind::Split;
    edit.vertices = {*v};
    runSingularityEdit(edit, "split singularity " + std::to_string(*v));
  }

  void panelSingularities() {
    if (!session_) return;
    const FieldConstraints& c = session_->state.constraints;
    ImGui::TextColored(kGrey, "%zu singularities, %zu pinned; %d hard line edges", session_->state.singularVertices.size(),
                       userIndexTargets(*session_).size(), c.lineEdges());  // not the pair cancellation's
    ImGui::BeginDisabled(combBusy());
    if (ImGui::Button("Pin all")) {
      SingularityEditOptions edit;
      edit.kind = SingularityEditKind::Pin;
      runSingularityEdit(edit, "pin");
    }
    ImGui::SameLine();
    if (ImGui::Button("Unpin all")) {
      SingularityEditOptions edit;
      edit.kind = SingularityEditKind::Unpin;
      runSingularityEdit(edit, "unpin");
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::Checkbox("show lines", &showLineEdges_);
    ImGui::TextColored(kGrey, "alt+drag: move a singularity; S: split the one under the cursor");
    ImGui::TextColored(kGrey, "alt+shift+click or shift+right drag selects: %s", vertexList(mergeSelection_).c_str());
    ImGui::BeginDisabled(combBusy() || mergeSelection_.size() < 2);
    if (ImGui::SmallButton("Merge (G)")) mergeSelection();
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::SmallButton("clear")) setMergeSelection({});
  }

  void panelComb() {
    if (!mesh_ || !mesh_->tri) return;
    ImGui::SetNextItemOpen(session_.has_value() || combBusy(), ImGuiCond_FirstUseEver);
    if (!ImGui::CollapsingHeader("Comb")) return;
    ImGui::PushID("comb");
    ImGui::BeginDisabled(combBusy());
    if (ImGui::Button("Start session")) startSession();
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("faces", &combFacesUi_, 100, 1000);
    combFacesUi_ = std::clamp(combFacesUi_, 50, 1000000);
    ImGui::SetNextItemWidth(220);
    ImGui::InputText("##session", &sessionPathUi_);
    ImGui::SameLine();
    if (ImGui::Button("Open")) openSession(sessionPathUi_);
    ImGui::SameLine();
    ImGui::BeginDisabled(!session_);
    if (ImGui::Button("Save")) saveSessionTo(sessionPathUi_);
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    if (combBusy()) ImGui::TextColored(kYellow, "%s", combStatus_.c_str());
    if (!session_ && !combBusy()) {
      if (!combStatus_.empty()) ImGui::TextColored(combFailed_ ? kRed : kGrey, "%s", combStatus_.c_str());
      ImGui::TextColored(kGrey, "no session: start one or open a .qcs file");
      ImGui::PopID();
      return;
    }
    ImGui::RadioButton("comb", &combToolUi_, kToolComb);
    ImGui::SameLine();
    ImGui::RadioButton("eraser", &combToolUi_, kToolErase);
    ImGui::SameLine();
    ImGui::RadioButton("reparameterize", &combToolUi_, kToolReparameterize);
    ImGui::RadioButton("feature line", &combToolUi_, kToolFeatureLine);
    ImGui::SameLine();
    ImGui::Checkbox("hard", &featureHardUi_);
    ImGui::SameLine();
    ImGui::RadioButton("move singularity", &combToolUi_, kToolMoveSingularity);
    ImGui::SetNextItemWidth(200);
    ImGui::SliderFloat("radius", &combRadiusUi_, static_cast<float>(defaultRadius_ / 6), static_cast<float>(defaultRadius_ * 4),
                       "%.4g");
    ImGui::SameLine();
    if (ImGui::SmallButton("default")) combRadiusUi_ = static_cast<float>(defaultRadius_);
    ImGui::Checkbox("keep earlier strokes", &combKeepUi_);
    ImGui::SameLine();
    ImGui::Checkbox("brush mode", &brushMode_);
    ImGui::Checkbox("Live update", &liveUi_);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("re-run the local solve while the stroke is drawn (V)");
    if (liveUi_ && (live_.busy() || brushing_ || live_.last())) {
      ImGui::SameLine();
      ImGui::TextColored(live_.busy() ? kYellow : kGrey, "%s", live_.busy() ? "live ..." : "live");
      if (const LivePreview* last = live_.last())
        ImGui::TextColored(kGrey, "live preview %d: %zu samples, %s s, %s", live_.strokePreviews(),
                           last->preview.samples.size(), formatDouble(last->preview.result.remesh.seconds.total).c_str(),
                           liveStatus_.c_str());
    }
    ImGui::BeginDisabled(combBusy());
    ImGui::BeginDisabled(!session_ || session_->undo.empty());
    if (ImGui::Button("Undo")) undoEdit();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!session_ || session_->redo.empty());
    if (ImGui::Button("Redo")) redoEdit();
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    if (session_)
      ImGui::TextColored(kGrey, "%zu undo, %zu redo; %zu quads", session_->undo.size(), session_->redo.size(),
                         static_cast<size_t>(session_->quads.n_faces()));
    if (!combBusy() && !combStatus_.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(combFailed_ ? kRed : kGreen, "%s", combStatus_.c_str());
      ImGui::PopTextWrapPos();
    }
    if (lastRemesh_) {
      const LocalRemeshResult& m = *lastRemesh_;
      ImGui::TextColored(kGrey, "last: region %d faces, grown %d, %s s", m.regionFaces, m.grown,
                         formatDouble(m.seconds.total).c_str());
    }
    ImGui::TextColored(kGrey, "%s", brushMode_ ? "left drag strokes" : "ctrl+left drag strokes");
    panelSingularities();
    ImGui::PopID();
  }

  // The replay: events in file order, each not before its frame (counted from the first
  // frame with no startup job), "wait_idle" holding the rest until no job runs. True
  // once every event is delivered and the last job has finished.
  bool replayStep(int frame) {
    if (replayStart_ < 0) {
      if (working()) return false;
      replayStart_ = frame;
    }
    const int local = frame - replayStart_;
    while (replayNext_ < replay_.size()) {
      const ReplayEvent& e = replay_[replayNext_];
      if (e.frame > local) return false;
      if (e.type == ReplayEvent::Type::WaitIdle) {
        if (working()) return false;
        ++replayNext_;
        continue;
      }
      switch (e.type) {
        case ReplayEvent::Type::Move: cursorMoved(e.x, e.y); break;
        case ReplayEvent::Type::Press: mouseButton(e.button, GLFW_PRESS, e.mods); break;
        case ReplayEvent::Type::Release: mouseButton(e.button, GLFW_RELEASE, e.mods); break;
        case ReplayEvent::Type::Key:
          keyEvent(e.key, GLFW_PRESS, e.mods);
          keyEvent(e.key, GLFW_RELEASE, e.mods);
          break;
        case ReplayEvent::Type::WaitIdle: break;
      }
      ++replayNext_;
      return false;  // one event a frame: the frame between draws the stroke preview
    }
    if (working()) return false;
    return ++replayIdleFrames_ >= 3;
  }

  int finishReplay(int width, int height) {
    int code = kExitOk;
    if (!options_.saveSessionPath.empty()) {
      if (!session_) {
        std::cerr << "quadcage-viewer: --save-session: no session to save\n";
        return kExitBadInput;
      }
      try {
        saveSession(*session_, options_.saveSessionPath);
      } catch (const std::exception& e) {
        std::cerr << "quadcage-viewer: " << e.what() << "\n";
        return kExitBadInput;
      }
    }
    if (!options_.screenshotPath.empty()) {
      try {
        // The scene as the window shows it (a stroke still being drawn included),
        // without the panel.
        Offscreen target(width, height);
        target.bindForDrawing();
        drawScene(*renderer_, fieldShown(), paramShown(), cageShown(), camera_, draw_, width, height, bakeShown());
        drawEditOverlays(width, height);
        target.resolve();
        const Image image = readPixels(width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        writePng(options_.screenshotPath, image);
      } catch (const std::exception& e) {
        std::cerr << "quadcage-viewer: " << e.what() << "\n";
        code = kExitBadInput;
      }
    }
    if (!combStatus_.empty()) std::cout << "comb status: " << combStatus_ << "\n";
    std::cout << "live previews: " << live_.totalPreviews() << "\n";
    std::cout << "live previews cancelled: " << live_.cancelledPreviews() << "\n";
    return code;
  }

  void panelHelp() {
    if (!ImGui::CollapsingHeader("Help")) return;
    ImGui::BulletText("left drag: orbit");
    ImGui::BulletText("right / middle / shift+left drag: pan");
    ImGui::BulletText("wheel: zoom");
    ImGui::BulletText("F: fit   W: wireframe   1-4: front/side/top/iso");
    ImGui::BulletText("drop a mesh file on the window to open it");
    ImGui::BulletText("Comb: ctrl+left drag (or Brush mode) strokes; C / E / R comb / eraser / reparameterize;");
    ImGui::BulletText("L feature line (H: hard), M / alt+drag: move a singularity, S: split the one under the cursor;");
    ImGui::BulletText("alt+shift+click or shift+right drag: select singularities, G: merge them;");
    ImGui::BulletText("V: live update while a stroke is drawn; ctrl+Z undo, ctrl+shift+Z redo");
    ImGui::TextColored(kGrey, "%s", glInfo_.c_str());
  }

  ViewerOptions options_;
  Window window_;
  ImGuiLayer imgui_;
  std::unique_ptr<MeshRenderer> renderer_;
  std::unique_ptr<FieldRenderer> fieldRenderer_;
  Camera camera_;
  DrawOptions draw_;

  std::unique_ptr<LoadedMesh> mesh_;
  RenderData cageRender_;
  size_t maxValence_ = 0;
  size_t faceCorners_ = 0;  // sum of face valences: level 1 has this many quads
  size_t cageFaces_ = 0;
  size_t shownFaces_ = 0;
  std::unique_ptr<SubdivisionPreview> preview_;
  SubdivisionSettings subdivUi_;
  SubdivisionSettings uploaded_;
  std::unique_ptr<FieldPreview> field_;  // null for polygon meshes
  FieldSettings fieldUi_;
  float cancelPairsUi_ = static_cast<float>(defaultPairCancellationDistance);  // the slider's distance, kept while the checkbox is off
  std::unique_ptr<ParamRenderer> paramRenderer_;
  std::unique_ptr<ParamPreview> param_;  // null for polygon meshes
  std::unique_ptr<SmoothOptimizer> smooth_;  // null for polygon meshes
  bool smoothShown_ = false;                 // the optimizer's map is the one drawn
  int smoothFacesUi_ = 2000;
  SmoothWeights smoothWeightsUi_;
  int smoothWeightsStage_ = -1;
  bool smoothWeightsEdited_ = false;
  bool smoothPanelOpen_ = false;      // --smooth: the panel starts expanded
  bool smoothFinishPending_ = false;  // --smooth-finish: once the requested steps are done
  std::optional<BakeView> bake_;  // --bake: the folder's cage and maps
  std::unique_ptr<BakeRenderer> bakeRenderer_;
  int bakeMapIndex_ = 0;
  std::string bakeError_;
  std::unique_ptr<CageRenderer> cageRenderer_;
  std::unique_ptr<RemeshPreview> remesh_;          // null for polygon meshes
  std::unique_ptr<SubdivisionPreview> cagePreview_;  // of the last cage, null before one arrives
  bool subdivideCage_ = false;
  SubdivisionSettings cageSubdivUi_;
  SubdivisionSettings cageUploaded_;
  std::string cagePath_ = "cage.obj";
  std::string cageSaveStatus_;
  bool cageSaveFailed_ = false;
  int paramFacesUi_ = ParamSettings{}.targetFaces;
  float paramEdgeUi_ = 1.0f;
  bool paramByEdge_ = false;
  bool paramFeaturesUi_ = ParamSettings{}.features;
  bool fieldFromMap_ = false;  // the overlay shows the field under the map

  std::string pathInput_;
  std::string pendingOpen_;
  std::string loadError_;
  std::optional<ValidationReport> failedReport_;
  std::string screenshotPath_ = "quadcage-screenshot.png";
  std::string screenshotStatus_;
  bool screenshotFailed_ = false;
  std::string glInfo_;
  // Comb
  GLFWmousebuttonfun imguiMouseButton_ = nullptr;
  GLFWkeyfun imguiKey_ = nullptr;
  std::vector<ReplayEvent> replay_;
  size_t replayNext_ = 0;
  int replayStart_ = -1;
  int replayIdleFrames_ = 0;
  std::optional<Session> session_;  // empty while a job owns it
  std::future<CombJob> combJob_;
  std::shared_ptr<const TriMesh> combMesh_;  // the session's mesh: picking and the region preview
  std::unique_ptr<TrianglePicker> picker_;
  std::unique_ptr<BrushRenderer> brushRenderer_;
  std::unique_ptr<BrushRenderer> lineRenderer_;  // the session's hard feature-line edges
  std::optional<LocalRemeshResult> lastRemesh_;
  std::vector<SurfaceSample> stroke_;
  std::array<int, 2> lastPixel_{0, 0};
  double cursorX_ = 0, cursorY_ = 0;
  bool brushing_ = false;
  bool brushMode_ = false;
  enum Tool : int { kToolComb, kToolErase, kToolReparameterize, kToolFeatureLine, kToolMoveSingularity };
  int combToolUi_ = kToolComb;
  bool featureHardUi_ = false;
  bool showLineEdges_ = true;
  double edgeLength_ = 0;             // the session's target edge length (1 / map scale)
  std::optional<int> movingFrom_;      // the singularity being dragged
  int moveTarget_ = -1;                // ... and the vertex under the cursor (-1: off the surface)
  std::vector<int> mergeSelection_;    // singularities to merge (G); set through setMergeSelection
  std::unique_ptr<SelectionRenderer> selectionRenderer_;
  std::optional<Eigen::Vector2d> boxFrom_;  // shift+right drag: the box's first corner
  bool boxAdds_ = false;               // ... with ctrl: the box adds to the selection
  bool clickConsumed_ = false;         // a click selected: no orbit / pan until the release
  float combRadiusUi_ = 0;
  double defaultRadius_ = 0;
  bool combKeepUi_ = true;
  bool liveUi_ = true;             // "Live update": preview the stroke so far while drawing
  LiveBrush live_;
  bool releasePending_ = false;    // the stroke ended while a preview ran: finish it after
  bool livePreviewShown_ = false;  // the cage drawn is a preview's, not the session's
  bool liveFieldShown_ = false;    // the field overlay drawn is a preview's
  std::string liveStatus_;
  int combFacesUi_ = 2500;
  std::string sessionPathUi_ = "session.qcs";
  std::string combStatus_;
  bool combFailed_ = false;
};

int runInteractive(const ViewerOptions& options) {
  std::optional<LoadedMesh> initial;
  std::optional<Session> session;
  std::vector<ReplayEvent> replay;
  if (!options.replayPath.empty()) {
    std::ifstream in(options.replayPath);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      std::cerr << "quadcage-viewer: " << options.replayPath << ": cannot read the replay file\n";
      return kExitBadInput;
    }
    try {
      replay = parseReplay(text.str());
    } catch (const std::exception& e) {
      std::cerr << "quadcage-viewer: " << options.replayPath << ": " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (!options.sessionPath.empty()) {
    try {
      session = loadSession(options.sessionPath);
    } catch (const std::exception& e) {
      std::cerr << "quadcage-viewer: " << e.what() << "\n";
      return kExitBadInput;
    }
    initial = sessionMesh(*session, options.sessionPath);
  } else if (!options.meshPath.empty()) {
    try {
      initial = loadMesh(options.meshPath);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    }
  }
  std::optional<BakeView> bake;
  int bakeMap = 0;
  MapTexture bakeTexture;
  if (!options.bakeFolder.empty())
    if (int code = loadBake(options, &bake, &bakeMap, &bakeTexture); code != kExitOk) return code;
  try {
    App app(options, std::move(initial), std::move(bake), bakeMap, &bakeTexture, std::move(session), std::move(replay));
    return app.run();
  } catch (const WindowError& e) {
    std::cerr << "quadcage-viewer: " << e.what() << "\n";
    return kExitNoWindow;
  } catch (const std::exception& e) {
    std::cerr << "quadcage-viewer: OpenGL failure: " << e.what() << "\n";
    return kExitNoWindow;
  }
}

}  // namespace

int runViewer(const ViewerOptions& options) {
  // A replay runs the window (its input handlers); its screenshot is taken at the end.
  return options.screenshotPath.empty() || !options.replayPath.empty() ? runInteractive(options) : runScreenshot(options);
}

}  // namespace quadcage::viewer
