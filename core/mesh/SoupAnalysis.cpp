#include "mesh/SoupAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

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

// ---- Triangulation of one polygon, in corner indices (0 .. n-1) ----

using LocalTriangle = std::array<size_t, 3>;
using LocalTriangulation = std::vector<LocalTriangle>;

// Every triangle faces the side of `normal` (strictly: a zero-area triangle does not).
bool facesNormal(const std::vector<int64_t>& polygon, const LocalTriangulation& tris,
                 const std::vector<Point3>& positions, const Point3& normal) {
  for (const auto& t : tris) {
    const Point3 &a = positions[polygon[t[0]]], &b = positions[polygon[t[1]]], &c = positions[polygon[t[2]]];
    if (!(dot(cross(sub(b, a), sub(c, a)), normal) > 0)) return false;
  }
  return true;
}

LocalTriangulation quadSplit(bool diagonal02) {
  if (diagonal02) return {{0, 1, 2}, {0, 2, 3}};
  return {{1, 2, 3}, {1, 3, 0}};
}

// The diagonal inside the quad (a non-convex quad has one); the shorter one when both
// (convex or non-planar quads) or neither are.
bool prefersDiagonal02(const std::vector<int64_t>& quad, const std::vector<Point3>& positions) {
  const Point3 normal = newellNormal(quad, positions);
  const bool inside02 = facesNormal(quad, quadSplit(true), positions, normal);
  const bool inside13 = facesNormal(quad, quadSplit(false), positions, normal);
  if (inside02 != inside13) return inside02;
  const double d02 = norm(sub(positions[quad[0]], positions[quad[2]]));
  const double d13 = norm(sub(positions[quad[1]], positions[quad[3]]));
  return d02 <= d13;
}

LocalTriangulation fanFrom(size_t apex, size_t n) {
  LocalTriangulation out;
  for (size_t k = 1; k + 1 < n; ++k) out.push_back({apex, (apex + k) % n, (apex + k + 1) % n});
  return out;
}

