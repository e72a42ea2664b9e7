// Per-stage timing of comb strokes (thesis 3.5) on a session:
//   bench_comb MESH [--faces N] [--radii 4,8,12,16] [--length L] [--repeat K]
// The global pipeline runs once (createSession: field with feature alignment, MIQ map
// for N quads, extraction). Then per radius (in target edge lengths h): one straight
// stroke of L h (default 6) across the surface at 30 degrees to the field at a vertex
// chosen away from singularities, projected with the AABB tree, and one comb brush on a
// copy of the global state (every run starts from it). Printed: samples, constrained
// faces, region faces, success / grow rounds, wall seconds of projection / region /
// field / cut / param / extraction (global re-extraction) / validation / total, and the
// process CPU time of the operation. With --lines, per radius also a soft and a hard
// feature line (comb/FeatureLine.h) along the field through the same vertex, L h long
// (project: projection and snapping to the edge path; cons: constrained faces).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "comb/CombTool.h"
#include "comb/FeatureLine.h"
#include "mesh/MeshIO.h"
#include "session/Session.h"

namespace {
using namespace quadcage;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int usage() {
  std::fprintf(stderr, "usage: bench_comb MESH [--faces N] [--radii A,B,...] [--length L] [--repeat K] [--lines 1]\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  int targetFaces = 10000, repeat = 1;
  bool lines = false;
  double length = 6;
  std::vector<double> radii = {4, 8, 12, 16};
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    const char* value = k + 1 < argc ? argv[k + 1] : nullptr;
    if (!value) return usage();
    ++k;
    if (arg == "--faces") targetFaces = std::atoi(value);
    else if (arg == "--repeat") repeat = std::max(1, std::atoi(value));
    else if (arg == "--length") length = std::atof(value);
    else if (arg == "--lines") lines = std::atoi(value) != 0;
    else if (arg == "--radii") {
      radii.clear();
      std::stringstream ss(value);
      std::string item;
      while (std::getline(ss, item, ',')) radii.push_back(std::atof(item.c_str()));
    } else return usage();
  }
  auto t = Clock::now();
  SessionSettings settings;
  settings.targetFaces = targetFaces;
  Session s = createSession(loadTriMesh(argv[1]).mesh, settings);
  std::printf("%s: %zu faces, global session %.2f s (%zu singularities, %zu quads, %d non-quads)\n", argv[1],
              s.mesh.n_faces(), since(t), s.state.singularVertices.size(), s.quads.n_faces(), s.state.nonQuadFaces);
  const double h = 1.0 / s.state.map.scale;
  // A vertex far from every singularity (the stroke should turn the field, not fight a cone).
  std::vector<char> singular(s.mesh.n_vertices(), 0);
  for (int v : s.state.singularVertices) singular[v] = 1;
  int vertex = static_cast<int>(s.mesh.n_vertices() / 2);
  for (int step = 0; step < 1000; ++step) {
    bool clear = true;
    const int f0 = OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh).faces().begin()->idx();
    for (int f : growFaces(s.mesh, {f0}, 8))
      for (auto v : s.mesh.fv_range(s.mesh.face_handle(f))) clear = clear && !singular[v.idx()];
    if (clear) break;
    vertex = (vertex + 7919) % static_cast<int>(s.mesh.n_vertices());
  }
  auto vh = OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : vh.faces()) n += s.geometry.frames[f.idx()].n;
  n.normalize();
  const int face = vh.faces().begin()->idx();
  Vec3 a = directionInFace(s.geometry.frames[face], s.state.field.theta[face]);
  a = (a - dot(a, n) * n).normalized();
  const Vec3 dir = std::cos(0.5) * a + std::sin(0.5) * cross(n, a);
  std::vector<Vec3> points;
  const int m = static_cast<int>(std::ceil(4 * length));
  for (int j = 0; j <= m; ++j) points.push_back(s.mesh.point(vh) + dir * (length * h * j / m) + n * (0.05 * h));
  std::printf("stroke at vertex %d: %zu points, %.1f h long (h = %g)\n", vertex, points.size(), length, h);
  t = Clock::now();
  SurfaceProjector projector(s.mesh);
  const double secondsTree = since(t);
  std::printf("AABB tree %.3f s\n", secondsTree);
  std::printf("%6s %7s %5s %5s %5s | %7s %7s %7s %7s %7s %7s %7s %7s | %7s\n", "r/h", "faces", "smp", "cons", "grown",
              "project", "region", "field", "cut", "param", "extract", "valid", "total", "cpu");
  MiqOptions miq = sessionMiqOptions(s);
  for (double r : radii) {
    for (int rep = 0; rep < repeat; ++rep) {
      LocalState state = s.state;
      const std::clock_t cpuStart = std::clock();
      auto t0 = Clock::now();
      std::vector<SurfaceSample> samples = projectStroke(s.mesh, projector, points);
      const double secondsProject = since(t0);
      BrushOptions o;
      o.radius = r * h;
      o.remesh.param.miq = miq;
      BrushResult b = applyBrush(s.mesh, s.geometry, state, samples, o);
      const double total = since(t0);
      const double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
      const auto& sec = b.remesh.seconds;
      std::printf("%6.1f %7d %5zu %5zu %5s | %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f | %7.3f  %s\n", r,
                  b.remesh.regionFaces, samples.size(), b.directions.size(),
                  b.remesh.success ? std::to_string(b.remesh.grown).c_str() : "fail", secondsProject, sec.region,
                  sec.field, sec.cut, sec.param, sec.extraction, sec.validation, total, cpu, b.remesh.message.c_str());
    }
    if (!lines) continue;
    std::vector<Vec3> linePoints;  // along the field through the vertex, centred on it
    for (int j = 0; j <= m; ++j) linePoints.push_back(s.mesh.point(vh) + a * (length * h * (j - 0.5 * m) / m) + n * (0.05 * h));
    for (int hard = 0; hard < 2; ++hard) {
      for (int rep = 0; rep < repeat; ++rep) {
        LocalState state = s.state;
        const std::clock_t cpuStart = std::clock();
        auto t0 = Clock::now();
        FeatureLineSnapOptions snap;
        snap.closeDistance = h;
        FeatureLinePath path = snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, linePoints, 4 * h), snap);
        const double secondsSnap = since(t0);
        FeatureLineOptions o;
        o.hard = hard;
        o.radius = r * h;
        o.remesh.param.miq = miq;
        FeatureLineResult b = applyFeatureLine(s.mesh, s.geometry, state, path, o);
        const double total = since(t0);
        const double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
        const auto& sec = b.remesh.seconds;
        std::printf("%6.1f %7d %5zu %5zu %5s | %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f | %7.3f  %s line (%zu edges): %s\n", r,
                    b.remesh.regionFaces, path.edges.size(), b.directions.size(),
                    b.remesh.success ? std::to_string(b.remesh.grown).c_str() : "fail", secondsSnap, sec.region, sec.field,
                    sec.cut, sec.param, sec.extraction, sec.validation, total, cpu, hard ? "hard" : "soft", path.edges.size(),
                    b.remesh.message.c_str());
      }
    }
  }
  return 0;
}
