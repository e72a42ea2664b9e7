#include "param/BoundarySeparation.h"

#include <algorithm>
#include <cmath>

namespace quadcage {

BoundarySeparation::BoundarySeparation(const BoundarySeparationInput& input, const BoundarySeparationOptions& options)
    : mesh_(*input.mesh), groups_(2 * size_t(input.topology->instances)), options_(options) {
  const TriMesh& mesh = mesh_;
  const CutMeshTopology& topo = *input.topology;
  const CutGraph& cut = *input.cut;

  // Boundary edges with their across coordinate (the same choice as the map's boundary
  // constraint: the frame axis the edge follows) and the side of the interior along it.
  std::vector<int> edgeOf(mesh.n_halfedges(), -1);
  std::vector<int> interiorSide;
  for (auto hh : mesh.halfedges()) {
    if (hh.is_boundary() || !hh.opp().is_boundary()) continue;
    const Eigen::Vector2d d = input.image(hh.prev().idx(), hh.idx());
    const int across = std::fabs(d[0]) >= std::fabs(d[1]) ? 1 : 0;
    // The face is left of the edge: its interior normal in uv is (-d1, d0).
    const double normal = across == 1 ? d[0] : -d[1];
    const int from = 2 * topo.cornerInstance[hh.prev().idx()];
    const int to = 2 * topo.cornerInstance[hh.idx()];
    edgeOf[hh.idx()] = int(edges_.size());
    edges_.push_back({hh.idx(), across, from, to});
    interiorSide.push_back(normal >= 0 ? 1 : -1);
    // The map ties both corners of the edge (across(from) = across(to)).
    groups_.unite(size_t(from + across), size_t(to + across));
  }

  // Candidate pairs: edges in one chart within the ball, across the same coordinate, with
  // opposite interior sides (they face each other across a hole or a strip).
  const double radius = options.radius * input.edgeLength;
  std::vector<int> seen(mesh.n_faces(), -1);
  std::vector<int> queue;
  for (int a = 0; a < int(edges_.size()); ++a) {
    auto ha = OpenMesh::make_smart(mesh.halfedge_handle(edges_[a].halfedge), mesh);
    const Vec3 pa0 = mesh.point(ha.from()), pa1 = mesh.point(ha.to());
    const Vec3 center = 0.5 * (pa0 + pa1);
    const Vec3 e = pa1 - pa0;
    const Vec3 w = mesh.point(ha.next().to()) - pa0;
    Vec3 inward = w - e * (OpenMesh::dot(w, e) / std::max(OpenMesh::dot(e, e), 1e-300));
    const double inwardLength = inward.norm();
    if (!(inwardLength > 0)) continue;
    inward /= inwardLength;
    const size_t rootA = groups_.find(size_t(edges_[a].from + edges_[a].across));
    queue.assign(1, ha.face().idx());
    seen[ha.face().idx()] = a;
    for (size_t q = 0; q < queue.size() && int(q) < options.maxBallFaces; ++q) {
      auto f = OpenMesh::make_smart(mesh.face_handle(unsigned(queue[q])), mesh);
      for (auto h : f.halfedges()) {
        const int b = edgeOf[h.idx()];
        if (b > a && edges_[b].across == edges_[a].across && interiorSide[b] == -interiorSide[a] &&
            groups_.find(size_t(edges_[b].from + edges_[b].across)) != rootA) {
          auto hb = OpenMesh::make_smart(mesh.halfedge_handle(edges_[b].halfedge), mesh);
          const Vec3 t = 0.5 * (mesh.point(hb.from()) + mesh.point(hb.to())) - center;
          const double depth = OpenMesh::dot(t, inward);  // < 0: b beyond a's border, a hole between
          // Only pieces straight across each other face each other (not those beside a,
          // nor those around a thin curved part, where the chord leaves the surface).
          if (std::fabs(depth) >= options.facing * t.norm()) {
            // A hole between: b lies on a's outer side; a strip: on its inner side.
            pairs_.push_back({a, b, interiorSide[a] * (depth > 0 ? 1 : -1)});
          }
        }
        if (h.opp().is_boundary() || cut.isCut(h.edge().idx())) continue;
        auto g = h.opp().face();
        if (seen[g.idx()] == a) continue;
        seen[g.idx()] = a;
        bool inside = false;
        for (auto v : g.vertices()) inside = inside || (mesh.point(v) - center).norm() <= radius;
        if (inside) queue.push_back(g.idx());
      }
    }
  }
}

BoundarySeparationResult BoundarySeparation::separations(const BoundarySeparationMaps& maps) {
  BoundarySeparationResult result;
  const Eigen::VectorXd& x = *maps.rounded;
  const Eigen::VectorXd& first = *maps.firstRelaxed;
  const bool haveRelaxed = maps.relaxed && maps.relaxed->size() == x.size();
  for (const Pair& pair : pairs_) {
    const Edge& a = edges_[pair.a];
    const Edge& b = edges_[pair.b];
    const int c = a.across, along = 1 - c;
    const int va = a.from + c, vb = b.from + c;
    if ((x[vb] - x[va]) * pair.sign >= options_.minimumStep) continue;
    // Collapsed only where the two edges overlap along the iso-line (closed intervals:
    // a hole collapsed to a point still counts).
    const double lo = std::max(std::min(x[a.from + along], x[a.to + along]), std::min(x[b.from + along], x[b.to + along]));
    const double hi = std::min(std::max(x[a.from + along], x[a.to + along]), std::max(x[b.from + along], x[b.to + along]));
    if (lo > hi) continue;
    ++result.collapsedPairs;
    // The step: the relaxed map's offset where it agrees (it may fold at a small hole).
    const double offset = first[vb] - first[va];
    if (offset * pair.sign <= 0) ++result.disagreeingPairs;
    if (haveRelaxed && std::fabs(((*maps.relaxed)[vb] - (*maps.relaxed)[va]) - (x[vb] - x[va])) < 1e-6) {
      ++result.impliedPairs;
      continue;
    }
    if (!groups_.unite(size_t(va), size_t(vb))) {
      ++result.impliedPairs;
      continue;
    }
    const double step = pair.sign * std::max(1.0, offset * pair.sign > 0 ? std::round(std::fabs(offset)) : 1.0);
    result.rows.push_back(LinearConstraint{{{vb, 1.0}, {va, -1.0}}, -step});
  }
  return result;
}

}  // namespace quadcage
