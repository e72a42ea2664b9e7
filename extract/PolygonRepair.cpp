#include "PolygonRepair.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

namespace quadcage::extract {

namespace {

using Edge = std::pair<int, int>;

// Cuts x-y-x down to x, cyclically, until no spur is left.
int removeSpurs(std::vector<int>& cycle) {
  int removed = 0;
  for (bool changed = true; changed && cycle.size() >= 3;) {
    changed = false;
    const size_t n = cycle.size();
    for (size_t i = 0; i < n; ++i) {
      const size_t before = (i + n - 1) % n, after = (i + 1) % n;
      if (cycle[before] != cycle[after]) continue;
      // Drop the tip (i) and the second copy of its base (after).
      std::vector<int> next;
      for (size_t k = 0; k < n; ++k)
        if (k != i && k != after) next.push_back(cycle[k]);
      cycle.swap(next);
      ++removed;
      changed = true;
      break;
    }
  }
  return removed;
}

bool simple(const std::vector<int>& cycle) {
  std::set<int> distinct(cycle.begin(), cycle.end());
  return distinct.size() == cycle.size() && cycle.size() >= 3;
}

// The boundary of the union of two cycles that share one run of edges (running one way
// in `first`, the other in `second`): the run's inner vertices drop out (in a manifold
// they lie in these two faces only). Empty if the cycles share no edge, more than one
// run, or another vertex (the union would not be a simple polygon).
std::vector<int> mergeAlongSharedRun(const std::vector<int>& first, const std::vector<int>& second) {
  const int n = static_cast<int>(first.size()), m = static_cast<int>(second.size());
  std::set<Edge> reversed;
  for (int k = 0; k < m; ++k) reversed.insert({second[(k + 1) % m], second[k]});
  std::vector<char> shared(n);
  int count = 0, starts = 0, start = -1;
  for (int i = 0; i < n; ++i) count += shared[i] = reversed.count({first[i], first[(i + 1) % n]}) > 0;
  if (count == 0 || count >= n || count >= m) return {};
  for (int i = 0; i < n; ++i)
    if (shared[i] && !shared[(i + n - 1) % n]) {
      ++starts;
      start = i;
    }
  if (starts != 1) return {};
  const int a = first[start], b = first[(start + count) % n];  // the run goes a -> ... -> b in first
  std::vector<int> merged;
  for (int k = 0; k <= n - count; ++k) merged.push_back(first[(start + count + k) % n]);  // b ... a
  int j = static_cast<int>(std::find(second.begin(), second.end(), a) - second.begin());
  for (int k = 1; second[(j + k) % m] != b && k < m; ++k) merged.push_back(second[(j + k) % m]);
  return simple(merged) ? merged : std::vector<int>{};
}

struct CycleSet {
  std::vector<std::vector<int>>& cycles;
  std::map<Edge, int> owner;  // directed edge -> cycle

