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
// --session-ops R1,R2,...: instead, every session operation (move, merge, split,
// delete-pair, pin, soft line, hard line) as the CLI and viewer run it (a Session with
// the cage stitched), on a fresh copy per run, at each radius (target edge lengths),
// printing the region faces and the per-stage seconds; --line-keep 0: lines may
// change any singularity of their region (FeatureLineOptions::keepSingularities off).
// --loop-sweep K: instead, hard loops (eye-like: a circle of each --radii radius in
// target edges in the tangent plane of K interior vertices spread over the mesh) as
// session edits on fresh copies; per loop the index its interior needs, applied or
// rolled back (and why), the placements of its cones tried, then the counts.
// --line-smoothing K: the session ops' lines with FeatureLineOptions::smoothing K
// (default -1: 0 for a soft line, 2 for a hard one). armadillo @2000, 9 h: the hard
// line's chord directions (K >= 1) leave the relaxed map of the grown region turned
// against its frames (9 of its 12 cones a full turn short, ~450 relaxed flips); with
// K = 0 the same hard line fails on 3 flips at its zigzag corners only.
// --no-line-retry: hard lines without FeatureLineOptions::retryOtherDirections.
// --cancel-pairs D: the sessions' pair cancellation distance (SessionSettings::cancelPairs;
// default defaultPairCancellationDistance, 0 off).
// --loop-placements circle,spread,merged,inset: the placements the loops try
// (FeatureLineOptions::loopPlacements; default: defaultLoopPlacements(), no merged).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "comb/FeatureLoop.h"
#include "edit/SingularityEdit.h"
#include "edit/SurfacePaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/SessionFeatureLine.h"

