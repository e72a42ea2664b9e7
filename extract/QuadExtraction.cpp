#include "QuadExtraction.h"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "CollinearTriangles.h"
#include "DegenerateEdges.h"
#include "ExtractionMesh.h"
#include "FaceWalk.h"
#include "GridVertices.h"
#include "IsoLineTracer.h"
#include "PolygonRepair.h"
#include "VertexSplitting.h"
#include "ZeroLengthEdges.h"
#include "ZeroAreaGluing.h"

namespace quadcage::extract {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using Link = GraphLink;

void countFailure(ExtractionStats& stats, TraceFailure why) {
  ++stats.failedTraces;
  switch (why) {
    case TraceFailure::Boundary: ++stats.failedAtBoundary; break;
    case TraceFailure::Fold: ++stats.failedAtFold; break;
    case TraceFailure::Degenerate: ++stats.failedAtDegeneracy; break;
    case TraceFailure::NoTarget: ++stats.failedNoTarget; break;
    case TraceFailure::StepLimit: ++stats.failedStepLimit; break;
    case TraceFailure::None: break;
  }
}

// Mesh (the output builder) that refuses faces which would break manifoldness.
struct OutputTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using OutputMesh = OpenMesh::PolyMesh_ArrayKernelT<OutputTraits>;

bool onInputBoundary(const ExtractionMesh& mesh, const GridVertex& gv) {
  if (gv.kind == GridVertexKind::Edge) return mesh.opposite[gv.element] < 0;
  if (gv.kind == GridVertexKind::Vertex) return mesh.fanOpen[gv.element] != 0;
  return false;
}

}  // namespace

