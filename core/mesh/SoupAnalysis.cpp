#include "mesh/SoupAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "mesh/UnionFind.h"

namespace quadcage {

namespace {

using Point3 = std::array<double, 3>;

Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Point3& a) { return std::sqrt(dot(a, a)); }

// Newell normal of a polygon: robust for non-planar and non-convex polygons.
Point3 newellNormal(const std::vector<int64_t>& polygon, const std::vector<Point3>& positions) {
  Point3 n{0, 0, 0};
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Point3& a = positions[polygon[i]];
    const Point3& b = positions[polygon[(i + 1) % polygon.size()]];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

double cross2(const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

bool pointInTriangle2(const std::array<double, 2>& p, const std::array<double, 2>& a,
                      const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

struct EdgeUse {
  int64_t lo, hi;      // vertex indices, lo < hi
  int64_t triangle;
  bool forward;        // triangle traverses lo -> hi
  bool operator<(const EdgeUse& o) const {
    return std::tie(lo, hi, triangle) < std::tie(o.lo, o.hi, o.triangle);
  }
};

void addProblem(ValidationReport& report, ProblemKind kind, Severity severity, int64_t count, int64_t first,
                const char* element) {
  if (count <= 0) return;
  report.problems.push_back(MeshProblem{kind, severity, count, first, element});
}

}  // namespace

std::vector<std::array<int64_t, 3>> triangulatePolygon(const std::vector<int64_t>& polygon,
                                                       const std::vector<Point3>& positions) {
  std::vector<std::array<int64_t, 3>> out;
  const size_t n = polygon.size();
  if (n < 3) return out;
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return out;
  }
  if (n == 4) {
    double d02 = norm(sub(positions[polygon[0]], positions[polygon[2]]));
    double d13 = norm(sub(positions[polygon[1]], positions[polygon[3]]));
    if (d02 <= d13) {
      out.push_back({polygon[0], polygon[1], polygon[2]});
      out.push_back({polygon[0], polygon[2], polygon[3]});
    } else {
      out.push_back({polygon[1], polygon[2], polygon[3]});
      out.push_back({polygon[1], polygon[3], polygon[0]});
    }
    return out;
  }
  // Ear clipping in the plane of the Newell normal.
  Point3 normal = newellNormal(polygon, positions);
  double len = norm(normal);
  std::vector<std::array<double, 2>> uv(n);
  if (len > 0) {
    normal = {normal[0] / len, normal[1] / len, normal[2] / len};
    Point3 helper = std::fabs(normal[0]) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
    Point3 ex = cross(helper, normal);
    double exl = norm(ex);
    ex = {ex[0] / exl, ex[1] / exl, ex[2] / exl};
    Point3 ey = cross(normal, ex);
    for (size_t i = 0; i < n; ++i) {
      const Point3& p = positions[polygon[i]];
      uv[i] = {dot(p, ex), dot(p, ey)};
    }
    std::vector<size_t> remaining(n);
    std::iota(remaining.begin(), remaining.end(), 0);
    size_t guard = 0;
    while (remaining.size() > 3 && guard++ < n * n) {
      bool clipped = false;
      const size_t m = remaining.size();
      for (size_t k = 0; k < m; ++k) {
        size_t ia = remaining[(k + m - 1) % m], ib = remaining[k], ic = remaining[(k + 1) % m];
        if (cross2(uv[ia], uv[ib], uv[ic]) <= 0) continue;  // reflex or flat corner
        bool empty = true;
        for (size_t j : remaining) {
          if (j == ia || j == ib || j == ic) continue;
          if (pointInTriangle2(uv[j], uv[ia], uv[ib], uv[ic])) {
            empty = false;
            break;
          }
        }
        if (!empty) continue;
        out.push_back({polygon[ia], polygon[ib], polygon[ic]});
        remaining.erase(remaining.begin() + static_cast<long>(k));
        clipped = true;
        break;
      }
      if (!clipped) break;
    }
    if (remaining.size() == 3) {
      out.push_back({polygon[remaining[0]], polygon[remaining[1]], polygon[remaining[2]]});
      return out;
    }
  }
  // Degenerate or self-intersecting polygon: a fan keeps every edge of the polygon.
  out.clear();
  for (size_t i = 1; i + 1 < n; ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
  return out;
}

SoupAnalysis analyzeSoup(const PolygonSoup& soup, const ValidationOptions& options) {
  SoupAnalysis result;
  ValidationReport& report = result.report;
  report.file = soup.sourcePath;
  const int64_t nv = static_cast<int64_t>(soup.positions.size());
  const int64_t nf = static_cast<int64_t>(soup.faces.size());
  report.fileVertices = nv;
  report.fileFaces = nf;
  result.faceFlipped.assign(static_cast<size_t>(nf), 0);

  // Coordinates.
  int64_t nonFinite = 0, firstNonFinite = -1;
  Point3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
  Point3 hi{-lo[0], -lo[1], -lo[2]};
  for (int64_t i = 0; i < nv; ++i) {
    const Point3& p = soup.positions[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      if (nonFinite++ == 0) firstNonFinite = i;
    }
  }
  addProblem(report, ProblemKind::NonFiniteCoordinate, Severity::Error, nonFinite, firstNonFinite, "vertex");

  // Face index checks, then triangulation of the faces that are usable.
  int64_t outOfRange = 0, firstOutOfRange = -1, degenerate = 0, firstDegenerate = -1;
  int64_t polygons = 0, firstPolygon = -1;
  std::vector<int64_t> sorted;
  for (int64_t f = 0; f < nf; ++f) {
    const auto& face = soup.faces[f];
    bool inRange = true;
    for (int64_t v : face) inRange = inRange && v >= 0 && v < nv;
    if (!inRange) {
      if (outOfRange++ == 0) firstOutOfRange = f;
      continue;
    }
    sorted.assign(face.begin(), face.end());
    std::sort(sorted.begin(), sorted.end());
    if (face.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      if (degenerate++ == 0) firstDegenerate = f;
      continue;
    }
    if (face.size() > 3) {
      if (polygons++ == 0) firstPolygon = f;
    }
    for (const auto& tri : triangulatePolygon(face, soup.positions)) result.triangles.push_back({tri, f});
  }
  addProblem(report, ProblemKind::IndexOutOfRange, Severity::Error, outOfRange, firstOutOfRange, "face");
  addProblem(report, ProblemKind::DegenerateFace, Severity::Error, degenerate, firstDegenerate, "face");
  addProblem(report, ProblemKind::Polygon, Severity::Repaired, polygons, firstPolygon, "face");

  const auto& tris = result.triangles;
  const int64_t nt = static_cast<int64_t>(tris.size());

  // Referenced vertices, bounding box, compact remap.
  result.vertexRemap.assign(static_cast<size_t>(nv), -1);
  for (const auto& t : tris)
    for (int64_t v : t.v) result.vertexRemap[v] = 0;
  int64_t unreferenced = 0, firstUnreferenced = -1;
  for (int64_t v = 0; v < nv; ++v) {
    if (result.vertexRemap[v] < 0) {
      if (unreferenced++ == 0) firstUnreferenced = v;
      continue;
    }
    result.vertexRemap[v] = result.usedVertices++;
    const Point3& p = soup.positions[v];
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) continue;
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  addProblem(report, ProblemKind::UnreferencedVertex, Severity::Repaired, unreferenced, firstUnreferenced,
             "vertex");
  report.bboxDiagonal = result.usedVertices > 0 ? norm(sub(hi, lo)) : 0.0;
  if (!std::isfinite(report.bboxDiagonal)) report.bboxDiagonal = 0.0;

  // Zero-area triangles (reported; the pipeline decides what to do with them).
  const double areaEps = options.zeroAreaRelative * report.bboxDiagonal * report.bboxDiagonal;
  int64_t zeroArea = 0, firstZeroArea = -1;
  double volume6 = 0;
  for (const auto& t : tris) {
    const Point3 &a = soup.positions[t.v[0]], &b = soup.positions[t.v[1]], &c = soup.positions[t.v[2]];
    double area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
    if (!(area > areaEps)) {
      if (zeroArea++ == 0) firstZeroArea = t.sourceFace;
    }
    volume6 += dot(a, cross(b, c));
  }
  addProblem(report, ProblemKind::ZeroAreaFace, Severity::Warning, zeroArea, firstZeroArea, "face");

  // Duplicate triangles (same vertex set, either orientation).
  {
    std::vector<std::pair<std::array<int64_t, 3>, int64_t>> keys(static_cast<size_t>(nt));
    for (int64_t i = 0; i < nt; ++i) {
      auto k = tris[i].v;
      std::sort(k.begin(), k.end());
      keys[i] = {k, i};
    }
    std::sort(keys.begin(), keys.end());
    int64_t duplicates = 0, firstDuplicate = std::numeric_limits<int64_t>::max();
    for (size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        ++duplicates;
        firstDuplicate = std::min(firstDuplicate, tris[keys[i].second].sourceFace);
      }
    }
    addProblem(report, ProblemKind::DuplicateFace, Severity::Error, duplicates, firstDuplicate, "face");
  }

  // Edges: every use by a triangle, sorted so that the uses of one edge are adjacent.
  std::vector<EdgeUse> uses;
  uses.reserve(static_cast<size_t>(3 * nt));
  for (int64_t i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k) {
      int64_t a = tris[i].v[k], b = tris[i].v[(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), i, a < b});
    }
  }
  std::sort(uses.begin(), uses.end());