namespace {

using namespace quadcage;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// --no-absorb / --fold-reach U / --fold-margin U: LocalRemeshOptions::absorbFolds and
// its reach and margin (grid units) for the session operations.
bool gAbsorb = true;
int gLineSmoothing = -1;  // --line-smoothing
bool gLineRetry = true;   // --no-line-retry: FeatureLineOptions::retryOtherDirections off
double gCancelPairs = SessionSettings{}.cancelPairs;  // --cancel-pairs
FoldAbsorptionOptions gFolds;
std::vector<LoopPlacement> gLoopPlacements = defaultLoopPlacements();
void foldOptions(LocalRemeshOptions& o) {
  o.absorbFolds = gAbsorb;
  o.folds = gFolds;
}

int usage() {
  std::fprintf(stderr, "usage: bench_edit MESH [--faces N] [--radii R1,R2,...] [--distance D] [--repeat K] [--ops move,merge] [--sweep K] [--session-ops R1,R2,...] [--loop-sweep K] [--loop-placements circle,spread,merged,inset] [--line-smoothing K] [--no-line-retry] [--cancel-pairs D]\n");
  return 2;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream list(s);
  std::string item;
  while (std::getline(list, item, ',')) out.push_back(item);
  return out;
}

void printRun(const char* name, double radius, const LocalRemeshResult& m, double total) {
  const LocalRemeshTimings& s = m.seconds;
  std::printf("%-12s r=%4.1fh %7d %4s %5d | %6.3f %6.3f %6.3f %6.3f %7.3f %6.3f | %7.3f | %s\n", name, radius,
              m.regionFaces, m.success ? "yes" : "no", m.grown, s.region, s.field, s.cut, s.param, s.extraction,
              s.validation, total, m.message.c_str());
  std::printf("             %d faces added around old folds\n", m.absorbedFaces);
  std::printf("             localRemesh %.3f s, the rest (operation set-up, session record) %.3f s\n", m.seconds.total,
              total - m.seconds.total);
  if (m.success && m.cagePatch.global)
    std::printf("             (the stitch fell back to the global extraction: %s; %.3f s)\n",
                m.cagePatch.fallbackReason.c_str(), m.cagePatch.secondsGlobal);
  if (m.success && !m.cagePatch.global)
    std::printf("             (stitched: patch %d triangles, %d rounds; s: patch %.4f, extraction %.4f, balls+seam %.4f)\n",
                m.cagePatch.patchTriangles, m.cagePatch.rounds, m.cagePatch.secondsPatch,
                m.cagePatch.secondsExtraction, m.cagePatch.secondsBalls);
  for (size_t k = 0; k < m.failures.size(); ++k) std::printf("             attempt %zu failed: %s\n", k + 1, m.failures[k].c_str());
}

// Why a hard line rolled back: per path edge the angle between it and its faces'
// combed directions (mod 90, folded to [0, 45]), the iso-line coordinate switches
// along the path (which axis of the combed frame each edge follows, compared through
// the frames' period jumps where faces share an edge), and the flipped faces' edge
// distance to the path and to the new field's singularities.
void printLineFailure(const Session& s, const FeatureLinePath& path, const FeatureLineResult& r, double h) {
  const TriMesh& mesh = s.mesh;
  const SurfaceGeometry& g = s.geometry;
  const CrossField& combed = r.remesh.field.solve.field;  // (the combed one was moved into the state: the same mod 90)
  if (combed.theta.empty()) return;
  const size_t n = path.vertices.size();
  int over30 = 0, over40 = 0, over45 = 0;
  double worst = 0;
  for (size_t i = 0; i < path.edges.size(); ++i) {
    auto hh = mesh.find_halfedge(mesh.vertex_handle(path.vertices[i]), mesh.vertex_handle(path.vertices[(i + 1) % n]));
    const Vec3 E = mesh.point(mesh.to_vertex_handle(hh)) - mesh.point(mesh.from_vertex_handle(hh));
    for (auto x : {hh, mesh.opposite_halfedge_handle(hh)}) {
      if (mesh.is_boundary(x)) continue;
      const int f = mesh.face_handle(x).idx();
      double d = std::fmod(std::fabs(angleInFace(g.frames[f], E) - combed.theta[f]), M_PI_2);
      d = std::min(d, M_PI_2 - d) * 180 / M_PI;
      worst = std::max(worst, d);
      over30 += d > 30, over40 += d > 40, over45 += d > 44.9;
      if (std::getenv("QC_LINE_DIAG")) {
        const bool flipped = std::binary_search(r.remesh.validation.flippedFaces.begin(), r.remesh.validation.flippedFaces.end(), f);
        double signedOffset = angleInFace(g.frames[f], E) - combed.theta[f];
        signedOffset -= M_PI_2 * std::round(signedOffset / M_PI_2);
        std::printf("               edge %2zu face %6d offset %+6.1f deg len %.3fh%s\n", i, f, signedOffset * 180 / M_PI, E.norm() / h, flipped ? " FLIPPED" : "");
      }
    }
  }
  const std::vector<double> toPath = edgeDistances(mesh, path.vertices, 20 * h);
  const std::vector<int>& sing = r.remesh.field.singularVertices;
  const std::vector<double> toSing = sing.empty() ? std::vector<double>(mesh.n_vertices(), 1e300) : edgeDistances(mesh, sing, 20 * h);
  std::printf("             path %zu edges; edge vs combed direction: worst %.1f deg, >30: %d, >40: %d, >=45: %d; field singularities %zu (before %zu)\n",
              path.edges.size(), worst, over30, over40, over45, sing.size(), s.state.singularVertices.size());
  std::printf("             flipped (to path, to singularity):");
  int shown = 0;
  for (int f : r.remesh.validation.flippedFaces) {
    double l = 1e300, c = 1e300;
    for (auto v : OpenMesh::make_smart(mesh.face_handle(f), mesh).vertices())
      l = std::min(l, toPath[v.idx()]), c = std::min(c, toSing[v.idx()]);
    if (shown++ < 10) std::printf(" f%d (%.2f, %.2f)", f, l / h, c / h);
  }
  std::printf("\n");
}

// The session operations at each radius (see the header comment).
int runSessionOps(const TriMesh& input, int targetFaces, double distance, const std::vector<double>& radii,
                  bool keepSingularities) {
  SessionSettings settings;
  settings.targetFaces = targetFaces;
  settings.cancelPairs = gCancelPairs;
  auto t = Clock::now();
  const Session base = createSession(input, settings);
  const TriMesh& mesh = base.mesh;
  const SurfaceGeometry& g = base.geometry;
  const double h = 1.0 / base.state.map.scale;
  std::printf("session: %zu faces, %zu quads (%d non-quads), %zu singularities, target edge %.4g, %.2f s\n",
              size_t(mesh.n_faces()), size_t(base.quads.n_faces()), base.state.nonQuadFaces,
              base.state.singularVertices.size(), h, since(t));
  auto index4 = [&](int v) { return vertexIndex4(mesh, g, base.state.field, v); };
  std::vector<char> flippedVertex(mesh.n_vertices(), 0);
  for (auto f : mesh.faces())
    if (g.frames[f.idx()].area > 0 && uvSignedArea(mesh, base.state.map, f) <= 0)
      for (auto v : f.vertices()) flippedVertex[v.idx()] = 1;
  auto cleanAround = [&](int v, double radius) {
    const std::vector<double> d = edgeDistances(mesh, v, radius);
    for (size_t w = 0; w < d.size(); ++w)
      if (d[w] <= radius && flippedVertex[w]) return false;
    return true;
  };
  std::printf("%-12s %7s %7s %4s %5s | %6s %6s %6s %6s %7s %6s | %7s |\n", "op", "radius", "faces", "ok", "grown",
              "region", "field", "cut", "param", "extract", "valid", "total");
  for (double radius : radii) {
    // The global map's folds within this reach of an operation would fail any local one.
    const double reach = (distance + radius + 1) * h;
    // Pairs closer than `distance` target edges, among singularities in clean areas.
    auto closestPair = [&](bool opposite) {
      std::pair<int, int> best{-1, -1};
      double bestDistance = std::numeric_limits<double>::infinity();
      for (int v : base.state.singularVertices) {
        if (g.boundaryVertex[v] || (!opposite && index4(v) != -1)) continue;
        const std::vector<double> d = edgeDistances(mesh, v, distance * h);
        for (int w : base.state.singularVertices) {
          if (w == v || g.boundaryVertex[w] || !(d[w] < bestDistance)) continue;
          if (opposite ? index4(v) + index4(w) != 0 : index4(w) != -1) continue;
          if (!cleanAround(v, reach)) continue;
          bestDistance = d[w], best = {v, w};
        }
      }
      return best;
    };
    // A valence-5 singularity in a clean area and a regular vertex `distance` from it.
    int moveFrom = -1, moveTo = -1;
    for (int v : base.state.singularVertices) {
      if (g.boundaryVertex[v] || index4(v) != -1 || !cleanAround(v, reach)) continue;
      const std::vector<double> d = edgeDistances(mesh, v, (distance + 0.5) * h);
      for (size_t w = 0; w < d.size() && moveTo < 0; ++w)
        if (d[w] >= (distance - 0.5) * h && d[w] <= (distance + 0.5) * h && !g.boundaryVertex[w] && index4(int(w)) == 0)
          moveFrom = v, moveTo = int(w);
      if (moveTo >= 0) break;
    }
    // A line of 6 target edges along the field through a clean regular vertex.
    int lineCentre = -1;
    {
      std::vector<double> clearance(mesh.n_vertices(), reach);
      for (int v : base.state.singularVertices) {
        const std::vector<double> d = edgeDistances(mesh, v, 4 * h);
        for (size_t w = 0; w < d.size(); ++w) clearance[w] = std::min(clearance[w], d[w]);
      }
      for (size_t v = 0; v < mesh.n_vertices() && lineCentre < 0; v += 97)
        if (!g.boundaryVertex[v] && clearance[v] >= 4 * h && cleanAround(int(v), reach)) lineCentre = int(v);
    }
    FeatureLinePath line;
    if (lineCentre >= 0) {
      auto c = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(lineCentre)), mesh);
      const int f0 = c.faces().begin()->idx();
      const Vec3 n = g.frames[f0].n;
      const Vec3 dir = directionInFace(g.frames[f0], base.state.field.theta[f0]);
      std::vector<Vec3> points;
      for (int j = 0; j <= 48; ++j) points.push_back(mesh.point(c) + (-3 * h + 6 * h * j / 48) * dir + 0.02 * h * n);
      SurfaceProjector projector(mesh);
      line = snapFeatureLine(mesh, projectFeatureLine(mesh, projector, points, 5 * h), {});
    }
    auto edit = [&](const char* name, SingularityEditOptions o, Session* keep = nullptr) {
      Session s = base;
      o.corridorRadius = radius * h;
      foldOptions(o.remesh);
      auto start = Clock::now();
      SingularityEditResult r = editSingularities(s, o);
      printRun(name, radius, r.remesh, since(start));
      if (keep && r.remesh.success) *keep = std::move(s);
      return r;
    };
    if (moveFrom >= 0) {
      SingularityEditOptions o;
      o.kind = SingularityEditKind::Move;
      o.vertices = {moveFrom, moveTo};
      edit("move", o);
    }
    const auto fives = closestPair(false);
    if (fives.first >= 0) {
      SingularityEditOptions o;
      o.kind = SingularityEditKind::Merge;
      o.vertices = {fives.first, fives.second};
      Session merged;
      SingularityEditResult m = edit("merge", o, &merged);
      if (m.remesh.success) {
        SingularityEditOptions sp;
        sp.kind = SingularityEditKind::Split;
        sp.vertices = {m.mergeAt};
        sp.corridorRadius = radius * h;
        foldOptions(sp.remesh);
        auto start = Clock::now();
        SingularityEditResult r = editSingularities(merged, sp);
        printRun("split", radius, r.remesh, since(start));
      }
    }
    const auto pair = closestPair(true);
    if (pair.first >= 0) {
      SingularityEditOptions o;
      o.kind = SingularityEditKind::DeletePair;
      o.vertices = {pair.first, pair.second};
      edit("delete-pair", o);
    }
    {
      SingularityEditOptions o;
      o.kind = SingularityEditKind::Pin;
      edit("pin", o);
    }
    if (!line.edges.empty())
      for (bool hard : {false, true}) {
        Session s = base;
        FeatureLineOptions o;
        o.hard = hard;
        o.radius = radius * h;
        o.keepSingularities = keepSingularities;
        o.smoothing = gLineSmoothing;
        o.retryOtherDirections = gLineRetry;
        foldOptions(o.remesh);
        auto start = Clock::now();
        FeatureLineResult r = applyFeatureLine(s, line, o);
        printRun(hard ? "hard line" : "soft line", radius, r.remesh, since(start));
        if (hard) std::printf("             directions: %s (%d tried)\n", r.directionsKind.c_str(), r.directionTries);
        if (hard && (std::getenv("QC_LINE_DIAG") || !r.remesh.success) && r.remesh.regionFaces > 0) printLineFailure(s, line, r, h);
      }
  }
  return 0;
}