QuadExtractionResult extractQuads(const ExtractionInput& original, const ExtractionOptions& options) {
  QuadExtractionResult result;
  ExtractionStats& stats = result.stats;
  auto t0 = Clock::now();
  DegenerateEdgeCollapse collapse;
  if (options.collapseDegenerateEdges) collapse = collapseDegenerateEdges(original);
  bool collapsed = collapse.collapsedEdges > 0;
  ExtractionInput sanitized;  // when collinear triangles were removed
  const ExtractionInput* current = collapsed ? &collapse.input : &original;
  stats.collapsedEdges = collapse.collapsedEdges;
  // Per triangle of the input being extracted: the caller's triangle.
  std::vector<int> callerTriangle;
  if (collapsed) callerTriangle = collapse.originalTriangle;
  std::vector<int> changedByCollinearRemoval;  // caller's triangles
  ExtractionMesh mesh = buildExtractionMesh(*current, options, stats, result.warnings);
  // Collinear triangles (CollinearTriangles.h); a few rounds, since a flip can leave the
  // next collinear triangle of a run for the next round.
  for (int round = 0; options.removeCollinearTriangles && round < 4 && stats.degenerateTriangles > 0; ++round) {
    CollinearTriangleRemoval removal = removeCollinearTriangles(*current, mesh);
    if (removal.flippedEdges == 0 && removal.droppedTriangles == 0) break;
    stats.collinearFlips += removal.flippedEdges;
    stats.collinearDropped += removal.droppedTriangles;
    auto caller = [&](int t) { return collapsed ? callerTriangle[t] : t; };
    for (int t : removal.changedTriangles) changedByCollinearRemoval.push_back(caller(t));
    std::vector<int> composed;
    for (int t : removal.originalTriangle) composed.push_back(caller(t));
    callerTriangle = std::move(composed);
    collapsed = true;
    sanitized = std::move(removal.input);
    current = &sanitized;
    // The counters the sanitization adds up are those of the new triangulation.
    stats.flippedTriangles = stats.degenerateTriangles = stats.nonSeamlessEdges = 0;
    stats.singularVertices = stats.inconsistentHolonomies = 0;
    result.warnings.clear();
    mesh = buildExtractionMesh(*current, options, stats, result.warnings);
  }
  const ExtractionInput& input = *current;
  stats.secondsPrepare = since(t0);

  auto t1 = Clock::now();
  std::vector<int> defects;
  GridVertexSet grid = findGridVertices(mesh, input, options, stats, defects);
  {
    const ZeroAreaGluingStats glued = glueAcrossZeroAreaTriangles(mesh, grid);
    stats.gluedGridPoints = glued.gluedPairs;
    stats.ungluedGridPoints = glued.skippedPairs;
  }
  stats.secondsGridVertices = since(t1);

  // Trace every local edge; a connection counts only if it is symmetric.
  auto t2 = Clock::now();
  const int n = static_cast<int>(grid.vertices.size());
  std::vector<std::vector<Link>> link(n);
  for (int q = 0; q < n; ++q) {
    link[q].resize(grid.vertices[q].edges.size());
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
      TraceResult r = traceLocalEdge(mesh, grid, q, i, options.maxTraceSteps);
      if (r.failure != TraceFailure::None) {
        countFailure(stats, r.failure);
        if (r.failedFace >= 0) defects.push_back(r.failedFace);
        continue;
      }
      link[q][i] = {r.targetVertex, r.targetEdge, r.returned};
    }
  }
  auto ownerFace = [&](int q) { return grid.vertices[q].sectors.empty() ? -1 : grid.vertices[q].sectors[0].face; };
  // Connections of zero length (a trace turned back at a fold and ended at another copy
  // of its start point) are contracted: their ends are one quad vertex (ZeroLengthEdges.h).
  std::vector<int> contractedAt;  // owner triangles of the merged and one-sidedly repaired vertices
  std::vector<char> open(n), onBoundary(n);
  std::vector<int> mergedInto(n, -1);
  for (int q = 0; q < n; ++q) {
    open[q] = grid.vertices[q].open;
    onBoundary[q] = onInputBoundary(mesh, grid.vertices[q]) ? 1 : 0;
  }
  if (options.contractZeroLengthEdges) {
    IsoLineGraph graph{std::move(link), std::move(open)};
    keepZeroLengthEdgesBesideNonQuads(graph, options.maxFaceSize);
    ZeroLengthContraction contraction = contractZeroLengthEdges(graph, onBoundary);
    mergedInto = std::move(contraction.mergedInto);
    stats.contractedZeroLengthEdges = contraction.contractedEdges;
    stats.removedZeroLengthLoops = contraction.removedLoops;
    stats.refusedZeroLengthEdges = contraction.refusedEdges;
    const OneSidedRepair oneSided = repairOneSidedConnections(graph);
    link = std::move(graph.link);
    open = std::move(graph.open);
    stats.selfReturningTraces = oneSided.selfReturns;
    stats.pairedOneSidedTraces = oneSided.pairedEdges;
    stats.asymmetricTraces += static_cast<int>(oneSided.lostClaims.size());
    for (int q : oneSided.lostClaims) defects.push_back(ownerFace(q));
    for (int q : oneSided.changedVertices) contractedAt.push_back(ownerFace(q));
    for (int q = 0; q < n; ++q)
      if (mergedInto[q] >= 0) {
        contractedAt.push_back(ownerFace(q));
        contractedAt.push_back(ownerFace(mergedInto[q]));
      }
  }
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
      Link l = link[q][i];
      if (l.vertex < 0) continue;
      const Link back = link[l.vertex][l.edge];
      if (back.vertex != q || back.edge != i) {
        ++stats.asymmetricTraces;
        defects.push_back(ownerFace(q));
        link[q][i] = {};
      } else if (q < l.vertex || (q == l.vertex && i < l.edge)) {
        ++stats.tracedEdges;
      }
    }
  // An asymmetric pair loses both ends.
  for (int q = 0; q < n; ++q)
    for (auto& l : link[q])
      if (l.vertex >= 0 && link[l.vertex][l.edge].vertex < 0) l = {};
  stats.secondsTrace = since(t2);
  // Faces: arriving at a vertex through its local edge k, leave through k - 1, which keeps
  // the face on the left; a boundary vertex's edges do not wrap around its gap. Removed
  // local edges are skipped.
  auto t3 = Clock::now();
  std::vector<std::vector<char>> dead(n);
  for (int q = 0; q < n; ++q) dead[q].assign(link[q].size(), 0);
  auto previousAlive = [&](int v, int k) {
    const int degree = static_cast<int>(link[v].size());
    for (int step = 0; step < degree; ++step) {
      if (k == 0) {
        if (open[v]) return -1;
        k = degree;
      }
      --k;
      if (!dead[v][k]) return k;
    }
    return -1;
  };
  // A fold-over can leave two grid points with the same uv joined by several go-and-return
  // iso-segments: the faces between them are 2-gons of zero parametric area. Drop one edge
  // of every 2-gon; a point left with two edges then lies inside an iso-line and is
  // dissolved into it. Without folds no 2-gons exist and nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> touched;
    for (int q = 0; q < n; ++q)
      for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
        const Link l = link[q][i];
        if (dead[q][i] || l.vertex < 0 || l.vertex == q) continue;
        const int k = previousAlive(l.vertex, l.edge);
        if (k < 0 || link[l.vertex][k].vertex != q || previousAlive(q, link[l.vertex][k].edge) != i) continue;
        dead[q][i] = dead[l.vertex][l.edge] = 1;
        link[q][i] = link[l.vertex][l.edge] = {};
        touched.push_back(q);
        touched.push_back(l.vertex);
        ++stats.removedDigons;
        changed = true;
      }
    for (int v : touched) {
      if (open[v]) continue;
      std::vector<int> alive;
      bool unconnected = false;
      for (int i = 0; i < static_cast<int>(link[v].size()); ++i)
        if (!dead[v][i]) {
          alive.push_back(i);
          unconnected = unconnected || link[v][i].vertex < 0;
        }
      if (alive.size() != 2 || unconnected) continue;
      const Link a = link[v][alive[0]], c = link[v][alive[1]];
      if (a.vertex == v || c.vertex == v || a.vertex == c.vertex) continue;
      link[a.vertex][a.edge] = c;
      link[c.vertex][c.edge] = a;
      dead[v][alive[0]] = dead[v][alive[1]] = 1;
      link[v][alive[0]] = link[v][alive[1]] = {};
      ++stats.dissolvedVertices;
      changed = true;
    }
  }

  std::vector<std::vector<char>> used(n);
  for (int q = 0; q < n; ++q) used[q].assign(link[q].size(), 0);
  std::vector<std::vector<int>> cycles;
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
      if (used[q][i] || link[q][i].vertex < 0) continue;
      std::vector<int> cycle;
      const bool closed =
          walkFace(link, used, q, i, options.maxFaceSize, previousAlive, [&](int v, int) { cycle.push_back(v); });
      if (!closed) {
        // A walk along the outside of a boundary is no face and no defect.
        bool boundaryWalk = true;
        for (int v : cycle) boundaryWalk = boundaryWalk && open[v];
        if (!boundaryWalk) {
          ++stats.abortedFaces;
          for (int v : cycle) defects.push_back(ownerFace(v));
        }
        continue;
      }
      cycles.push_back(std::move(cycle));
    }

  if (options.quadrangulateDefects) {
    // Cycles a fold left as spurs or non-quads become quads (their triangles are listed
    // as repaired: the quads there follow the extraction, not the map's singularities).
    std::vector<int> touched;
    for (const auto& cycle : cycles)
      if (cycle.size() != 4 || std::set<int>(cycle.begin(), cycle.end()).size() != 4)
        for (int v : cycle) touched.push_back(ownerFace(v));
    if (!touched.empty()) {
      std::vector<std::array<double, 3>> positions(n);
      for (int q = 0; q < n; ++q) positions[q] = grid.vertices[q].position;
      const PolygonRepairStats repair = quadrangulateCycles(cycles, positions);
      stats.removedSpurs += repair.removedSpurs;
      stats.mergedOddPolygons += repair.mergedOddPairs;
      stats.splitDiagonals += repair.splitDiagonals;
      for (int v : repair.touchedVertices) touched.push_back(ownerFace(v));
      std::sort(touched.begin(), touched.end());
      touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
      for (int f : touched)
        if (f >= 0) result.repairedTriangles.push_back(f);
    }
  }

  for (int f : contractedAt)
    if (f >= 0) result.repairedTriangles.push_back(f);
  std::sort(result.repairedTriangles.begin(), result.repairedTriangles.end());
  result.repairedTriangles.erase(std::unique(result.repairedTriangles.begin(), result.repairedTriangles.end()),
                                 result.repairedTriangles.end());

  OutputMesh out;
  std::vector<OutputMesh::VertexHandle> handle(n);
  for (auto& cycle : cycles) {
    std::set<int> distinct(cycle.begin(), cycle.end());
    if (cycle.size() < 3 || distinct.size() != cycle.size()) {
      ++stats.rejectedFaces;
      for (int v : cycle) defects.push_back(ownerFace(v));
      continue;
    }
    std::vector<OutputMesh::VertexHandle> corners;
    for (int v : cycle) {
      if (!handle[v].is_valid()) {
        const auto& p = grid.vertices[v].position;
        handle[v] = out.add_vertex(OutputMesh::Point(p[0], p[1], p[2]));
      }
      corners.push_back(handle[v]);
    }
    // OpenMesh's add_face refuses (and reports on its error stream) any face that would
    // make an edge or vertex non-manifold; check first to keep the log clean.
    bool addable = true;
    for (size_t k = 0; k < corners.size() && addable; ++k) {
      auto a = corners[k], b = corners[(k + 1) % corners.size()];
      auto he = out.find_halfedge(a, b);
      if (he.is_valid() && !out.is_boundary(he)) addable = false;
      if (!out.is_boundary(a) && out.valence(a) > 0) addable = false;
    }
    if (!addable || !out.add_face(corners).is_valid()) {
      ++stats.rejectedFaces;
      for (int v : cycle) defects.push_back(ownerFace(v));
      continue;
    }
    ++stats.faces;
    if (cycle.size() != 4) {  // built, but a defect: the user is shown where
      ++stats.nonQuads;
      for (int v : cycle) defects.push_back(ownerFace(v));
    }
  }

  // Output arrays; grid points in no face are dropped.
  std::vector<int> outputIndex(n, -1);
  for (int q = 0; q < n; ++q) {
    if (!handle[q].is_valid()) {
      if (grid.vertices[q].alias < 0 && mergedInto[q] < 0) ++stats.isolatedGridVertices;
      continue;
    }
    if (out.valence(handle[q]) == 0) continue;
    outputIndex[q] = static_cast<int>(result.positions.size());
    const GridVertex& gv = grid.vertices[q];
    result.positions.push_back(gv.position);
    result.vertexKind.push_back(gv.kind);
    result.vertexElement.push_back(gv.element);
    result.vertexDirections.push_back(static_cast<int>(gv.edges.size()));
    result.vertexOnInputBoundary.push_back(onInputBoundary(mesh, gv) ? 1 : 0);
    result.vertexGridUv.push_back({gv.uv.u / mesh.unit, gv.uv.v / mesh.unit});
  }
  std::vector<int> gridOf(out.n_vertices(), -1);
  for (int q = 0; q < n; ++q)
    if (handle[q].is_valid()) gridOf[handle[q].idx()] = q;
  for (auto f : out.faces()) {
    std::vector<int> face;
    for (auto v : out.fv_range(f)) face.push_back(outputIndex[gridOf[v.idx()]]);
    result.faces.push_back(std::move(face));
  }
  for (int from : splitNonManifoldVertices(result.faces, static_cast<int>(result.positions.size()))) {
    ++stats.splitVertices;
    result.positions.push_back(result.positions[from]);
    result.vertexKind.push_back(result.vertexKind[from]);
    result.vertexElement.push_back(result.vertexElement[from]);
    result.vertexDirections.push_back(result.vertexDirections[from]);
    result.vertexOnInputBoundary.push_back(result.vertexOnInputBoundary[from]);
    result.vertexGridUv.push_back(result.vertexGridUv[from]);
  }
  // Boundary loops of the output that follow no input boundary are holes.
  std::vector<char> seen(out.n_halfedges(), 0);
  for (auto h : out.halfedges()) {
    if (!out.is_boundary(h) || seen[h.idx()]) continue;
    bool followsInput = false;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      const int q = gridOf[out.to_vertex_handle(g).idx()];
      if (q >= 0 && onInputBoundary(mesh, grid.vertices[q])) followsInput = true;
      g = out.next_halfedge_handle(g);
    } while (g != h);
    if (!followsInput) ++stats.unwantedHoles;
  }
  stats.secondsFaces = since(t3);

  if (collapsed) {
    // Back to the caller's triangle numbers; the collapsed, flipped and dropped triangles
    // count as repaired. (An edge grid point keeps its corner number: a flipped triangle's
    // corners are not the caller's.)
    auto toOriginal = [&](std::vector<int>& triangles) {
      for (int& t : triangles)
        if (t >= 0) t = callerTriangle[t];
    };
    toOriginal(defects);
    toOriginal(result.repairedTriangles);
    result.repairedTriangles.insert(result.repairedTriangles.end(), collapse.removedTriangles.begin(),
                                    collapse.removedTriangles.end());
    result.repairedTriangles.insert(result.repairedTriangles.end(), changedByCollinearRemoval.begin(),
                                    changedByCollinearRemoval.end());
    std::sort(result.repairedTriangles.begin(), result.repairedTriangles.end());
    result.repairedTriangles.erase(std::unique(result.repairedTriangles.begin(), result.repairedTriangles.end()),
                                   result.repairedTriangles.end());
    for (size_t k = 0; k < result.vertexElement.size(); ++k) {
      int& e = result.vertexElement[k];
      if (result.vertexKind[k] == GridVertexKind::Face) e = callerTriangle[e];
      else if (result.vertexKind[k] == GridVertexKind::Edge) e = 3 * callerTriangle[e / 3] + e % 3;
    }
    stats.triangles = static_cast<int>(original.triangles.size());
  }
  std::sort(defects.begin(), defects.end());
  defects.erase(std::unique(defects.begin(), defects.end()), defects.end());
  if (!defects.empty() && defects.front() < 0) defects.erase(defects.begin());
  result.defectTriangles = std::move(defects);
  return result;
}

}  // namespace quadcage::extract
