#pragma once
// Shortest paths along mesh edges (Dijkstra, edge lengths) from a set of sources to the
// first vertex a predicate accepts: the cut graph's singularity paths, globally and in
// a region. One relaxation for both, so a whole-mesh region finds the global paths.
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

class EdgePathSearch {
 public:
  EdgePathSearch(const TriMesh& mesh, const std::vector<double>& edgeLength)
      : mesh_(mesh), edgeLength_(edgeLength), distance_(mesh.n_vertices(), kUnreached),
        parentHalfedge_(mesh.n_vertices(), -1) {}

  // Searches over the edges allowEdge(e) accepts until a vertex with isTarget(v) is
  // popped; returns it (-1: none reachable). Then walks its path back: onPathEdge(e, v)
  // per path edge e, v its end nearer the reached vertex, and onPathEdge(-1, source)
  // last. Only the vertices a search touched are reset, so many short searches on a big
  // mesh cost their own size.
  template <class AllowEdge, class IsTarget, class OnPathEdge>
  int run(const std::vector<int>& sources, AllowEdge allowEdge, IsTarget isTarget, OnPathEdge onPathEdge) {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    touched_.clear();
    for (int s : sources) {
      distance_[s] = 0;
      touched_.push_back(s);
      heap.push({0.0, s});
    }
    int reached = -1;
    while (!heap.empty()) {
      auto [d, v] = heap.top();
      heap.pop();
      if (d > distance_[v]) continue;
      if (isTarget(v)) {
        reached = v;
        break;
      }
      for (auto h : OpenMesh::make_smart(mesh_.vertex_handle(static_cast<unsigned>(v)), mesh_).outgoing_halfedges()) {
        const int e = h.edge().idx();
        if (!allowEdge(e)) continue;
        const int w = h.to().idx();
        const double nd = d + edgeLength_[e];
        if (nd < distance_[w]) {
          if (distance_[w] == kUnreached) touched_.push_back(w);
          distance_[w] = nd;
          parentHalfedge_[w] = h.idx();
          heap.push({nd, w});
        }
      }
    }
    // Sources never get a parent (their distance is 0), so the walk ends at one even
    // across zero-length edges.
    if (reached >= 0 && parentHalfedge_[reached] >= 0) {
      int v = reached;
      while (parentHalfedge_[v] >= 0) {
        auto h = OpenMesh::make_smart(mesh_.halfedge_handle(static_cast<unsigned>(parentHalfedge_[v])), mesh_);
        onPathEdge(h.edge().idx(), v);
        v = h.from().idx();
      }
      onPathEdge(-1, v);
    }
    for (int v : touched_) {
      distance_[v] = kUnreached;
      parentHalfedge_[v] = -1;
    }
    return reached;
  }

 private:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity();
  const TriMesh& mesh_;
  const std::vector<double>& edgeLength_;
  std::vector<double> distance_;
  std::vector<int> parentHalfedge_;
  std::vector<int> touched_;
};

}  // namespace quadcage