// Why a loop rolled back, in numbers: the path's sharpest turn between consecutive
// edges and its grid corners (q != 2), then per inner face the last attempt's map left
// flipped: its edge distance (target edges) to the loop and to the nearest cone placed,
// for a face on the loop the sharpest turn of the path at its loop vertices, and
// whether the session's map had it flipped already.
void printLoopFailure(const Session& s, const FeatureLinePath& path, const FeatureLineResult& r, double h) {
  const TriMesh& mesh = s.mesh;
  const size_t n = path.vertices.size();
  double sharpest = 0;
  std::vector<double> turn(mesh.n_vertices(), -1);  // degrees, on loop vertices
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = mesh.point(mesh.vertex_handle(path.vertices[(i + n - 1) % n]));
    const Vec3 b = mesh.point(mesh.vertex_handle(path.vertices[i]));
    const Vec3 c = mesh.point(mesh.vertex_handle(path.vertices[(i + 1) % n]));
    const double cosine = dot((b - a).normalized(), (c - b).normalized());
    turn[path.vertices[i]] = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / M_PI;
    sharpest = std::max(sharpest, turn[path.vertices[i]]);
  }
  const LoopInterior d = loopInterior(mesh, path);
  int corners = 0;
  if (d.valid) {
    std::vector<double> theta = s.state.field.theta;
    for (const FaceDirection& x : r.directions) theta[x.face] = x.theta;
    for (int q : loopCornerQuarters(mesh, s.geometry, path, d, theta)) corners += q != 2;
  }
  const std::vector<double> toLoop = edgeDistances(mesh, path.vertices, 20 * h);
  const std::vector<double> toCone =
      r.loopSingularities.empty() ? std::vector<double>(mesh.n_vertices(), -h) : edgeDistances(mesh, r.loopSingularities, 20 * h);
  std::vector<int> others;  // the session's singularities outside the loop's interior
  for (int v : s.state.singularVertices)
    if (!d.valid || !std::binary_search(d.vertices.begin(), d.vertices.end(), v)) others.push_back(v);
  const std::vector<double> toOld = others.empty() ? std::vector<double>(mesh.n_vertices(), 1e300) : edgeDistances(mesh, others, 20 * h);
  for (size_t k = 0; k < r.remesh.failures.size(); ++k) std::printf("             attempt %zu: %s\n", k + 1, r.remesh.failures[k].c_str());
  std::printf("             path %zu edges, sharpest turn %.0f deg, %d grid corners; flipped (to loop, to cone):", n,
              sharpest, corners);
  int shown = 0;
  for (int f : r.remesh.validation.flippedFaces) {
    auto fh = mesh.face_handle(static_cast<unsigned>(f));
    double l = 1e300, c = 1e300, t = -1;
    for (auto v : OpenMesh::make_smart(fh, mesh).vertices())
      l = std::min(l, toLoop[v.idx()]), c = std::min(c, toCone[v.idx()]), t = std::max(t, turn[v.idx()]);
    if (shown++ < 8) {
      std::printf(" f%d (%.1f, %.1f", f, l / h, c / h);
      if (t >= 0) std::printf(", at a turn of %.0f deg", t);
      if (uvSignedArea(mesh, s.state.map, fh) <= 0) std::printf(", flipped before");
      double o = 1e300;
      for (auto v : OpenMesh::make_smart(fh, mesh).vertices()) o = std::min(o, toOld[v.idx()]);
      std::printf(", %.1f to another singularity", o / h);
      std::printf(")");
    }
  }
  std::printf("\n");
}

