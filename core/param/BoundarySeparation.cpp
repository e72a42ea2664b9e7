#include "param/BoundarySeparation.h"

#include <algorithm>
#include <cmath>

namespace quadcage {

namespace {

// Per boundary halfedge: half the perimeter of its loop if the loop is shorter than
// `perimeter`, else 0.
std::vector<double> smallLoopRadii(const TriMesh& mesh, double perimeter) {
  std::vector<double> radius(mesh.n_halfedges(), 0.0);
  std::vector<char> seen(mesh.n_halfedges(), 0);
  std::vector<int> loop;
  for (auto hh : mesh.halfedges()) {
    if (!hh.is_boundary() || seen[hh.idx()]) continue;
    loop.clear();
    double length = 0;
    for (auto g = hh; !seen[g.idx()]; g = g.next()) {
      seen[g.idx()] = 1;
      loop.push_back(g.idx());
      length += mesh.calc_edge_length(g);
    }
    if (length < perimeter)
      for (int g : loop) radius[g] = 0.5 * length;
  }
  return radius;
}

}  // namespace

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
  // A small hole can collapse whole, its sides at any angle and distance (the map shrinks
  // it): its edges search a ball holding the whole loop (half its perimeter).
  const std::vector<double> loopRadius = smallLoopRadii(mesh, options.wholeLoopPerimeter * input.edgeLength);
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
    const double ballRadius = std::max(radius, loopRadius[ha.opp().idx()]);
    const size_t conesOfA = cones_.size();
    queue.assign(1, ha.face().idx());
    seen[ha.face().idx()] = a;
    for (size_t q = 0; q < queue.size() && int(q) < options.maxBallFaces; ++q) {
      auto f = OpenMesh::make_smart(mesh.face_handle(unsigned(queue[q])), mesh);
      for (auto h : f.halfedges()) {
        // An interior cone in a's chart: it can round onto a's iso-line.
        if (options.separateCones && input.singular && (*input.singular)[h.to().idx()] && !h.to().is_boundary()) {
          const int cone = 2 * topo.cornerInstance[h.idx()];
          if (std::none_of(cones_.begin() + conesOfA, cones_.end(), [&](const Cone& k) { return k.variable == cone; }))
            cones_.push_back({a, cone, interiorSide[a]});
        }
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
        for (auto v : g.vertices()) inside = inside || (mesh.point(v) - center).norm() <= ballRadius;
        if (inside) queue.push_back(g.idx());
      }
    }
  }
}

bool BoundarySeparation::pairCollapsed(const Pair& pair, const Eigen::VectorXd& x) const {
  const Edge& a = edges_[pair.a];
  const Edge& b = edges_[pair.b];
  const int c = a.across, along = 1 - c;
  if ((x[b.from + c] - x[a.from + c]) * pair.sign >= options_.minimumStep) return false;
  // Collapsed only where the two edges overlap along the iso-line (closed intervals:
  // a hole collapsed to a point still counts).
  const double lo = std::max(std::min(x[a.from + along], x[a.to + along]), std::min(x[b.from + along], x[b.to + along]));
  const double hi = std::min(std::max(x[a.from + along], x[a.to + along]), std::max(x[b.from + along], x[b.to + along]));
  return lo <= hi;
}

bool BoundarySeparation::coneCollapsed(const Cone& cone, const Eigen::VectorXd& x) const {
  const Edge& a = edges_[cone.edge];
  const int c = a.across, along = 1 - c;
  const double offset = x[cone.variable + c] - x[a.from + c];
  // On the iso-line (a cone outside the boundary is a fold, not a collapse), strictly
  // inside the edge's extent (a cone on a boundary vertex's point is a collinear
  // triangle, which the extraction flips away or drops).
  if (offset * cone.side >= options_.minimumStep || std::fabs(offset) >= options_.minimumStep) return false;
  const double t = x[cone.variable + along], eps = 1e-9;
  return t > std::min(x[a.from + along], x[a.to + along]) + eps && t < std::max(x[a.from + along], x[a.to + along]) - eps;
}

BoundarySeparationResult BoundarySeparation::separations(const BoundarySeparationMaps& maps) {
  BoundarySeparationResult result;
  const Eigen::VectorXd& x = *maps.rounded;
  const Eigen::VectorXd& first = *maps.firstRelaxed;
  const bool haveRelaxed = maps.relaxed && maps.relaxed->size() == x.size();
  for (const Pair& pair : pairs_) {
    const int c = edges_[pair.a].across;
    const int va = edges_[pair.a].from + c, vb = edges_[pair.b].from + c;
    if (!pairCollapsed(pair, x)) continue;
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
  // Interior cones on a boundary edge (on its iso-line, within its extent): a grid step
  // inside, the side the cone lies on in the surface.
  for (const Cone& cone : cones_) {
    const Edge& a = edges_[cone.edge];
    const int va = a.from + a.across, vc = cone.variable + a.across;
    if (!coneCollapsed(cone, x)) continue;
    ++result.collapsedCones;
    if (haveRelaxed && std::fabs(((*maps.relaxed)[vc] - (*maps.relaxed)[va]) - (x[vc] - x[va])) < 1e-6) {
      ++result.impliedPairs;
      continue;
    }
    if (!groups_.unite(size_t(va), size_t(vc))) {
      ++result.impliedPairs;
      continue;
    }
    result.coneRows.push_back(LinearConstraint{{{vc, 1.0}, {va, -1.0}}, -double(cone.side)});
  }
  return result;
}

}  // namespace quadcage
