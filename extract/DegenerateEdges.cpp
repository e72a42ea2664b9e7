#include "DegenerateEdges.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <set>

namespace quadcage::extract {

DegenerateEdgeCollapse collapseDegenerateEdges(const ExtractionInput& input) {
  DegenerateEdgeCollapse result;
  const int faces = static_cast<int>(input.triangles.size());
  const int vertexCount = static_cast<int>(input.positions.size());
  auto same = [](const std::array<double, 2>& a, const std::array<double, 2>& b) { return a[0] == b[0] && a[1] == b[1]; };
  // Degenerate edges seen from one triangle.
  bool any = false;
  // Malformed input is left as it is, for the extractor to reject with its message.
  bool valid = input.cornerUv.size() == input.triangles.size();
  // Cheap test first (most maps have no degenerate edge), then the validity checks.
  for (int t = 0; t < faces && !any && valid; ++t)
    for (int k = 0; k < 3 && !any; ++k) any = same(input.cornerUv[t][k], input.cornerUv[t][(k + 1) % 3]);
  if (any) {
    std::vector<std::uint64_t> seen;
    seen.reserve(3 * static_cast<size_t>(faces));
    for (int t = 0; t < faces && valid; ++t)
      for (int k = 0; k < 3 && valid; ++k) {
        const int a = input.triangles[t][k], b = input.triangles[t][(k + 1) % 3];
        valid = a >= 0 && a < vertexCount && b >= 0 && b < vertexCount && a != b;
        if (valid) seen.push_back(static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(vertexCount) + b);
      }
    std::sort(seen.begin(), seen.end());
    valid = valid && std::adjacent_find(seen.begin(), seen.end()) == seen.end();
    any = valid;
  }
  std::vector<std::array<int, 3>> triangles = input.triangles;
  std::vector<char> alive(faces, 1);
  if (any) {
    std::vector<std::vector<int>> incident(vertexCount);
    for (int t = 0; t < faces; ++t)
      for (int v : triangles[t])
        if (v >= 0 && v < vertexCount) incident[v].push_back(t);
    // Directed edge -> triangle, kept up to date, for the opposite side and boundary tests.
    struct EdgeHash {
      size_t operator()(const std::pair<int, int>& e) const {
        return std::hash<std::uint64_t>()((static_cast<std::uint64_t>(static_cast<unsigned>(e.first)) << 32) |
                                          static_cast<unsigned>(e.second));
      }
    };
    std::unordered_map<std::pair<int, int>, int, EdgeHash> directed;
    directed.reserve(3 * static_cast<size_t>(faces));
    for (int t = 0; t < faces; ++t)
      for (int k = 0; k < 3; ++k) directed[{triangles[t][k], triangles[t][(k + 1) % 3]}] = t;
    auto onBoundary = [&](int v) {
      for (int t : incident[v])
        for (int k = 0; k < 3; ++k)
          if (triangles[t][k] == v && !directed.count({triangles[t][(k + 2) % 3], v})) return true;
      return false;
    };
    auto neighbours = [&](int v) {
      std::set<int> out;
      for (int t : incident[v])
        for (int w : triangles[t])
          if (w != v) out.insert(w);
      return out;
    };
    for (bool changed = true; changed;) {
      changed = false;
      for (int t = 0; t < faces; ++t) {
        if (!alive[t]) continue;
        for (int k = 0; k < 3 && alive[t]; ++k) {
          const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
          if (a == b || !same(input.cornerUv[t][k], input.cornerUv[t][(k + 1) % 3])) continue;
          auto across = directed.find({b, a});
          int s = across == directed.end() ? -1 : across->second;
          if (s >= 0) {
            // The same edge must be degenerate in the other chart too.
            int ka = 0;
            while (triangles[s][ka] != a) ++ka;
            if (!same(input.cornerUv[s][ka], input.cornerUv[s][(ka + 2) % 3])) continue;
          }
          // Link condition.
          std::set<int> expected{triangles[t][(k + 2) % 3]};
          if (s >= 0)
            for (int w : triangles[s])
              if (w != a && w != b) expected.insert(w);
          const std::set<int> na = neighbours(a), nb = neighbours(b);
          std::set<int> common;
          for (int w : na)
            if (nb.count(w)) common.insert(w);
          if (common != expected) continue;
          if (s >= 0 && onBoundary(a) && onBoundary(b)) continue;
          // A closed fan of two triangles would leave a dangling sheet.
          if (incident[a].size() < 3 && s >= 0) continue;
          // Collapse a into b: the triangles of the edge go, a's others take b.
          for (int r : {t, s}) {
            if (r < 0) continue;
            alive[r] = 0;
            for (int m = 0; m < 3; ++m) {
              directed.erase({triangles[r][m], triangles[r][(m + 1) % 3]});
              auto& list = incident[triangles[r][m]];
              list.erase(std::remove(list.begin(), list.end(), r), list.end());
              result.removedTriangles.push_back(r);
            }
          }
          for (int r : incident[a]) {
            for (int m = 0; m < 3; ++m) directed.erase({triangles[r][m], triangles[r][(m + 1) % 3]});
            for (int& v : triangles[r])
              if (v == a) v = b;
            for (int m = 0; m < 3; ++m) directed[{triangles[r][m], triangles[r][(m + 1) % 3]}] = r;
            incident[b].push_back(r);
          }
          incident[a].clear();
          ++result.collapsedEdges;
          changed = true;
        }
      }
    }
  }
  std::sort(result.removedTriangles.begin(), result.removedTriangles.end());
  result.removedTriangles.erase(std::unique(result.removedTriangles.begin(), result.removedTriangles.end()),
                                result.removedTriangles.end());
  result.input.positions = input.positions;
  for (int t = 0; t < faces; ++t) {
    if (!alive[t]) continue;
    result.input.triangles.push_back(triangles[t]);
    result.input.cornerUv.push_back(input.cornerUv[t]);
    result.originalTriangle.push_back(t);
  }
  return result;
}

}  // namespace quadcage::extract