// Hard loops around K spread vertices (see the header comment).
int runLoopSweep(const TriMesh& input, int targetFaces, int count, const std::vector<double>& radii) {
  SessionSettings settings;
  settings.targetFaces = targetFaces;
  settings.cancelPairs = gCancelPairs;
  auto t = Clock::now();
  const Session base = createSession(input, settings);
  const TriMesh& mesh = base.mesh;
  const SurfaceGeometry& g = base.geometry;
  const double h = 1.0 / base.state.map.scale;
  std::printf("session: %zu faces, %zu quads, %zu singularities, target edge %.4g, %.2f s\n", size_t(mesh.n_faces()),
              size_t(base.quads.n_faces()), base.state.singularVertices.size(), h, since(t));
  const SurfaceProjector projector(mesh);
  int loops = 0, applied = 0, rolledBack = 0, refused = 0, notLoops = 0, plusOne = 0, plusOneApplied = 0;
  std::map<std::string, int> appliedWith;  // placement kind -> loops applied with it
  const int stride = std::max(1, int(mesh.n_vertices()) / std::max(1, count));
  for (int k = 0, v = stride / 2; k < count && v < int(mesh.n_vertices()); ++k, v += stride) {
    if (g.boundaryVertex[v]) continue;
    auto c = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh);
    Vec3 n(0, 0, 0);
    for (auto f : c.faces()) n += g.frames[f.idx()].n * g.frames[f.idx()].area;
    n.normalize();
    const Vec3 axis = std::fabs(n[1]) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    const Vec3 tu = cross(n, axis).normalized(), tv = cross(n, tu);
    for (double radius : radii) {
      std::vector<Vec3> points;
      for (int j = 0; j <= 96; ++j) {
        const double a = 2 * M_PI * j / 96;
        points.push_back(mesh.point(c) + radius * h * (std::cos(a) * tu + std::sin(a) * tv) + 0.01 * h * n);
      }
      FeatureLinePath path;
      try {
        FeatureLineSnapOptions snap;
        snap.closeDistance = h;
        path = snapFeatureLine(mesh, projectFeatureLine(mesh, projector, points, 4 * h), snap);
      } catch (const std::exception&) {
      }
      if (!path.closed) {
        ++notLoops;
        continue;
      }
      Session s = base;
      FeatureLineOptions o;
      o.hard = true;
      o.loopPlacements = gLoopPlacements;
      o.retryOtherDirections = gLineRetry;
      const auto start = Clock::now();
      FeatureLineResult r;
      try {
        r = applyFeatureLine(s, path, o);
      } catch (const std::exception& e) {
        r.loopMessage = e.what();
      }
      ++loops;
      const bool solved = r.remesh.regionFaces > 0;
      if (r.remesh.success) ++applied;
      else if (solved) ++rolledBack;
      else ++refused;
      if (r.loopIndex4 == 4) plusOne += 1, plusOneApplied += r.remesh.success;
      if (r.remesh.success) ++appliedWith[r.loopPlacement];
      std::printf("loop v=%6d r=%3.1fh index %+d/4 %-11s placements %d (%-6s) region %6d grown %d %6.3f s | %s%s%s\n", v,
                  radius, r.loopIndex4, r.remesh.success ? "applied" : solved ? "rolled back" : "refused",
                  r.loopPlacements, r.loopPlacement.c_str(), r.remesh.regionFaces, r.remesh.grown, since(start), r.remesh.message.c_str(),
                  r.loopMessage.empty() ? "" : " / ", r.loopMessage.c_str());
      if (solved && !r.remesh.success) printLoopFailure(s, path, r, h);
    }
  }
  std::printf("loops: %d (%d strokes did not close), applied %d, rolled back %d, refused %d; index +1: %d, applied %d\n",
              loops, notLoops, applied, rolledBack, refused, plusOne, plusOneApplied);
  std::printf("applied with placement:");
  for (const auto& [kind, n] : appliedWith) std::printf(" %s %d", kind.empty() ? "(no cones)" : kind.c_str(), n);
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string path = argv[1];
  int targetFaces = 5000, repeat = 1, sweep = 0;
  double distance = 3;
  std::vector<double> radii = {2.5, 5};
  std::vector<std::string> ops = {"move", "merge"};
  std::vector<double> sessionRadii;
  bool lineKeep = true;
  int loopSweep = 0;
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--no-line-retry") {  // the one flag without a value
      gLineRetry = false;
      continue;
    }
    const char* value = k + 1 < argc ? argv[k + 1] : nullptr;
    if (!value) return usage();
    ++k;
    if (arg == "--faces") targetFaces = std::atoi(value);
    else if (arg == "--repeat") repeat = std::max(1, std::atoi(value));
    else if (arg == "--distance") distance = std::atof(value);
    else if (arg == "--sweep") sweep = std::atoi(value);
    else if (arg == "--ops") ops = split(value);
    else if (arg == "--line-keep") lineKeep = std::atoi(value) != 0;
    else if (arg == "--loop-sweep") loopSweep = std::atoi(value);
    else if (arg == "--fold-reach") gFolds.reachGridUnits = std::atof(value);
    else if (arg == "--fold-margin") gFolds.marginGridUnits = std::atof(value);
    else if (arg == "--absorb") gAbsorb = std::atoi(value) != 0;
    else if (arg == "--line-smoothing") gLineSmoothing = std::atoi(value);
    else if (arg == "--cancel-pairs") gCancelPairs = std::atof(value);
    else if (arg == "--loop-placements") {
      std::string why;
      if (!parseLoopPlacements(value, gLoopPlacements, why)) {
        std::fprintf(stderr, "bench_edit: %s\n", why.c_str());
        return 2;
      }
    }
    else if (arg == "--session-ops")
      for (const std::string& r : split(value)) sessionRadii.push_back(std::atof(r.c_str()));
    else if (arg == "--radii") {
      radii.clear();
      for (const std::string& r : split(value)) radii.push_back(std::atof(r.c_str()));
    } else return usage();
  }
  try {
    TriMeshLoad load = loadTriMesh(path);
    const TriMesh& mesh = load.mesh;
    if (!sessionRadii.empty()) return runSessionOps(mesh, targetFaces, distance, sessionRadii, lineKeep);
    if (loopSweep > 0) return runLoopSweep(mesh, targetFaces, loopSweep, radii);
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
