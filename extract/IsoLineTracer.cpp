#include "IsoLineTracer.h"

namespace quadcage::extract {

namespace {

TraceResult fail(TraceFailure why, int face) {
  TraceResult r;
  r.failure = why;
  r.failedFace = face;
  return r;
}

// The grid vertex at point b of face f (b in f's closed triangle) and its local edge
// whose direction, in f's chart, is `back`.
TraceResult arrive(const ExtractionMesh& mesh, const GridVertexSet& grid, int f, const FixedPoint& b,
                   const FixedPoint& back) {
  const FixedPoint c[3] = {mesh.corner[3 * f], mesh.corner[3 * f + 1], mesh.corner[3 * f + 2]};
  int target = -1;
  for (int k = 0; k < 3 && target < 0; ++k)
    if (c[k] == b) target = grid.atVertex[mesh.from[3 * f + k]];
  if (target < 0) {
    for (int k = 0; k < 3 && target < 0; ++k) {
      if (orient(c[k], c[(k + 1) % 3], b) != 0) continue;
      const int h = 3 * f + k, owner = mesh.edgeOwner(h);
      const FixedPoint inOwner = h == owner ? b : mesh.across[h].apply(b);
      for (int id : grid.onEdge[owner])
        if (grid.vertices[id].uv == inOwner) target = id;
    }
  }
  if (target < 0)
    for (int id : grid.inFace[f])
      if (grid.vertices[id].uv == b) target = id;
  target = resolveAlias(grid, target);  // a copy across a zero-area triangle
  if (target < 0) return fail(TraceFailure::NoTarget, f);
  TraceResult r;
  r.targetVertex = target;
  r.targetEdge = findLocalEdge(grid.vertices[target], f, back);
  if (r.targetEdge < 0) return fail(TraceFailure::NoTarget, f);
  return r;
}

}  // namespace

TraceResult traceLocalEdge(const ExtractionMesh& mesh, const GridVertexSet& grid, int vertex, int localEdge,
                           int maxSteps) {
  const GridVertex& start = grid.vertices[vertex];
  const LocalEdge& edge = start.edges[localEdge];
  const Sector& sector = start.sectors[edge.sector];
  int f = sector.face;
  // The segment runs from a to b in f's chart. Its surface path goes back and forth
  // through fold-overs: on entering a triangle of the other orientation the path goes on
  // towards the other end, so a and b swap and the state flips (ALGORITHMS.md 5.4).
  FixedPoint a = sector.apex, b = a + edge.direction;
  int state = mesh.orientation[f];
  // The mesh vertex the trace is leaving (never its exit).
  int behind = start.kind == GridVertexKind::Vertex ? start.element : -1;
  // Set while the path runs along an edge from a point inside it (after a zero-area
  // triangle's middle corner): vertices ahead are measured from there, not from a.
  bool fromHere = false;
  FixedPoint here;
  bool returned = false;
  for (int step = 0; step < maxSteps; ++step) {
    // A zero-area triangle is crossed as an infinitely thin one of the trace's own
    // orientation: no turn back, the exit decided by the corners' sides of the path as
    // in any triangle (ZeroAreaGluing.h). Its segment image holds no end point: a trace
    // ending on it ended on the edge it crossed to get there.
    const bool zeroArea = mesh.orientation[f] == 0;
    const int sign = zeroArea ? state : mesh.orientation[f];
    if (sign != state) {
      std::swap(a, b);
      state = sign;
      returned = !returned;
    }
    const FixedPoint c[3] = {mesh.corner[3 * f], mesh.corner[3 * f + 1], mesh.corner[3 * f + 2]};
    if (!zeroArea && sign * orient(c[0], c[1], b) >= 0 && sign * orient(c[1], c[2], b) >= 0 &&
        sign * orient(c[2], c[0], b) >= 0)
    {
      TraceResult r = arrive(mesh, grid, f, b, a - b);
      r.returned = returned && r.failure == TraceFailure::None;
      return r;
    }
    const FixedPoint d = b - a;
    int side[3];
    for (int k = 0; k < 3; ++k) side[k] = sign * orient(a, b, c[k]);
    // Leaving through the inside of edge k: its start right of the path, its end left
    // (mirrored in an inverted triangle).
    int exit = -1;
    for (int k = 0; k < 3; ++k)
      if (side[k] < 0 && side[(k + 1) % 3] > 0) exit = k;
    if (exit >= 0) {
      const int h = 3 * f + exit, o = mesh.opposite[h];
      if (o < 0) return fail(TraceFailure::Boundary, f);
      const Transition& T = mesh.across[h];
      a = T.apply(a);
      b = T.apply(b);
      f = faceOf(o);
      behind = -1;
      fromHere = false;
      continue;
    }
    // Through a mesh vertex ahead on the path (the nearest one).
    int through = -1;
    __int128 nearest = 0;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.from[3 * f + k];
      if (side[k] != 0 || v == behind) continue;
      __int128 ahead = dot(c[k] - (fromHere ? here : a), d);
      if (ahead > 0 && (through < 0 || ahead < nearest)) {
        through = k;
        nearest = ahead;
      }
    }
    if (through < 0) return fail(TraceFailure::Degenerate, f);
    const int w = mesh.from[3 * f + through];
    const auto& fan = mesh.fan[w];
    const auto& fanT = mesh.fanTransition[w];
    const int m = mesh.halfedgeFanIndex[3 * f + through];
    const int count = static_cast<int>(fan.size());
    const Transition toReference = fanT[m].inverse();
    // The way on is the first wedge counter-clockwise after the current one that holds
    // the direction d (same orientation) or the way back -d (the other orientation: the
    // path turns back there). Without folds exactly one wedge other than the current one
    // holds d.
    int next = -1;
    Transition T;
    int alongLongEdge = -1;  // the way on runs along a zero-area triangle's long edge (halfedge)
    auto tryWedge = [&](int j, bool closedEnd) {
      const int hj = fan[j];
      const int sj = mesh.orientation[faceOf(hj)];
      const Transition candidate = fanT[j].after(toReference);
      Sector wedge;
      wedge.sign = sj == 0 ? state : sj;
      wedge.apex = mesh.corner[hj];
      wedge.s0 = mesh.corner[nextOf(hj)] - wedge.apex;
      wedge.s1 = mesh.corner[prevOf(hj)] - wedge.apex;
      wedge.closedEnd = closedEnd;
      const FixedPoint dj = candidate.applyToDirection(sj == 0 || sj == state ? d : FixedPoint{-d.u, -d.v});
      if (sj == 0) {
        // A zero-area triangle's middle corner: a straight wedge. Across it lies the
        // triangle's long edge; along its first side the way runs along that edge.
        if (crossSign(wedge.s0, wedge.s1) != 0 || dot(wedge.s0, wedge.s1) >= 0 || !wedge.contains(dj)) return false;
        if (crossSign(wedge.s0, dj) == 0) {
          if (mesh.opposite[nextOf(hj)] < 0) return false;
          alongLongEdge = nextOf(hj);
        }
      } else if (!wedge.contains(dj)) {
        return false;
      }
      next = j;
      T = candidate;
      return true;
    };
    for (int i = 1; i < count && next < 0; ++i) {
      const int j = mesh.fanOpen[w] ? (i + m < count ? m + i : -1) : (m + i) % count;
      if (j < 0) break;
      tryWedge(j, mesh.fanOpen[w] && j + 1 == count);
    }
    // An open fan: also look clockwise (before the current wedge).
    if (mesh.fanOpen[w])
      for (int j = m - 1; j >= 0 && next < 0; --j) tryWedge(j, false);
    // None at all means it leaves the surface or a wedge is degenerate.
    if (next < 0) {
      return fail(mesh.fanOpen[w] ? TraceFailure::Boundary : TraceFailure::Degenerate, f);
    }
    a = T.apply(a);
    b = T.apply(b);
    f = faceOf(fan[next]);
    behind = w;
    fromHere = false;
    if (alongLongEdge >= 0) {
      // On into the long edge's other triangle, from the corner's point inside that edge.
      const Transition across = mesh.across[alongLongEdge];
      here = across.apply(mesh.corner[fan[next]]);
      fromHere = true;
      a = across.apply(a);
      b = across.apply(b);
      f = faceOf(mesh.opposite[alongLongEdge]);
    }
  }
  return fail(TraceFailure::StepLimit, f);
}

}  // namespace quadcage::extract
