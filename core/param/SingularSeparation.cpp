#include "param/SingularSeparation.h"

#include <algorithm>
#include <cmath>

namespace quadcage {

std::vector<SingularPairStep> collapsedSingularPairSteps(const SingularSeparationInput& input, UnionFind& groups,
                                                         const SingularSeparationOptions& options) {
  const TriMesh& mesh = *input.mesh;
  const CutMeshTopology& topo = *input.topology;
  const std::vector<char>& singular = *input.singular;
  const IntegerGridMap& map = *input.map;
  std::vector<std::vector<int>> instanceCorners(topo.instances);
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary() && topo.cornerInstance[hh.idx()] >= 0)
      instanceCorners[topo.cornerInstance[hh.idx()]].push_back(hh.idx());

  std::vector<SingularPairStep> separations;
  std::vector<int> seenBy(topo.instances, -1);
  for (int start = 0; start < topo.instances; ++start) {
    if (instanceCorners[start].empty()) continue;
    const int startCorner = instanceCorners[start][0];
    const int a = mesh.to_vertex_handle(mesh.halfedge_handle(startCorner)).idx();
    if (!singular[a]) continue;
    const Uv ua = map.cornerUv[startCorner];
    // image: the target's offset from a's corner to the reached corner, summed along the
    // BFS tree (one chart, so path independent up to the target's curl).
    struct Step { int instance; int corner; Eigen::Vector2d image; int depth; };
    std::vector<Step> queue{{start, startCorner, Eigen::Vector2d::Zero(), 0}};
    // Offsets from a given to the pairs separated from it here (and a's own, zero): a
    // cluster of three on one point must not get two equal steps, which would leave the
    // other two on one point, in one group, never separated again.
    std::vector<Eigen::Vector2d> usedOffsets{Eigen::Vector2d::Zero()};
    seenBy[start] = start;
    for (size_t q = 0; q < queue.size(); ++q) {
      const Step at = queue[q];
      if (at.depth == options.rings) continue;
      for (int corner : instanceCorners[at.instance]) {
        // The face's corners in its own order (from f.halfedge().prev()): the BFS, and so
        // which path an image is summed along, does not depend on the corner we came by.
        auto h = OpenMesh::make_smart(mesh.halfedge_handle(corner), mesh).face().halfedge();
        for (auto other : {h.prev(), h, h.next()}) {
          const int next = topo.cornerInstance[other.idx()];
          if (next < 0 || seenBy[next] == start) continue;
          seenBy[next] = start;
          const Step reached{next, other.idx(), at.image + input.image(corner, other.idx()), at.depth + 1};
          queue.push_back(reached);
          const int b = other.to().idx();
          if (!singular[b] || b == a) continue;
          const Uv ub = map.cornerUv[other.idx()];
          if (std::fabs(ub[0] - ua[0]) + std::fabs(ub[1] - ua[1]) > options.coincidence) continue;
          if (!groups.unite(size_t(a), size_t(b))) continue;
          // At least one cell along the dominant axis; across it as the target says,
          // except at the boundary, where a and b may share an iso-line that fixes it.
          const Eigen::Vector2d& image = reached.image;
          const int axis = std::fabs(image[0]) >= std::fabs(image[1]) ? 0 : 1;
          Eigen::Vector2d step(0, 0);
          step[axis] = (image[axis] >= 0 ? 1.0 : -1.0) * std::max(1.0, std::round(std::fabs(image[axis])));
          const bool onBoundary = mesh.is_boundary(mesh.vertex_handle(a)) || mesh.is_boundary(mesh.vertex_handle(b));
          if (!onBoundary) step[1 - axis] = std::round(image[1 - axis]);
          auto used = [&](const Eigen::Vector2d& offset) {
            return std::find(usedOffsets.begin(), usedOffsets.end(), offset) != usedOffsets.end();
          };
          // Taken: one cell further across (towards the image), else along the axis.
          const double across = image[1 - axis] >= step[1 - axis] ? 1.0 : -1.0;
          for (int k = 1; used(step) && k <= 8; ++k) {
            Eigen::Vector2d tried = step;
            if (!onBoundary && k % 2 == 1) tried[1 - axis] += across * double((k + 1) / 2);
            else tried[axis] += (step[axis] >= 0 ? 1.0 : -1.0) * double((k + 1) / 2);
            if (!used(tried)) step = tried;
          }
          usedOffsets.push_back(step);
          separations.push_back(SingularPairStep{start, next, step});
        }
      }
    }
  }
  return separations;
}

std::vector<LinearConstraint> collapsedSingularPairSeparations(const SingularSeparationInput& input, UnionFind& groups,
                                                               const SingularSeparationOptions& options) {
  std::vector<LinearConstraint> rows;
  for (const SingularPairStep& p : collapsedSingularPairSteps(input, groups, options))
    for (int c = 0; c < 2; ++c) rows.push_back(LinearConstraint{{{2 * p.to + c, 1.0}, {2 * p.from + c, -1.0}}, -p.step[c]});
  return rows;
}

}  // namespace quadcage
