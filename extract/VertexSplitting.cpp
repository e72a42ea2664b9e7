#include "VertexSplitting.h"

#include <map>
#include <numeric>
#include <utility>

namespace quadcage::extract {

namespace {
int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}
}  // namespace

std::vector<int> splitNonManifoldVertices(std::vector<std::vector<int>>& faces, int vertexCount) {
  // Corner c = (face, position); corners of one vertex sharing an edge are one fan.
  std::vector<std::pair<int, int>> corners;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < static_cast<int>(faces[f].size()); ++k) corners.push_back({f, k});
  std::vector<int> parent(corners.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::map<std::pair<int, int>, int> cornerOnEdge;  // (vertex, neighbour) -> a corner
  for (int c = 0; c < static_cast<int>(corners.size()); ++c) {
    const auto& face = faces[corners[c].first];
    const int n = static_cast<int>(face.size()), k = corners[c].second;
    const int v = face[k];
    for (int neighbour : {face[(k + 1) % n], face[(k + n - 1) % n]}) {
      auto [it, inserted] = cornerOnEdge.emplace(std::make_pair(v, neighbour), c);
      if (!inserted) parent[findRoot(parent, c)] = findRoot(parent, it->second);
    }
  }
  std::vector<int> copiedFrom;
  std::vector<int> fanOwner(vertexCount, -1);  // root of the fan that keeps the vertex
  std::map<int, int> copyOfRoot;
  for (int c = 0; c < static_cast<int>(corners.size()); ++c) {
    auto& slot = faces[corners[c].first][corners[c].second];
    const int v = slot, root = findRoot(parent, c);
    if (fanOwner[v] < 0) fanOwner[v] = root;
    if (fanOwner[v] == root) continue;
    auto [it, inserted] = copyOfRoot.emplace(root, vertexCount + static_cast<int>(copiedFrom.size()));
    if (inserted) copiedFrom.push_back(v);
    slot = it->second;
  }
  return copiedFrom;
}

}  // namespace quadcage::extract
