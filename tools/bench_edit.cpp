// Per-stage timing of the singularity operations (issue 9) against the corridor size:
// bench_edit MESH [--faces N] [--radii 2.5,5] [--distance D] [--repeat K] [--ops move,merge,split,delete]
// The global pipeline runs once (field with the default constraints, MIQ map for N
// quads, extraction). Then per corridor radius (in target edge lengths): a move of a
// valence-5 singularity by D target edges (to the regular vertex at that distance
// farthest from the other singularities), and a merge of the closest pair of valence-5
// singularities; each on a fresh copy of the state. Printed per run: the corridor
// faces, success / grow rounds, wall seconds of region / field / cut / param /
// extraction / validation / total, and the message. --sweep K: also move each of the
// first K interior singularities (any index) by D target edges with the first radius,
// and a split of a merged pair, and print how many succeeded (reliability).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "edit/SingularityEdit.h"
#include "edit/SurfacePaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"

namespace {

using namespace quadcage;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int usage() {
  std::fprintf(stderr, "usage: bench_edit MESH [--faces N] [--radii R1,R2,...] [--distance D] [--repeat K] [--ops move,merge] [--sweep K]\n");
  return 2;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream list(s);
  std::string item;
  while (std::getline(list, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string path = argv[1];
  int targetFaces = 5000, repeat = 1, sweep = 0;
  double distance = 3;
  std::vector<double> radii = {2.5, 5};
  std::vector<std::string> ops = {"move", "merge"};
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    const char* value = k + 1 < argc ? argv[k + 1] : nullptr;
    if (!value) return usage();
    ++k;
    if (arg == "--faces") targetFaces = std::atoi(value);
    else if (arg == "--repeat") repeat = std::max(1, std::atoi(value));
    else if (arg == "--distance") distance = std::atof(value);
    else if (arg == "--sweep") sweep = std::atoi(value);
    else if (arg == "--ops") ops = split(value);
    else if (arg == "--radii") {
      radii.clear();
      for (const std::string& r : split(value)) radii.push_back(std::atof(r.c_str()));
    } else return usage();
  }
  try {
    TriMeshLoad load = loadTriMesh(path);
    const TriMesh& mesh = load.mesh;
    auto t = Clock::now();
    FieldStage stage = runFieldStage(mesh, {});
    const double fieldSeconds = since(t);
    MiqOptions miq;
    miq.targetFaces = targetFaces;
    t = Clock::now();
    MapStage map = runMapStage(mesh, stage, miq, false);
    const double mapSeconds = since(t);
    LocalState state = makeLocalState(stage, map);
    t = Clock::now();
    QuadExtractionStage quads = runQuadExtraction(mesh, state.map);
    const double extractSeconds = since(t);
    state.nonQuadFaces = quads.report.stats.nonQuads;
    state.extractionClean = quads.report.clean();
    const SurfaceGeometry& g = stage.geometry;
    const double h = 1.0 / state.map.scale;
    std::printf("%s: %zu faces, %zu singularities, target edge %.4g; global: field stage %.3f s, map %.3f s (%d flipped), "
                "extraction %.3f s (%s, %d non-quads, %zu quads)\n",
                path.c_str(), size_t(mesh.n_faces()), state.singularVertices.size(), h, fieldSeconds, mapSeconds,
                map.miq.flipped, extractSeconds, state.extractionClean ? "clean" : "not clean", state.nonQuadFaces,
                size_t(quads.quads.n_faces()));
    auto index4 = [&](int v) { return vertexIndex4(mesh, g, state.field, v); };
    const double reach = (distance + 2 * *std::max_element(radii.begin(), radii.end()) + 2) * h;
    // Clearance of every vertex from the singularities (up to `reach`), and faces the
    // global map left flipped (a local operation cannot unfold those).
    std::vector<double> clearance(mesh.n_vertices(), reach);
    for (int v : state.singularVertices) {
      const std::vector<double> d = edgeDistances(mesh, v, reach);
      for (size_t w = 0; w < d.size(); ++w) clearance[w] = std::min(clearance[w], d[w]);
    }
    std::vector<char> flippedVertex(mesh.n_vertices(), 0);
    for (auto f : mesh.faces())
      if (g.frames[f.idx()].area > 0 && uvSignedArea(mesh, state.map, f) <= 0)
        for (auto v : f.vertices()) flippedVertex[v.idx()] = 1;
    auto cleanAround = [&](int v, double radius) {
      const std::vector<double> d = edgeDistances(mesh, v, radius);
      for (size_t w = 0; w < d.size(); ++w)
        if (d[w] <= radius && flippedVertex[w]) return false;
      return true;
    };
    std::vector<int> fives;
    for (int v : state.singularVertices)
      if (!g.boundaryVertex[v] && index4(v) == -1) fives.push_back(v);

    auto run = [&](const char* name, SingularityEditOptions o) {
      for (int r = 0; r < repeat; ++r) {
        LocalState work = state;
        o.remesh.param.miq = miq;
        o.remesh.extract = true;
        auto start = Clock::now();
        SingularityEditResult result = editSingularities(mesh, g, work, o);
        const double total = since(start);
        const LocalRemeshTimings& s = result.remesh.seconds;
        const LocalRemeshResult& m = result.remesh;
        std::printf("%-6s r=%4.1fh %7d %4s %5d | %6.3f %6.3f %6.3f %6.3f %7.3f %6.3f | %7.3f | %d singular -> %zu  %s\n", name,
                    o.corridorRadius / h, m.regionFaces, m.success ? "yes" : "no", m.grown, s.region, s.field, s.cut,
                    s.param, s.extraction, s.validation, total, int(state.singularVertices.size()),
                    work.singularVertices.size(), m.message.c_str());
        if (!m.attempts.empty()) {
          const LocalRemeshTimings& a = m.attempts.back();
          std::printf("         last attempt: field %.3f (solver %.3f, %d integers, %d index rows), cut %.3f, param %.3f "
                      "(comb %.3f asm %.3f solve %.3f repair %.3f), extraction %.3f, validation %.3f\n",
                      a.field, m.field.solve.solver.seconds, m.field.solve.integerVariables, m.field.solve.indexConstraints,
                      a.cut, a.param, m.param.secondsCombing, m.param.secondsAssembly, m.param.secondsSolve,
                      m.param.secondsRepair, a.extraction, a.validation);
        }
        for (size_t k = 0; k < m.failures.size(); ++k)
          std::printf("         attempt %zu failed: %s\n", k + 1, m.failures[k].c_str());
      }
    };
    if (sweep > 0) {
      int tried = 0, ok = 0, skipped = 0;
      double worst = 0;
      for (int a : state.singularVertices) {
        if (tried >= sweep) break;
        if (g.boundaryVertex[a]) continue;
        if (!cleanAround(a, (distance + 1.5 * radii.front() + 2) * h)) {
          ++skipped;  // the global map is folded there: no local operation can pass validation
          continue;
        }
        int b = -1;
        double best = -1;
        const std::vector<double> d = edgeDistances(mesh, a, (distance + 0.5) * h);
        for (size_t w = 0; w < d.size(); ++w)
          if (d[w] >= (distance - 0.5) * h && d[w] <= (distance + 0.5) * h && !g.boundaryVertex[w] && index4(int(w)) == 0 &&
              clearance[w] > best)
            best = clearance[w], b = int(w);
        if (b < 0) continue;
        ++tried;
        LocalState work = state;
        SingularityEditOptions o;
        o.kind = SingularityEditKind::Move;
        o.vertices = {a, b};
        o.corridorRadius = radii.front() * h;
        o.remesh.param.miq = miq;
        SingularityEditResult r = editSingularities(mesh, g, work, o);
        ok += r.remesh.success;
        worst = std::max(worst, r.remesh.seconds.total);
        std::printf("sweep move %d (index %d/4) -> %d: %s, %d faces, grown %d, %.3f s%s%s\n", a, index4(a), b,
                    r.remesh.success ? "ok" : "ROLLED BACK", r.remesh.regionFaces, r.remesh.grown, r.remesh.seconds.total,
                    r.remesh.success ? "" : ": ", r.remesh.success ? "" : r.remesh.message.c_str());
      }
      std::printf("sweep: %d of %d moves succeeded, slowest %.3f s (%d singularities skipped: flips of the global map "
                  "within reach)\n", ok, tried, worst, skipped);
    }
    std::printf("%-6s %7s %7s %4s %5s | %6s %6s %6s %6s %7s %6s | %7s |\n", "op", "radius", "faces", "ok", "grown", "region",
                "field", "cut", "param", "extract", "valid", "total");
    for (double radius : radii) {
      const double need = (distance + 1.5 * radius + 2) * h;  // the corridor and a grow round or two
      if (std::find(ops.begin(), ops.end(), "move") != ops.end()) {
        // The valence-5 singularity with the most room, and the regular vertex at
        // `distance` from it farthest from every other singularity.
        int a = -1, b = -1;
        double best = -1;
        for (int v : fives) {
          if (!cleanAround(v, need)) continue;
          const std::vector<double> d = edgeDistances(mesh, v, (distance + 0.5) * h);
          for (size_t w = 0; w < d.size(); ++w) {
            if (!(d[w] >= (distance - 0.5) * h && d[w] <= (distance + 0.5) * h) || g.boundaryVertex[w] || index4(int(w)) != 0)
              continue;
            if (clearance[w] > best) best = clearance[w], a = v, b = int(w);
          }
          if (best >= radius * h) break;
        }
        if (a < 0) {
          std::printf("move: no valence-5 singularity with a clean neighbourhood\n");
        } else {
          SingularityEditOptions o;
          o.kind = SingularityEditKind::Move;
          o.vertices = {a, b};
          o.corridorRadius = radius * h;
          run("move", o);
        }
      }
      if (std::find(ops.begin(), ops.end(), "merge") != ops.end()) {
        int x = -1, y = -1;
        double best = std::numeric_limits<double>::infinity();
        for (int v : fives) {
          const std::vector<double> d = edgeDistances(mesh, v, distance * h);
          for (int w : fives)
            if (w != v && d[w] < best && cleanAround(v, need)) best = d[w], x = v, y = w;
        }
        if (x < 0) {
          std::printf("merge: no two valence-5 singularities within %.1f target edges\n", distance);
        } else {
          SingularityEditOptions o;
          o.kind = SingularityEditKind::Merge;
          o.vertices = {x, y};
          o.corridorRadius = radius * h;
          run("merge", o);
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_edit: %s\n", e.what());
    return 1;
  }
  return 0;
}
