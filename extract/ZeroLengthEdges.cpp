#include "ZeroLengthEdges.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "FaceWalk.h"

namespace quadcage::extract {

namespace {

constexpr int kGap = -1;

// v's edges from the one after `after`, counter-clockwise, up to the one before it; an
// open vertex's gap (after its last edge) is a kGap item.
std::vector<int> itemsAfter(const IsoLineGraph& graph, int v, int after) {
  std::vector<int> cyclic;
  for (int e = 0; e < static_cast<int>(graph.link[v].size()); ++e) cyclic.push_back(e);
  if (graph.open[v]) cyclic.push_back(kGap);
  std::vector<int> out;
  const int n = static_cast<int>(cyclic.size());
  for (int k = 1; k < n; ++k) out.push_back(cyclic[(after + k) % n]);
  return out;
}

// Makes `edges` (old (vertex, edge) pairs, all of vertices in `members`) the edge list of
// `v`, and points every link into a member's old edge at its new place (links are claims:
// one-sided ones, of asymmetric traces, are renumbered the same way).
void rebuildVertex(IsoLineGraph& graph, int v, const std::vector<std::pair<int, int>>& edges, bool open,
                   const std::vector<int>& members) {
  std::map<std::pair<int, int>, int> newIndex;
  for (int k = 0; k < static_cast<int>(edges.size()); ++k) newIndex[edges[k]] = k;
  auto isMember = [&](int x) {
    for (int m : members)
      if (m == x) return true;
    return false;
  };
  std::vector<GraphLink> links;
  for (const auto& [x, e] : edges) links.push_back(graph.link[x][e]);
  for (int m : members) {
    graph.link[m].clear();
    graph.open[m] = 0;
  }
  graph.link[v] = std::move(links);
  graph.open[v] = open ? 1 : 0;
  for (auto& list : graph.link)
    for (GraphLink& l : list) {
      if (l.vertex < 0 || !isMember(l.vertex)) continue;
      auto it = newIndex.find({l.vertex, l.edge});
      if (it == newIndex.end()) {
        l = {};  // into a dropped edge
        continue;
      }
      l.vertex = v;
      l.edge = it->second;
    }
}

// A loop at v from edge i to edge j with nothing between its ends (a zero-area monogon)
// is removed; false if edges lie between them on both sides.
bool removeEmptyLoop(IsoLineGraph& graph, int v, int i, int j) {
  const int degree = static_cast<int>(graph.link[v].size());
  const bool adjacent = j == i + 1 || i == j + 1 ||
                        (!graph.open[v] && ((i == 0 && j == degree - 1) || (j == 0 && i == degree - 1)));
  if (!adjacent) return false;
  std::vector<std::pair<int, int>> edges;
  for (int e = 0; e < degree; ++e)
    if (e != i && e != j) edges.push_back({v, e});
  rebuildVertex(graph, v, edges, graph.open[v] != 0, {v});
  return true;
}

}  // namespace

ZeroLengthContraction contractZeroLengthEdges(IsoLineGraph& graph, const std::vector<char>& onBoundary) {
  ZeroLengthContraction result;
  const int n = static_cast<int>(graph.link.size());
  result.mergedInto.assign(n, -1);
  for (bool changed = true; changed;) {
    changed = false;
    for (int q = 0; q < n; ++q)
      for (int i = 0; i < static_cast<int>(graph.link[q].size()); ++i) {
        const GraphLink l = graph.link[q][i];
        if (!l.zeroLength || l.vertex < 0) continue;
        const int r = l.vertex, j = l.edge;
        const GraphLink back = graph.link[r][j];
        if (back.vertex != q || back.edge != i || (r == q && i == j)) continue;  // not a connection
        if (r == q) {
          if (removeEmptyLoop(graph, q, i, j)) {
            ++result.removedLoops;
            changed = true;
          } else {
            graph.link[q][i].zeroLength = graph.link[q][j].zeroLength = false;
            ++result.refusedEdges;
          }
          break;  // q's edges were renumbered
        }
        // The survivor: on the boundary if one of them is, else the lower index.
        const bool keepQ = onBoundary[q] != onBoundary[r] ? onBoundary[q] != 0 : q < r;
        const int s = keepQ ? q : r, t = keepQ ? r : q, es = keepQ ? i : j, et = keepQ ? j : i;
        std::vector<std::pair<int, int>> items;  // (vertex, edge); vertex -1: a gap
        for (int e : itemsAfter(graph, s, es)) items.push_back({e == kGap ? -1 : s, e});
        for (int e : itemsAfter(graph, t, et)) items.push_back({e == kGap ? -1 : t, e});
        // Two gaps side by side are one boundary passing the merged vertex; apart, they
        // would pinch it into a bow tie.
        std::vector<std::pair<int, int>> merged;
        const int m = static_cast<int>(items.size());
        int gaps = 0, gapAt = -1;
        for (int k = 0; k < m; ++k) {
          const bool gap = items[k].first < 0, nextGap = items[(k + 1) % m].first < 0;
          if (gap && nextGap && m > 1) continue;  // the next item is the same gap
          if (gap) {
            ++gaps;
            gapAt = static_cast<int>(merged.size());
          }
          merged.push_back(items[k]);
        }
        if (gaps > 1) {
          graph.link[q][i].zeroLength = graph.link[r][j].zeroLength = false;
          ++result.refusedEdges;
          continue;
        }
        std::vector<std::pair<int, int>> edges;
        const int count = static_cast<int>(merged.size());
        for (int k = 0; k < count; ++k) {
          const auto& item = merged[(gapAt + 1 + k) % count];
          if (item.first >= 0) edges.push_back(item);
        }
        rebuildVertex(graph, s, edges, gaps == 1, {s, t});
        result.mergedInto[t] = s;
        ++result.contractedEdges;
        changed = true;
        break;  // q's edges were renumbered (or q is gone)
      }
  }
  // Chains (a into b, b into c) resolved to the last survivor.
  for (int v = 0; v < n; ++v) {
    int x = result.mergedInto[v];
    while (x >= 0 && result.mergedInto[x] >= 0) x = result.mergedInto[x];
    result.mergedInto[v] = x;
  }
  return result;
}

}  // namespace quadcage::extract

