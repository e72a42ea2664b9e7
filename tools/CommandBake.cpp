// quadcage bake MESH -o FOLDER: the remesh pipeline (load -> validate -> field -> cut ->
// MIQ map -> extract), then diagnostic maps baked onto the cage's texture atlas
// (core/bake). Progress and per-stage time on stderr; the folder appears complete or
// not at all.
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CagePipeline.h"
#include "Commands.h"
#include "bake/BakeOutput.h"
#include "bake/ImageFiles.h"
#include "bake/MapBaker.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace quadcage::cli {

namespace {
struct BakeCliOptions {
  std::string input, output, maps = "distortion,flip,deviation";
  CageScale scale;
  int texelDensity = 0, size = 0, gutter = 2, threads = 0;
  bool json = false, quiet = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int runBake(const BakeCliOptions& o) {
  BakeOptions bake;
  bake.maps = parseBakeMaps(o.maps);
  bake.atlas.size = o.size;
  bake.atlas.texelDensity = o.texelDensity;
  bake.atlas.gutter = o.gutter;
  bake.threads = o.threads;
  checkBakeFolder(o.output);
  auto progress = [&](const std::string& stage, double seconds) {
    if (!o.quiet) std::cerr << "  " << stage << " " << seconds << " s\n";
  };
  auto t = Clock::now();
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  imageModulePath();  // OpenImageIO loads (or fails) before the work, not after it
  const double secondsLoad = since(t);
  progress("load (mesh, OpenImageIO)", secondsLoad);

  MiqCage cage = runMiqCage(o.input, load.mesh, o.scale, progress);
  const FieldStage& stage = cage.field;
  const MiqResult& map = cage.map.miq;
  const MapQuality& mapQuality = cage.mapQuality;
  const QuadExtractionStage& quads = cage.quads;
  const double secondsField = cage.secondsField - cage.field.secondsCut, secondsMap = cage.secondsMap, secondsExtract = cage.secondsExtract;

  BakeResult baked = bakeMaps(load.mesh, map.map, quads.quads, bake);
  progress("bake setup (AABB tree, limit tables)", baked.secondsSetup);
  progress("bake (" + std::to_string(baked.atlas.width) + "x" + std::to_string(baked.atlas.height) + ", tile " +
               std::to_string(baked.atlas.tileSize) + ", " + std::to_string(baked.threads) + " threads)",
           baked.secondsBake);
  progress("dilate gutters", baked.secondsDilate);

  t = Clock::now();
  nlohmann::json extra = {{"input", o.input},
                          {"target_faces", o.scale.edgeLength > 0 ? 0 : o.scale.faces},
                          {"edge_length", map.edgeLength},
                          {"map_flipped_triangles", mapQuality.flipped},
                          {"map_degenerate_triangles", mapQuality.degenerate},
                          {"extraction_defect_triangles", quads.report.defectTriangles.size()},
                          {"seconds",
                           {{"load", secondsLoad},
                            {"field", secondsField},
                            {"cut", stage.secondsCut},
                            {"map", secondsMap},
                            {"extract", secondsExtract},
                            {"bake_setup", baked.secondsSetup},
                            {"bake", baked.secondsBake},
                            {"dilate", baked.secondsDilate}}}};
  nlohmann::json manifest = writeBakeFolder(o.output, quads.quads, baked, extra);
  const double secondsWrite = since(t);
  progress("write", secondsWrite);
  manifest["seconds"]["write"] = secondsWrite;
  if (!quads.report.clean())
    std::cerr << "warning: " << o.input << ": extraction left defects near " << quads.report.defectTriangles.size()
              << " triangles (map had " << mapQuality.flipped << " flipped triangles)\n";
  if (o.json) {
    std::cout << manifest.dump(2) << "\n";
  } else {
    std::cout << o.output << ": " << baked.atlas.faces << " faces (" << baked.skippedFaces << " not quads, not baked), "
              << baked.atlas.width << "x" << baked.atlas.height << " atlas, tile " << baked.atlas.tileSize << ", maps";
    for (const auto& m : manifest["maps"]) std::cout << " " << m["name"].get<std::string>();
    std::cout << "; " << baked.flipTexels << " flip texels\n";
  }
  return kOk;
}
}  // namespace

void addBakeCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<BakeCliOptions>();
  CLI::App* cmd = app.add_subcommand("bake", "Remesh, then bake distortion, flip and deviation maps onto the cage's texture atlas");
  cmd->add_option("mesh", o->input, "Triangle mesh")->required();
  cmd->add_option("-o,--output", o->output, "Output folder (cage.obj, *.exr, *.png, maps.json)")->required();
  addCageScaleOptions(*cmd, o->scale, "Sharp feature edges become edge loops");
  cmd->add_option("--maps", o->maps, "Maps to bake: any of distortion,flip,deviation (default all)");
  auto density = cmd->add_option("--texel-density", o->texelDensity, "Texels per quad edge (tile size)")
                     ->check(CLI::Range(1, 4096));
  cmd->add_option("--size", o->size, "Atlas width = height in texels (default 2048)")
      ->check(CLI::Range(8, 8192))
      ->excludes(density);
  cmd->add_option("--gutter", o->gutter, "Texels of gutter around each tile (default 2)")->check(CLI::Range(0, 64));
  cmd->add_option("--threads", o->threads, "Threads for baking (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", o->json, "Print maps.json");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-stage progress on stderr");
  cmd->callback([o, &run] { run = [o] { return runBake(*o); }; });
}

}  // namespace quadcage::cli