  UnionFind faceSets(static_cast<size_t>(nt));
  UnionFind cornerSets(static_cast<size_t>(3 * nt));
  UnionFind boundarySets(static_cast<size_t>(nv));
  auto cornerOf = [&](int64_t t, int64_t v) -> size_t {
    for (int k = 0; k < 3; ++k)
      if (tris[t].v[k] == v) return static_cast<size_t>(3 * t + k);
    return 0;
  };
  int64_t nonManifoldEdges = 0, firstNonManifoldEdge = std::numeric_limits<int64_t>::max();
  int64_t edges = 0;
  std::vector<char> boundaryVertex(static_cast<size_t>(nv), 0);
  // Dual adjacency (manifold edges only) with "same direction" flags for orientation.
  std::vector<std::vector<std::pair<int64_t, bool>>> dual(static_cast<size_t>(nt));
  bool sameDirectionSeen = false;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    const size_t count = j - i;
    ++edges;
    if (count == 1) {
      boundarySets.unite(static_cast<size_t>(uses[i].lo), static_cast<size_t>(uses[i].hi));
      boundaryVertex[uses[i].lo] = boundaryVertex[uses[i].hi] = 1;
    } else if (count == 2) {
      const EdgeUse &x = uses[i], &y = uses[i + 1];
      faceSets.unite(static_cast<size_t>(x.triangle), static_cast<size_t>(y.triangle));
      cornerSets.unite(cornerOf(x.triangle, x.lo), cornerOf(y.triangle, x.lo));
      cornerSets.unite(cornerOf(x.triangle, x.hi), cornerOf(y.triangle, x.hi));
      bool same = x.forward == y.forward;
      sameDirectionSeen = sameDirectionSeen || same;
      dual[x.triangle].push_back({y.triangle, same});
      dual[y.triangle].push_back({x.triangle, same});
    } else {
      ++nonManifoldEdges;
      for (size_t k = i; k < j; ++k) {
        faceSets.unite(static_cast<size_t>(uses[i].triangle), static_cast<size_t>(uses[k].triangle));
        firstNonManifoldEdge = std::min(firstNonManifoldEdge, tris[uses[k].triangle].sourceFace);
      }
    }
    i = j;
  }
  addProblem(report, ProblemKind::NonManifoldEdge, Severity::Error, nonManifoldEdges, firstNonManifoldEdge,
             "face");

  // Non-manifold vertices: the corners around a vertex must form one fan.
  {
    std::vector<int64_t> firstRoot(static_cast<size_t>(nv), -1);
    std::vector<char> counted(static_cast<size_t>(nv), 0);
    int64_t nonManifoldVertices = 0, firstNonManifoldVertex = -1;
    for (int64_t t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) {
        int64_t v = tris[t].v[k];
        int64_t root = static_cast<int64_t>(cornerSets.find(static_cast<size_t>(3 * t + k)));
        if (firstRoot[v] < 0) {
          firstRoot[v] = root;
        } else if (firstRoot[v] != root && !counted[v]) {
          counted[v] = 1;
          ++nonManifoldVertices;
          if (firstNonManifoldVertex < 0 || v < firstNonManifoldVertex) firstNonManifoldVertex = v;
        }
      }
    }
    addProblem(report, ProblemKind::NonManifoldVertex, Severity::Error, nonManifoldVertices,
               firstNonManifoldVertex, "vertex");
  }

  // Orientation: BFS over manifold edges; neighbours must traverse their edge oppositely.
  {
    std::vector<int8_t> flip(static_cast<size_t>(nt), -1);
    int64_t flipped = 0, firstFlipped = -1;
    bool orientable = true;
    int64_t firstConflict = -1;
    std::vector<int64_t> queue, component;
    for (int64_t seed = 0; seed < nt; ++seed) {
      if (flip[seed] >= 0) continue;
      component.clear();
      queue.assign(1, seed);
      flip[seed] = 0;
      for (size_t q = 0; q < queue.size(); ++q) {
        int64_t t = queue[q];
        component.push_back(t);
        for (auto [n, same] : dual[t]) {
          int8_t want = static_cast<int8_t>(flip[t] ^ (same ? 1 : 0));
          if (flip[n] < 0) {
            flip[n] = want;
            queue.push_back(n);
          } else if (flip[n] != want && orientable) {
            orientable = false;
            firstConflict = tris[n].sourceFace;
          }
        }
      }
      // Keep the majority orientation of the component; flip the minority.
      int64_t ones = 0;
      for (int64_t t : component) ones += flip[t];
      bool invert = 2 * ones > static_cast<int64_t>(component.size());
      for (int64_t t : component) {
        if (invert) flip[t] = static_cast<int8_t>(1 - flip[t]);
        if (flip[t]) {
          result.faceFlipped[tris[t].sourceFace] = 1;
        }
      }
    }
    for (int64_t f = 0; f < nf; ++f) {
      if (result.faceFlipped[f]) {
        if (flipped++ == 0) firstFlipped = f;
      }
    }
    report.orientable = orientable;
    if (!orientable) {
      addProblem(report, ProblemKind::NonOrientable, Severity::Error, 1, firstConflict, "face");
    } else if (sameDirectionSeen) {
      addProblem(report, ProblemKind::InconsistentOrientation, Severity::Repaired, flipped, firstFlipped, "face");
    }
    // Signed volume with the repaired orientation.
    if (flipped > 0) {
      volume6 = 0;
      for (int64_t t = 0; t < nt; ++t) {
        const auto& v = tris[t].v;
        const Point3 &a = soup.positions[v[0]], &b = soup.positions[v[1]], &c = soup.positions[v[2]];
        volume6 += (flip[t] ? -1.0 : 1.0) * dot(a, cross(b, c));
      }
    }
  }
  report.signedVolume = volume6 / 6.0;

  // Coincident referenced vertices (reported only).
  {
    const double eps = options.coincidentRelative * report.bboxDiagonal;
    std::vector<int64_t> order;
    order.reserve(static_cast<size_t>(result.usedVertices));
    for (int64_t v = 0; v < nv; ++v)
      if (result.vertexRemap[v] >= 0) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return soup.positions[a] < soup.positions[b]; });
    int64_t coincident = 0, firstCoincident = -1;
    for (size_t i = 0; i < order.size(); ++i) {
      const Point3& p = soup.positions[order[i]];
      for (size_t j = i + 1; j < order.size(); ++j) {
        const Point3& q = soup.positions[order[j]];
        if (q[0] - p[0] > eps) break;
        if (norm(sub(p, q)) <= eps) {
          ++coincident;
          int64_t v = std::max(order[i], order[j]);
          if (firstCoincident < 0 || v < firstCoincident) firstCoincident = v;
          break;
        }
      }
    }
    addProblem(report, ProblemKind::CoincidentVertices, Severity::Warning, coincident, firstCoincident, "vertex");
  }

  // Topology summary: per component V - E + F and boundary loops.
  report.vertices = result.usedVertices;
  report.edges = edges;
  report.faces = nt;
  report.eulerCharacteristic = report.vertices - report.edges + report.faces;
  report.manifold = report.find(ProblemKind::NonManifoldEdge) == nullptr &&
                    report.find(ProblemKind::NonManifoldVertex) == nullptr;
  {
    std::vector<int64_t> componentId(static_cast<size_t>(nt), -1);
    std::vector<int64_t> rootToComponent(static_cast<size_t>(nt), -1);
    int64_t components = 0;
    for (int64_t t = 0; t < nt; ++t) {
      size_t root = faceSets.find(static_cast<size_t>(t));
      if (rootToComponent[root] < 0) rootToComponent[root] = components++;
      componentId[t] = rootToComponent[root];
    }
    report.components = components;
    std::vector<int64_t> cV(static_cast<size_t>(components), 0), cE(static_cast<size_t>(components), 0),
        cF(static_cast<size_t>(components), 0), cB(static_cast<size_t>(components), 0);
    for (int64_t t = 0; t < nt; ++t) ++cF[componentId[t]];
    for (size_t i = 0; i < uses.size();) {
      size_t j = i;
      while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
      ++cE[componentId[uses[i].triangle]];
      i = j;
    }
    std::vector<int64_t> vertexComponent(static_cast<size_t>(nv), -1);
    for (int64_t t = 0; t < nt; ++t)
      for (int64_t v : tris[t].v)
        if (vertexComponent[v] < 0) {
          vertexComponent[v] = componentId[t];
          ++cV[componentId[t]];
        }
    std::vector<char> loopCounted(static_cast<size_t>(nv), 0);
    int64_t loops = 0;
    for (int64_t v = 0; v < nv; ++v) {
      if (!boundaryVertex[v]) continue;
      size_t root = boundarySets.find(static_cast<size_t>(v));
      if (loopCounted[root]) continue;
      loopCounted[root] = 1;
      ++loops;
      ++cB[vertexComponent[v]];
    }
    report.boundaryLoops = loops;
    report.genus = 0;
    for (int64_t c = 0; c < components; ++c) {
      int64_t twiceGenus = 2 - (cV[c] - cE[c] + cF[c]) - cB[c];
      if (report.manifold && twiceGenus >= 0 && twiceGenus % 2 == 0) {
        report.genus += twiceGenus / 2;
      } else {
        report.genus = -1;  // undefined for non-manifold input
        break;
      }
    }
  }
  return result;
}

}  // namespace quadcage