// Ear clipping in the plane of the Newell normal. `allowed(i, j)` may forbid the
// diagonal between corners i and j. Empty when it gets stuck (degenerate or
// self-intersecting polygon, or every remaining ear forbidden).
template <class Allowed>
LocalTriangulation earClip(const std::vector<int64_t>& polygon, const std::vector<Point3>& positions,
                           Allowed allowed) {
  const size_t n = polygon.size();
  Point3 normal = newellNormal(polygon, positions);
  const double len = norm(normal);
  if (!(len > 0)) return {};
  normal = {normal[0] / len, normal[1] / len, normal[2] / len};
  const Point3 helper = std::fabs(normal[0]) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  Point3 ex = cross(helper, normal);
  const double exl = norm(ex);
  ex = {ex[0] / exl, ex[1] / exl, ex[2] / exl};
  const Point3 ey = cross(normal, ex);
  std::vector<std::array<double, 2>> uv(n);
  for (size_t i = 0; i < n; ++i) {
    const Point3& p = positions[polygon[i]];
    uv[i] = {dot(p, ex), dot(p, ey)};
  }
  LocalTriangulation out;
  std::vector<size_t> remaining(n);
  std::iota(remaining.begin(), remaining.end(), 0);
  while (remaining.size() > 3) {
    bool clipped = false;
    const size_t m = remaining.size();
    for (size_t k = 0; k < m; ++k) {
      size_t ia = remaining[(k + m - 1) % m], ib = remaining[k], ic = remaining[(k + 1) % m];
      if (cross2(uv[ia], uv[ib], uv[ic]) <= 0) continue;  // reflex or flat corner
      if (!allowed(ia, ic)) continue;
      bool empty = true;
      for (size_t j : remaining) {
        if (j == ia || j == ib || j == ic) continue;
        if (pointInTriangle2(uv[j], uv[ia], uv[ib], uv[ic])) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({ia, ib, ic});
      remaining.erase(remaining.begin() + static_cast<long>(k));
      clipped = true;
      break;
    }
    if (!clipped) return {};
  }
  out.push_back({remaining[0], remaining[1], remaining[2]});
  return out;
}

LocalTriangulation preferredTriangulation(const std::vector<int64_t>& polygon, const std::vector<Point3>& positions) {
  const size_t n = polygon.size();
  if (n < 3) return {};
  if (n == 3) return {{0, 1, 2}};
  if (n == 4) return quadSplit(prefersDiagonal02(polygon, positions));
  LocalTriangulation ears = earClip(polygon, positions, [](size_t, size_t) { return true; });
  // Degenerate or self-intersecting polygon: a fan keeps every edge of the polygon.
  return ears.empty() ? fanFrom(0, n) : ears;
}

std::vector<std::array<int64_t, 3>> toGlobal(const std::vector<int64_t>& polygon, const LocalTriangulation& local) {
  std::vector<std::array<int64_t, 3>> out;
  out.reserve(local.size());
  for (const auto& t : local) out.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
  return out;
}

// ---- Edges of the polygon soup ----

struct EdgeUse {
  int64_t lo, hi;            // vertex indices, lo < hi
  int64_t face;              // index into the usable faces
  int64_t cornerLo, cornerHi;  // global corner indices of lo and hi in that face
  bool forward;              // the face traverses lo -> hi
  bool operator<(const EdgeUse& o) const { return std::tie(lo, hi, face) < std::tie(o.lo, o.hi, o.face); }
};

struct Diagonal {
  int64_t lo, hi;
  bool operator==(const Diagonal& o) const { return lo == o.lo && hi == o.hi; }
  bool operator<(const Diagonal& o) const { return std::tie(lo, hi) < std::tie(o.lo, o.hi); }
};
struct DiagonalHash {
  size_t operator()(const Diagonal& d) const {
    return std::hash<uint64_t>()(static_cast<uint64_t>(d.lo) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(d.hi));
  }
};

// One way to split a polygon, and the new edges it adds.
struct Candidate {
  LocalTriangulation triangles;
  std::vector<Diagonal> diagonals;  // sorted
};

std::vector<Diagonal> diagonalsOf(const std::vector<int64_t>& polygon, const LocalTriangulation& tris) {
  const size_t n = polygon.size();
  std::vector<Diagonal> out;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      size_t i = t[k], j = t[(k + 1) % 3];
      size_t gap = (j + n - i) % n;
      if (gap == 1 || gap == n - 1) continue;  // an edge of the polygon
      int64_t a = polygon[i], b = polygon[j];
      out.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The ways to split a polygon, best first, leaving out those whose diagonals are edges
// of the mesh (they would make a non-manifold edge or a duplicate triangle): the
// preferred triangulation, the other quad diagonal, ear clipping around the blocked
// diagonals, then fans (those facing the polygon's normal first).
template <class IsMeshEdge>
std::vector<Candidate> triangulationCandidates(const std::vector<int64_t>& polygon,
                                               const std::vector<Point3>& positions, IsMeshEdge isMeshEdge) {
  const size_t n = polygon.size();
  std::vector<LocalTriangulation> options;
  if (n == 4) {
    const bool first02 = prefersDiagonal02(polygon, positions);
    options.push_back(quadSplit(first02));
    options.push_back(quadSplit(!first02));
  } else {
    LocalTriangulation preferred = preferredTriangulation(polygon, positions);
    bool blocked = false;
    for (const auto& d : diagonalsOf(polygon, preferred)) blocked = blocked || isMeshEdge(d.lo, d.hi);
    options.push_back(std::move(preferred));
    if (blocked) {
      LocalTriangulation around = earClip(polygon, positions, [&](size_t i, size_t j) {
        return !isMeshEdge(polygon[i], polygon[j]);
      });
      if (!around.empty()) options.push_back(std::move(around));
    }
    const Point3 normal = newellNormal(polygon, positions);
    std::vector<LocalTriangulation> inverted;
    for (size_t apex = 0; apex < n; ++apex) {
      LocalTriangulation fan = fanFrom(apex, n);
      if (facesNormal(polygon, fan, positions, normal))
        options.push_back(std::move(fan));
      else
        inverted.push_back(std::move(fan));
    }
    for (auto& fan : inverted) options.push_back(std::move(fan));
  }
  std::vector<Candidate> out;
  for (auto& tris : options) {
    Candidate c{std::move(tris), {}};
    c.diagonals = diagonalsOf(polygon, c.triangles);
    bool ok = true;
    for (const auto& d : c.diagonals) ok = ok && !isMeshEdge(d.lo, d.hi);
    if (!ok) continue;
    bool seen = false;
    for (const auto& other : out) seen = seen || other.diagonals == c.diagonals;
    if (!seen) out.push_back(std::move(c));
  }
  return out;
}

// Picks one candidate per polygon so that no diagonal is shared by two polygons.
// Polygons that share no candidate diagonal are independent (their first candidate);
// the others are solved per group by backtracking. Returns the polygon (index into
// candidates) that cannot be split, or -1; choice is always filled (first candidate
// where there is no solution).
int64_t chooseTriangulations(const std::vector<std::vector<Candidate>>& candidates, std::vector<size_t>& choice) {
  const size_t np = candidates.size();
  choice.assign(np, 0);
  int64_t failed = -1;
  for (size_t p = 0; p < np; ++p)
    if (candidates[p].empty()) return static_cast<int64_t>(p);

  UnionFind groups(np);
  {
    std::unordered_map<Diagonal, size_t, DiagonalHash> owner;
    for (size_t p = 0; p < np; ++p)
      for (const auto& c : candidates[p])
        for (const auto& d : c.diagonals) {
          auto [it, inserted] = owner.emplace(d, p);
          if (!inserted && it->second != p) groups.unite(it->second, p);
        }
  }
  std::vector<std::vector<size_t>> members(np);
  for (size_t p = 0; p < np; ++p) members[groups.find(p)].push_back(p);

  constexpr int64_t kStepBudget = 1000000;
  for (size_t root = 0; root < np; ++root) {
    const std::vector<size_t>& group = members[root];
    if (group.size() < 2) continue;
    std::unordered_set<Diagonal, DiagonalHash> used;
    std::vector<int64_t> pick(group.size(), -1);
    size_t i = 0, deepest = 0;
    int64_t steps = 0;
    bool solved = false;
    while (true) {
      if (i == group.size()) {
        solved = true;
        break;
      }
      if (++steps > kStepBudget) break;
      const auto& cs = candidates[group[i]];
      if (pick[i] >= 0)
        for (const auto& d : cs[static_cast<size_t>(pick[i])].diagonals) used.erase(d);
      size_t c = static_cast<size_t>(pick[i] + 1);
      for (; c < cs.size(); ++c) {
        bool free = true;
        for (const auto& d : cs[c].diagonals) free = free && used.count(d) == 0;
        if (free) break;
      }
      if (c < cs.size()) {
        pick[i] = static_cast<int64_t>(c);
        for (const auto& d : cs[c].diagonals) used.insert(d);
        ++i;
      } else {
        pick[i] = -1;
        deepest = std::max(deepest, i);
        if (i == 0) break;
        --i;
      }
    }
    if (solved) {
      for (size_t k = 0; k < group.size(); ++k) choice[group[k]] = static_cast<size_t>(pick[k]);
    } else {
      const int64_t p = static_cast<int64_t>(group[deepest]);
      if (failed < 0 || p < failed) failed = p;
    }
  }
  return failed;
}

struct Tally {
  int64_t count = 0, first = -1;
  void add(int64_t index) {
    if (count++ == 0 || index < first) first = index;
  }
};

void addProblem(ValidationReport& report, ProblemKind kind, Severity severity, const Tally& tally,
                const char* element) {
  if (tally.count <= 0) return;
  report.problems.push_back(MeshProblem{kind, severity, tally.count, tally.first, element});
}

}  // namespace

std::vector<std::array<int64_t, 3>> triangulatePolygon(const std::vector<int64_t>& polygon,
                                                       const std::vector<Point3>& positions) {
  return toGlobal(polygon, preferredTriangulation(polygon, positions));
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
  Tally nonFinite;
  for (int64_t i = 0; i < nv; ++i) {
    const Point3& p = soup.positions[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) nonFinite.add(i);
  }

  // Face index checks: the usable faces (indices in range, at least three distinct vertices).
  Tally outOfRange, degenerate, polygons;
  std::vector<int64_t> usable;  // file face indices, increasing
  {
    std::vector<int64_t> sorted;
    for (int64_t f = 0; f < nf; ++f) {
      const auto& face = soup.faces[f];
      bool inRange = true;
      for (int64_t v : face) inRange = inRange && v >= 0 && v < nv;
      if (!inRange) {
        outOfRange.add(f);
        continue;
      }
      sorted.assign(face.begin(), face.end());
      std::sort(sorted.begin(), sorted.end());
      if (face.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        degenerate.add(f);
        continue;
      }
      if (face.size() > 3) polygons.add(f);
      usable.push_back(f);
    }
  }
  const int64_t nu = static_cast<int64_t>(usable.size());
  auto faceOf = [&](int64_t u) -> const std::vector<int64_t>& { return soup.faces[usable[u]]; };
  // Corner k of usable face u has the global index cornerStart[u] + k.
  std::vector<int64_t> cornerStart(static_cast<size_t>(nu + 1), 0);
  for (int64_t u = 0; u < nu; ++u) cornerStart[u + 1] = cornerStart[u] + static_cast<int64_t>(faceOf(u).size());
  const int64_t corners = cornerStart[nu];

  // Referenced vertices, bounding box, compact remap.
  Tally unreferenced;
  Point3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
  Point3 hi{-lo[0], -lo[1], -lo[2]};
  result.vertexRemap.assign(static_cast<size_t>(nv), -1);
  for (int64_t u = 0; u < nu; ++u)
    for (int64_t v : faceOf(u)) result.vertexRemap[v] = 0;
  for (int64_t v = 0; v < nv; ++v) {
    if (result.vertexRemap[v] < 0) {
      unreferenced.add(v);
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
  report.bboxDiagonal = result.usedVertices > 0 ? norm(sub(hi, lo)) : 0.0;
  if (!std::isfinite(report.bboxDiagonal)) report.bboxDiagonal = 0.0;

  // Duplicate faces: the same cycle of vertices up to rotation and reversal. The
  // canonical cycle starts at the smallest vertex and goes towards its smaller
  // neighbour (the vertices of a usable face are distinct).
  Tally duplicates;
  {
    std::vector<int64_t> canonical(static_cast<size_t>(corners));
    for (int64_t u = 0; u < nu; ++u) {
      const auto& face = faceOf(u);
      const size_t n = face.size();
      const size_t m = static_cast<size_t>(std::min_element(face.begin(), face.end()) - face.begin());
      const bool forward = face[(m + 1) % n] < face[(m + n - 1) % n];
      for (size_t k = 0; k < n; ++k)
        canonical[cornerStart[u] + k] = face[forward ? (m + k) % n : (m + n - k) % n];
    }
    auto cycleLess = [&](int64_t a, int64_t b) {
      const auto a0 = canonical.begin() + cornerStart[a], a1 = canonical.begin() + cornerStart[a + 1];
      const auto b0 = canonical.begin() + cornerStart[b], b1 = canonical.begin() + cornerStart[b + 1];
      if (a1 - a0 != b1 - b0) return a1 - a0 < b1 - b0;
      return std::lexicographical_compare(a0, a1, b0, b1);
    };
    std::vector<int64_t> order(static_cast<size_t>(nu));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), cycleLess);  // stable: file order within a class
    for (size_t i = 1; i < order.size(); ++i)
      if (!cycleLess(order[i - 1], order[i])) duplicates.add(usable[order[i]]);
  }

  // Edges: every use by a face, sorted so that the uses of one edge are adjacent.
  std::vector<EdgeUse> uses;
  uses.reserve(static_cast<size_t>(corners));
  for (int64_t u = 0; u < nu; ++u) {
    const auto& face = faceOf(u);
    const int64_t n = static_cast<int64_t>(face.size());
    for (int64_t k = 0; k < n; ++k) {
      const int64_t a = face[k], b = face[(k + 1) % n];
      const int64_t ca = cornerStart[u] + k, cb = cornerStart[u] + (k + 1) % n;
      if (a < b)
        uses.push_back({a, b, u, ca, cb, true});
      else
        uses.push_back({b, a, u, cb, ca, false});
    }
  }
  std::sort(uses.begin(), uses.end());
  auto isMeshEdge = [&](int64_t a, int64_t b) {
    const int64_t l = std::min(a, b), h = std::max(a, b);
    auto it = std::lower_bound(uses.begin(), uses.end(), std::make_pair(l, h),
                               [](const EdgeUse& e, const std::pair<int64_t, int64_t>& key) {
                                 return std::tie(e.lo, e.hi) < std::tie(key.first, key.second);
                               });
    return it != uses.end() && it->lo == l && it->hi == h;
  };

  UnionFind faceSets(static_cast<size_t>(nu));
  UnionFind cornerSets(static_cast<size_t>(corners));
  UnionFind boundarySets(static_cast<size_t>(nv));
  Tally nonManifoldEdges;
  int64_t polygonEdges = 0;
  std::vector<char> boundaryVertex(static_cast<size_t>(nv), 0);
  // Dual adjacency (manifold edges only) with "same direction" flags for orientation.
  std::vector<std::vector<std::pair<int64_t, bool>>> dual(static_cast<size_t>(nu));
  bool sameDirectionSeen = false;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    const size_t count = j - i;
    ++polygonEdges;
    if (count == 1) {
      boundarySets.unite(static_cast<size_t>(uses[i].lo), static_cast<size_t>(uses[i].hi));
      boundaryVertex[uses[i].lo] = boundaryVertex[uses[i].hi] = 1;
    } else if (count == 2) {
      const EdgeUse &x = uses[i], &y = uses[i + 1];
      faceSets.unite(static_cast<size_t>(x.face), static_cast<size_t>(y.face));
      cornerSets.unite(static_cast<size_t>(x.cornerLo), static_cast<size_t>(y.cornerLo));
      cornerSets.unite(static_cast<size_t>(x.cornerHi), static_cast<size_t>(y.cornerHi));
      const bool same = x.forward == y.forward;
      sameDirectionSeen = sameDirectionSeen || same;
      dual[x.face].push_back({y.face, same});
      dual[y.face].push_back({x.face, same});
    } else {
      // Counted once per edge, reported at the first face on any such edge.
      int64_t first = std::numeric_limits<int64_t>::max();
      for (size_t k = i; k < j; ++k) {
        faceSets.unite(static_cast<size_t>(uses[i].face), static_cast<size_t>(uses[k].face));
        first = std::min(first, usable[uses[k].face]);
      }
      nonManifoldEdges.add(first);
    }
    i = j;
  }

  // Non-manifold vertices: the corners around a vertex must form one fan.
  Tally nonManifoldVertices;
  {
    std::vector<int64_t> firstRoot(static_cast<size_t>(nv), -1);
    std::vector<char> counted(static_cast<size_t>(nv), 0);
    for (int64_t u = 0; u < nu; ++u) {
      const auto& face = faceOf(u);
      for (size_t k = 0; k < face.size(); ++k) {
        const int64_t v = face[k];
        const int64_t root = static_cast<int64_t>(cornerSets.find(static_cast<size_t>(cornerStart[u] + k)));
        if (firstRoot[v] < 0) {
          firstRoot[v] = root;
        } else if (firstRoot[v] != root && !counted[v]) {
          counted[v] = 1;
          nonManifoldVertices.add(v);
        }
      }
    }
  }

  // Orientation: BFS over manifold edges; neighbours must traverse their edge oppositely.
  Tally flipped;
  bool orientable = true;
  int64_t firstConflict = -1;
  {
    std::vector<int8_t> flip(static_cast<size_t>(nu), -1);
    std::vector<int64_t> queue, component;
    for (int64_t seed = 0; seed < nu; ++seed) {
      if (flip[seed] >= 0) continue;
      component.clear();
      queue.assign(1, seed);
      flip[seed] = 0;
      for (size_t q = 0; q < queue.size(); ++q) {
        const int64_t t = queue[q];
        component.push_back(t);
        for (auto [n, same] : dual[t]) {
          const int8_t want = static_cast<int8_t>(flip[t] ^ (same ? 1 : 0));
          if (flip[n] < 0) {
            flip[n] = want;
            queue.push_back(n);
          } else if (flip[n] != want && orientable) {
            orientable = false;
            firstConflict = usable[n];
          }
        }
      }
      // Keep the majority orientation of the component; flip the minority.
      int64_t ones = 0;
      for (int64_t t : component) ones += flip[t];
      const bool invert = 2 * ones > static_cast<int64_t>(component.size());
      for (int64_t t : component) {
        if (invert) flip[t] = static_cast<int8_t>(1 - flip[t]);
        if (flip[t]) result.faceFlipped[usable[t]] = 1;
      }
    }
    for (int64_t f = 0; f < nf; ++f)
      if (result.faceFlipped[f]) flipped.add(f);
  }
  report.orientable = orientable;

  // Triangulation. With a valid polygon mesh the diagonals are chosen so that none is an
  // edge of the mesh or another polygon's diagonal; otherwise (the mesh is refused
  // anyway) each polygon gets its preferred split.
  const bool buildable = nonFinite.count == 0 && outOfRange.count == 0 && degenerate.count == 0 &&
                         duplicates.count == 0 && nonManifoldEdges.count == 0 && nonManifoldVertices.count == 0 &&
                         orientable;
  {
    std::vector<LocalTriangulation> split(static_cast<size_t>(nu));
    if (buildable) {
      std::vector<int64_t> polygonFaces;  // usable indices of the faces with more than three corners
      std::vector<std::vector<Candidate>> candidates;
      for (int64_t u = 0; u < nu; ++u) {
        if (faceOf(u).size() <= 3) continue;
        polygonFaces.push_back(u);
        candidates.push_back(triangulationCandidates(faceOf(u), soup.positions, isMeshEdge));
      }
      std::vector<size_t> choice;
      const int64_t failed = chooseTriangulations(candidates, choice);
      if (failed >= 0) result.untriangulableFace = usable[polygonFaces[failed]];
      for (size_t p = 0; p < polygonFaces.size(); ++p) {
        const int64_t u = polygonFaces[p];
        split[u] = candidates[p].empty() ? preferredTriangulation(faceOf(u), soup.positions)
                                         : candidates[p][choice[p]].triangles;
      }
    }
    for (int64_t u = 0; u < nu; ++u) {
      const auto& face = faceOf(u);
      if (split[u].empty()) split[u] = preferredTriangulation(face, soup.positions);
      for (const auto& t : toGlobal(face, split[u])) result.triangles.push_back({t, usable[u]});
    }
  }

  // Zero-area triangles (reported; the pipeline decides what to do with them) and the
  // signed volume with the repaired orientation.
  Tally zeroArea;
  {
    const double areaEps = options.zeroAreaRelative * report.bboxDiagonal * report.bboxDiagonal;
    double volume6 = 0;
    for (const auto& t : result.triangles) {
      const Point3 &a = soup.positions[t.v[0]], &b = soup.positions[t.v[1]], &c = soup.positions[t.v[2]];
      const double area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
      if (!(area > areaEps)) zeroArea.add(t.sourceFace);
      volume6 += (result.faceFlipped[t.sourceFace] ? -1.0 : 1.0) * dot(a, cross(b, c));
    }
    report.signedVolume = volume6 / 6.0;
  }

  // Coincident referenced vertices (reported only).
  Tally coincident;
  {
    const double eps = options.coincidentRelative * report.bboxDiagonal;
    std::vector<int64_t> order;
    order.reserve(static_cast<size_t>(result.usedVertices));
    for (int64_t v = 0; v < nv; ++v)
      if (result.vertexRemap[v] >= 0) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return soup.positions[a] < soup.positions[b]; });
    for (size_t i = 0; i < order.size(); ++i) {
      const Point3& p = soup.positions[order[i]];
      for (size_t j = i + 1; j < order.size(); ++j) {
        const Point3& q = soup.positions[order[j]];
        if (q[0] - p[0] > eps) break;
        if (norm(sub(p, q)) <= eps) {
          coincident.add(std::max(order[i], order[j]));
          break;
        }
      }
    }
  }

  addProblem(report, ProblemKind::NonFiniteCoordinate, Severity::Error, nonFinite, "vertex");
  addProblem(report, ProblemKind::IndexOutOfRange, Severity::Error, outOfRange, "face");
  addProblem(report, ProblemKind::DegenerateFace, Severity::Error, degenerate, "face");
  addProblem(report, ProblemKind::Polygon, Severity::Repaired, polygons, "face");
  addProblem(report, ProblemKind::UnreferencedVertex, Severity::Repaired, unreferenced, "vertex");
  addProblem(report, ProblemKind::ZeroAreaFace, Severity::Warning, zeroArea, "face");
  addProblem(report, ProblemKind::DuplicateFace, Severity::Error, duplicates, "face");
  addProblem(report, ProblemKind::NonManifoldEdge, Severity::Error, nonManifoldEdges, "face");
  addProblem(report, ProblemKind::NonManifoldVertex, Severity::Error, nonManifoldVertices, "vertex");
  if (!orientable) {
    addProblem(report, ProblemKind::NonOrientable, Severity::Error, Tally{1, firstConflict}, "face");
  } else if (sameDirectionSeen) {
    addProblem(report, ProblemKind::InconsistentOrientation, Severity::Repaired, flipped, "face");
  }
  addProblem(report, ProblemKind::CoincidentVertices, Severity::Warning, coincident, "vertex");

  // Topology summary, counted as the triangulation will have it (each polygon of n
  // corners: n - 2 triangles, n - 3 diagonals); V - E + F is the polygon mesh's.
  int64_t triangleCount = 0, diagonalCount = 0;
  for (int64_t u = 0; u < nu; ++u) {
    const int64_t n = static_cast<int64_t>(faceOf(u).size());
    triangleCount += n - 2;
    diagonalCount += n - 3;
  }
  report.vertices = result.usedVertices;
  report.edges = polygonEdges + diagonalCount;
  report.faces = triangleCount;
  report.eulerCharacteristic = report.vertices - report.edges + report.faces;
  report.manifold = nonManifoldEdges.count == 0 && nonManifoldVertices.count == 0;
  {
    std::vector<int64_t> componentId(static_cast<size_t>(nu), -1);
    std::vector<int64_t> rootToComponent(static_cast<size_t>(nu), -1);
    int64_t components = 0;
    for (int64_t u = 0; u < nu; ++u) {
      const size_t root = faceSets.find(static_cast<size_t>(u));
      if (rootToComponent[root] < 0) rootToComponent[root] = components++;
      componentId[u] = rootToComponent[root];
    }
    report.components = components;
    std::vector<int64_t> cV(static_cast<size_t>(components), 0), cE(static_cast<size_t>(components), 0),
        cF(static_cast<size_t>(components), 0), cB(static_cast<size_t>(components), 0);
    for (int64_t u = 0; u < nu; ++u) ++cF[componentId[u]];
    for (size_t i = 0; i < uses.size();) {
      size_t j = i;
      while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
      ++cE[componentId[uses[i].face]];
      i = j;
    }
    std::vector<int64_t> vertexComponent(static_cast<size_t>(nv), -1);
    for (int64_t u = 0; u < nu; ++u)
      for (int64_t v : faceOf(u))
        if (vertexComponent[v] < 0) {
          vertexComponent[v] = componentId[u];
          ++cV[componentId[u]];
        }
    std::vector<char> loopCounted(static_cast<size_t>(nv), 0);
    int64_t loops = 0;
    for (int64_t v = 0; v < nv; ++v) {
      if (!boundaryVertex[v]) continue;
      const size_t root = boundarySets.find(static_cast<size_t>(v));
      if (loopCounted[root]) continue;
      loopCounted[root] = 1;
      ++loops;
      ++cB[vertexComponent[v]];
    }
    report.boundaryLoops = loops;
    report.genus = 0;
    for (int64_t c = 0; c < components; ++c) {
      const int64_t twiceGenus = 2 - (cV[c] - cE[c] + cF[c]) - cB[c];  // polygons: same chi as triangles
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
