// quadcage report MESH -o report.html: the remesh pipeline, the quad-mesh quality, the
// baked maps and CPU renders (core/report) as one self-contained HTML page for review.
// Progress on stderr; the page is written atomically, and only when everything worked.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "CagePipeline.h"
#include "Commands.h"
#include "bake/ImageFiles.h"
#include "bake/MapBaker.h"
#include "io/AtomicFile.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "report/ReviewReport.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace quadcage::cli {

namespace {
namespace fs = std::filesystem;

struct ReportCliOptions {
  std::string input, output, maps = "distortion,flip,deviation";
  CageScale scale;
  int size = 1024, viewSize = 400, threads = 0;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string fmt(double v, const char* format = "%.3g") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

void checkReportPath(const std::string& path) {
  const fs::path p(path);
  const std::string ext = p.extension().string();
  if (ext != ".html" && ext != ".htm") throw std::invalid_argument("-o " + path + ": the report is HTML (use .html)");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw std::invalid_argument("-o " + path + ": is a folder");
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(parent, ec))
    throw std::invalid_argument("-o " + path + ": folder " + parent.string() + " does not exist");
}

int runReport(const ReportCliOptions& o) {
  checkReportPath(o.output);
  BakeOptions bake;
  bake.maps = parseBakeMaps(o.maps);
  bake.atlas.size = o.size;
  bake.threads = o.threads;
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  const auto start = Clock::now();
  auto t = Clock::now();
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  imageModulePath();  // OpenImageIO loads (or fails) before the work
  const double secondsLoad = since(t);
  progress("load (mesh, OpenImageIO)", secondsLoad);

  MiqCage cage = runMiqCage(o.input, load.mesh, o.scale, progress);
  const FieldStage& stage = cage.field;
  const MiqResult& map = cage.map.miq;
  const MapQuality& mapQuality = cage.mapQuality;
  const QuadExtractionStage& quads = cage.quads;
  const double secondsField = cage.secondsField, secondsMap = cage.secondsMap, secondsExtract = cage.secondsExtract;

  t = Clock::now();
  QuadMeshQuality quality = measureQuadMeshQuality(quads.quads, &load.mesh, {});
  const double secondsQuality = since(t);
  progress("quality", secondsQuality);

  BakeResult baked = bakeMaps(load.mesh, map.map, quads.quads, bake);
  const double secondsBake = baked.secondsSetup + baked.secondsBake + baked.secondsDilate;
  progress("bake (" + std::to_string(baked.atlas.width) + "x" + std::to_string(baked.atlas.height) + ")", secondsBake);

  ReviewReportOptions ro;
  ro.title = "quadcage review: " + fs::path(o.input).filename().string();
  ro.subtitle = o.input + " → " + std::to_string(quads.quads.n_faces()) + " quads" + (o.scale.features ? ", features kept" : "");
  ro.viewSize = o.viewSize;
  ro.summary = {{"input", o.input, "", false},
                {"input triangles / vertices",
                 std::to_string(load.mesh.n_faces()) + " / " + std::to_string(load.mesh.n_vertices()), "", false},
                {"target", o.scale.edgeLength > 0 ? "edge length " + fmt(o.scale.edgeLength) : std::to_string(o.scale.faces) + " quads", "", false},
                {"edge length h used by the map", fmt(map.edgeLength, "%.4g"), "", false},
                {"singularities of the field", std::to_string(stage.singularVertices.size()), "", false},
                {"map: flipped / degenerate triangles",
                 std::to_string(mapQuality.flipped) + " / " + std::to_string(mapQuality.degenerate), "",
                 mapQuality.flipped > 0},
                {"extraction defect triangles", std::to_string(quads.report.defectTriangles.size()), "",
                 !quads.report.clean()},
                {"flip texels", std::to_string(baked.flipTexels) + " of " + std::to_string(baked.bakedTexels), "",
                 baked.flipTexels > 0},
                {"seconds: load / field+cut / map / extract / quality / bake",
                 fmt(secondsLoad) + " / " + fmt(secondsField) + " / " + fmt(secondsMap) + " / " + fmt(secondsExtract) +
                     " / " + fmt(secondsQuality) + " / " + fmt(secondsBake),
                 "", false}};
  if (!quads.report.clean())
    ro.warnings.push_back("extraction left defects near " + std::to_string(quads.report.defectTriangles.size()) +
                          " input triangles");
  if (quality.nonQuads > 0) ro.warnings.push_back(std::to_string(quality.nonQuads) + " faces are not quads");
  ReviewReport report = makeReviewReport(load.mesh, quads.quads, quality, &baked, ro);
  progress("render (" + std::to_string(report.images) + " images)", report.secondsRender);
  progress("encode PNG", report.secondsEncode);

  t = Clock::now();
  const std::string html = reportHtml(report.page);
  writeTextFileAtomically(o.output, html);
  progress("write", since(t));
  if (!quads.report.clean())
    std::cerr << "warning: " << o.input << ": extraction left defects near " << quads.report.defectTriangles.size()
              << " triangles\n";
  std::cout << o.output << ": " << quality.topology.faces << " faces (" << quality.nonQuads << " non-quads), "
            << report.images << " images, " << baked.channels.size() << " maps, " << fmt(html.size() / 1e6) << " MB, "
            << fmt(since(start)) << " s\n";
  return kOk;
}
}  // namespace

void addReportCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<ReportCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Remesh, measure and bake, then write one self-contained HTML review page: renders of the input, the cage and "
      "its limit surface from four sides, the baked maps, the quality table and histograms (images embedded as data: "
      "URIs). Takes a triangle mesh; session files are not supported yet.");
  cmd->add_option("mesh", o->input, "Triangle mesh (.obj, .ply, .off, .stl); sessions are not accepted yet")->required();
  cmd->add_option("-o,--output", o->output, "HTML page to write (.html)")->required();
  addCageScaleOptions(*cmd, o->scale, "Sharp feature edges become edge loops");
  cmd->add_option("--maps", o->maps, "Maps to bake: any of distortion,flip,deviation (default all)");
  cmd->add_option("--size", o->size, "Atlas width = height of the baked maps (default 1024)")->check(CLI::Range(8, 8192));
  cmd->add_option("--view-size", o->viewSize, "Pixels of each render (default 400)")->check(CLI::Range(64, 2048));
  cmd->add_option("--threads", o->threads, "Threads for baking (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runReport(*o); }; });
}

}  // namespace quadcage::cli
