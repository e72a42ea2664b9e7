// Per-stage timing of baking (what `quadcage bake` runs after the remesh pipeline):
//   bench_bake MESH [--faces N] [--size S] [--repeat K] [--threads T] [--no-write]
// Runs the pipeline once (not timed here), then per repetition: bakeMaps (setup, bake,
// dilate; wall and process CPU seconds, since on a shared machine the wall clock says
// little; microseconds per baked texel) and writeBakeFolder (EXR + PNG encoding).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "bake/BakeOutput.h"
#include "bake/ImageFiles.h"
#include "bake/MapBaker.h"
#include "mesh/MeshIO.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace {

using namespace quadcage;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_bake MESH [--faces N] [--size S] [--repeat K] [--threads T] [--no-write]\n");
    return 2;
  }
  int faces = 10000, size = 2048, repeat = 3, threads = 0;
  bool write = true;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
    if (a == "--faces") faces = next();
    else if (a == "--size") size = next();
    else if (a == "--repeat") repeat = next();
    else if (a == "--threads") threads = next();
    else if (a == "--no-write") write = false;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  TriMeshLoad load = loadTriMesh(argv[1]);
  imageModulePath();
  FieldStageOptions fo;
  fo.constraints.alignToFeatures = true;
  auto t = Clock::now();
  FieldStage stage = runFieldStage(load.mesh, fo);
  MiqOptions miq;
  miq.targetFaces = faces;
  MapStage map = runMapStage(load.mesh, stage, miq, false);
  QuadExtractionStage quads = runQuadExtraction(load.mesh, map.miq.map);
  std::printf("%s: %zu triangles, pipeline %.2f s, cage %zu faces\n", argv[1], load.mesh.n_faces(), since(t),
              quads.quads.n_faces());
  BakeOptions bo;
  bo.atlas.size = size;
  bo.threads = threads;
  const std::string folder = (std::filesystem::temp_directory_path() / "bench_bake_out").string();
  for (int r = 0; r < repeat; ++r) {
    double cpu = cpuSeconds();
    t = Clock::now();
    BakeResult baked = bakeMaps(load.mesh, map.miq.map, quads.quads, bo);
    const double wall = since(t);
    cpu = cpuSeconds() - cpu;
    std::printf("bake %dx%d tile %d, %d threads: setup %.3f s, bake %.3f s, dilate %.3f s; wall %.3f s, cpu %.3f s, "
                "%.3f us cpu per baked texel (%ld)\n",
                baked.atlas.width, baked.atlas.height, baked.atlas.tileSize, baked.threads, baked.secondsSetup,
                baked.secondsBake, baked.secondsDilate, wall, cpu, 1e6 * cpu / static_cast<double>(baked.bakedTexels),
                baked.bakedTexels);
    if (write) {
      double wcpu = cpuSeconds();
      t = Clock::now();
      writeBakeFolder(folder, quads.quads, baked);
      std::printf("  write (cage.obj, 3 EXR, 5 PNG): wall %.3f s, cpu %.3f s\n", since(t), cpuSeconds() - wcpu);
    }
  }
  std::filesystem::remove_all(folder);
  return 0;
}