  void index(int c) {
    const auto& cycle = cycles[c];
    for (size_t k = 0; k < cycle.size(); ++k) owner[{cycle[k], cycle[(k + 1) % cycle.size()]}] = c;
  }
  void unindex(int c) {
    const auto& cycle = cycles[c];
    for (size_t k = 0; k < cycle.size(); ++k) {
      auto it = owner.find({cycle[k], cycle[(k + 1) % cycle.size()]});
      if (it != owner.end() && it->second == c) owner.erase(it);
    }
  }
  bool hasEdge(int a, int b) const { return owner.count({a, b}) || owner.count({b, a}); }
  // Cycles across each edge of c (other than c), with the shared edge as it runs in c.
  std::vector<std::pair<int, Edge>> neighbours(int c) const {
    std::vector<std::pair<int, Edge>> out;
    const auto& cycle = cycles[c];
    for (size_t k = 0; k < cycle.size(); ++k) {
      const int a = cycle[k], b = cycle[(k + 1) % cycle.size()];
      auto it = owner.find({b, a});
      if (it != owner.end() && it->second != c) out.push_back({it->second, {a, b}});
    }
    return out;
  }
};

double distance(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

}  // namespace

PolygonRepairStats quadrangulateCycles(std::vector<std::vector<int>>& cycles,
                                       const std::vector<std::array<double, 3>>& positions, int maxPath) {
  PolygonRepairStats stats;
  auto touch = [&](const std::vector<int>& cycle) {
    stats.touchedVertices.insert(stats.touchedVertices.end(), cycle.begin(), cycle.end());
  };
  for (auto& cycle : cycles) {
    const int spurs = removeSpurs(cycle);
    if (spurs > 0) touch(cycle);
    stats.removedSpurs += spurs;
  }
  CycleSet set{cycles, {}};
  for (int c = 0; c < static_cast<int>(cycles.size()); ++c)
    if (simple(cycles[c])) set.index(c);
  auto isOdd = [&](int c) { return cycles[c].size() % 2 == 1 && simple(cycles[c]); };

  // Odd polygons in pairs: the nearest other odd polygon across at most a few quads
  // (breadth first over shared edges); the path's polygons merge into one even polygon.
  for (int c = 0; c < static_cast<int>(cycles.size()); ++c) {
    if (!isOdd(c)) continue;
    std::map<int, std::pair<int, Edge>> parent;  // cycle -> (previous cycle, edge as it runs in the previous)
    std::map<int, int> depth{{c, 0}};
    std::queue<int> queue;
    queue.push(c);
    int found = -1;
    while (!queue.empty() && found < 0) {
      const int x = queue.front();
      queue.pop();
      if (depth[x] >= maxPath) continue;
      for (const auto& [y, edge] : set.neighbours(x)) {
        if (depth.count(y) || !simple(cycles[y])) continue;
        depth[y] = depth[x] + 1;
        parent[y] = {x, edge};
        if (isOdd(y)) {
          found = y;
          break;
        }
        queue.push(y);
      }
    }
    if (found < 0) continue;
    std::vector<int> path{found};
    while (path.back() != c) path.push_back(parent[path.back()].first);
    std::reverse(path.begin(), path.end());  // c ... found
    // Merge along the path; the edges shared by consecutive cycles are still edges of the
    // merged polygon, since every merge keeps the edges it does not remove.
    std::vector<int> merged = cycles[c];
    bool ok = true;
    for (size_t k = 1; k < path.size() && ok; ++k) {
      merged = mergeAlongSharedRun(merged, cycles[path[k]]);
      ok = !merged.empty();
    }
    if (!ok) continue;
    for (int x : path) {
      touch(cycles[x]);
      set.unindex(x);
    }
    for (size_t k = 1; k < path.size(); ++k) cycles[path[k]].clear();
    cycles[c] = std::move(merged);
    set.index(c);
    ++stats.mergedOddPairs;
  }

  // Even polygons: a quad cut off by the shortest diagonal three corners apart that is
  // not an edge yet, until a quad is left.
  const int count = static_cast<int>(cycles.size());
  for (int c = 0; c < count; ++c) {
    while (cycles[c].size() > 4 && cycles[c].size() % 2 == 0 && simple(cycles[c])) {
      const auto& cycle = cycles[c];
      const size_t n = cycle.size();
      int best = -1;
      double bestLength = 0;
      for (size_t i = 0; i < n; ++i) {
        const int a = cycle[i], b = cycle[(i + 3) % n];
        if (set.hasEdge(a, b)) continue;
        const double length = distance(positions[a], positions[b]);
        if (best < 0 || length < bestLength) {
          best = static_cast<int>(i);
          bestLength = length;
        }
      }
      if (best < 0) break;
      touch(cycle);
      std::vector<int> quad, rest;
      for (size_t k = 0; k <= 3; ++k) quad.push_back(cycle[(best + k) % n]);
      for (size_t k = 3; k <= n; ++k) rest.push_back(cycle[(best + k) % n]);
      set.unindex(c);
      cycles[c] = std::move(rest);
      set.index(c);
      cycles.push_back(std::move(quad));
      set.index(static_cast<int>(cycles.size()) - 1);
      ++stats.splitDiagonals;
    }
  }
  std::sort(stats.touchedVertices.begin(), stats.touchedVertices.end());
  stats.touchedVertices.erase(std::unique(stats.touchedVertices.begin(), stats.touchedVertices.end()),
                              stats.touchedVertices.end());
  cycles.erase(std::remove_if(cycles.begin(), cycles.end(), [](const std::vector<int>& c) { return c.empty(); }),
               cycles.end());
  return stats;
}

}  // namespace quadcage::extract