namespace quadcage::extract {

OneSidedRepair repairOneSidedConnections(IsoLineGraph& graph) {
  OneSidedRepair repair;
  auto& link = graph.link;
  const int n = static_cast<int>(link.size());
  std::vector<std::vector<char>> pocket(n);  // self-returning local edges
  for (int q = 0; q < n; ++q) {
    pocket[q].assign(link[q].size(), 0);
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i)
      if (link[q][i].vertex == q && link[q][i].edge == i && link[q][i].zeroLength) {
        link[q][i] = {};
        pocket[q][i] = 1;
        ++repair.selfReturns;
        repair.changedVertices.push_back(q);
      }
  }
  auto at = [&](const GraphLink& l) -> const GraphLink& { return link[l.vertex][l.edge]; };
  auto reciprocated = [&](int q, int i) {
    const GraphLink& l = link[q][i];
    return l.vertex >= 0 && at(l).vertex == q && at(l).edge == i;
  };
  // Claims no one returns, by the edge they reach.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> claimants;
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i)
      if (link[q][i].vertex >= 0 && !reciprocated(q, i)) claimants[{link[q][i].vertex, link[q][i].edge}].push_back({q, i});
  for (const auto& [target, from] : claimants) {
    const auto [q, i] = target;
    const GraphLink& own = link[q][i];
    const bool free = own.vertex < 0 || (!reciprocated(q, i) && at(own).vertex < 0);
    if (!free || from.size() != 1) continue;
    const auto [p, k] = from[0];
    if (link[p][k].vertex != q || link[p][k].edge != i) continue;
    link[q][i] = {p, k, false};
    ++repair.pairedEdges;
    repair.changedVertices.push_back(q);
    repair.changedVertices.push_back(p);
  }
  // The pocket edges leave the rotation (the faces beside them close up); a trace that
  // still ends at one has lost its other end.
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
      const GraphLink& l = link[q][i];
      if (l.vertex >= 0 && pocket[l.vertex][l.edge]) repair.lostClaims.push_back(q);
    }
  for (int q = 0; q < n; ++q) {
    std::vector<std::pair<int, int>> kept;
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i)
      if (!pocket[q][i]) kept.push_back({q, i});
    if (kept.size() != link[q].size()) rebuildVertex(graph, q, kept, graph.open[q] != 0, {q});
  }
  return repair;
}

}  // namespace quadcage::extract

namespace quadcage::extract {

int keepZeroLengthEdgesBesideNonQuads(IsoLineGraph& graph, int maxFaceSize) {
  auto& link = graph.link;
  const int n = static_cast<int>(link.size());
  std::vector<std::vector<char>> used(n), wanted(n);
  for (int q = 0; q < n; ++q) {
    used[q].assign(link[q].size(), 0);
    wanted[q].assign(link[q].size(), 0);
  }
  auto previous = [&](int v, int k) {
    if (k == 0) {
      if (graph.open[v]) return -1;
      k = static_cast<int>(link[v].size());
    }
    return k - 1;
  };
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i) {
      if (used[q][i] || link[q][i].vertex < 0) continue;
      std::vector<std::pair<int, int>> walk;
      bool boundaryWalk = true;
      const bool closed = walkFace(link, used, q, i, maxFaceSize, previous, [&](int v, int e) {
        walk.push_back({v, e});
        boundaryWalk = boundaryWalk && graph.open[v];
      });
      // Quads are right; 2-gons are the fold-overs' (removed as such, not contracted); a
      // walk along the outside of a boundary is no face.
      if (closed ? walk.size() == 4 || walk.size() == 2 : boundaryWalk) continue;
      for (const auto& [v, e] : walk) {
        wanted[v][e] = 1;
        const GraphLink& l = link[v][e];
        wanted[l.vertex][l.edge] = 1;
      }
    }
  // The other connections of a pair go with it (they are the same point's copies).
  std::set<std::pair<int, int>> pairs;
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i)
      if (link[q][i].zeroLength && wanted[q][i]) pairs.insert(std::minmax(q, link[q][i].vertex));
  int kept = 0;
  for (int q = 0; q < n; ++q)
    for (int i = 0; i < static_cast<int>(link[q].size()); ++i)
      if (link[q][i].zeroLength) {
        if (pairs.count(std::minmax(q, link[q][i].vertex))) ++kept;
        else link[q][i].zeroLength = false;
      }
  return kept;
}

}  // namespace quadcage::extract
