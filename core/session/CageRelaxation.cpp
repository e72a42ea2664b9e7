#include "session/CageRelaxation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <tuple>

#include "bake/SurfaceProjector.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDegrees = 180.0 / M_PI;

bool keyLess(const CageVertexKey& a, const CageVertexKey& b) {
  return std::make_tuple(static_cast<int>(a.kind), a.element, a.u, a.v) <
         std::make_tuple(static_cast<int>(b.kind), b.element, b.u, b.v);
}

struct QuadScore {
  double score = 0;  // smallest of angle, 180 - angle, 90 x scaled Jacobian over the corners (degrees)
  bool nearDegenerate = false;
};

// Corners in the given (counter-clockwise) order; the same formulas as QuadMeshQuality.
QuadScore scoreQuad(const std::array<Vec3, 4>& p, double degenerateAngle) {
  Vec3 n(0, 0, 0);
  for (int k = 0; k < 4; ++k) {
    const Vec3 &a = p[k], &b = p[(k + 1) % 4];
    n += Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
  }
  const double nl = n.norm();
  if (nl > 0) n /= nl;
  QuadScore s;
  s.score = 180;
  for (int k = 0; k < 4; ++k) {
    const Vec3 e1 = p[(k + 1) % 4] - p[k], e2 = p[(k + 3) % 4] - p[k];
    const double l1 = e1.norm(), l2 = e2.norm();
    const double angle = l1 > 0 && l2 > 0 ? std::atan2(cross(e1, e2).norm(), dot(e1, e2)) * kDegrees : 0.0;
    const double jacobian = l1 > 0 && l2 > 0 && nl > 0 ? dot(cross(e1, e2), n) / (l1 * l2) : 0.0;
    s.nearDegenerate = s.nearDegenerate || angle < degenerateAngle || angle > 180 - degenerateAngle;
    s.score = std::min({s.score, angle, 180 - angle, 90 * jacobian});
  }
  return s;
}

Vec3 closestOnSegment(const Vec3& a, const Vec3& b, const Vec3& q) {
  const Vec3 d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

enum class Role { Free, Slide, Fixed };

class Relaxer {
 public:
  Relaxer(const TriMesh& surface, PolyMesh& quads, const std::vector<CageVertexKey>& keys,
          const std::vector<char>& onBoundary, const CageRelaxationOptions& options)
      : surface_(surface), quads_(quads), keys_(keys), onBoundary_(onBoundary), options_(options) {
    fine_ = std::max(options.fineAngle, options.degenerateAngle);
    const int nv = static_cast<int>(quads.n_vertices());
    pos_.reserve(nv);
    for (auto v : quads.vertices()) pos_.push_back(quads.point(v));
    // Key order (ties, which a valid cage does not have: by position).
    order_.resize(nv);
    for (int v = 0; v < nv; ++v) order_[v] = v;
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      if (keys_[a] == keys_[b]) return std::memcmp(&pos_[a], &pos_[b], sizeof(Vec3)) < 0;
      return keyLess(keys_[a], keys_[b]);
    });
    rank_.resize(nv);
    for (int k = 0; k < nv; ++k) rank_[order_[k]] = k;
    // Faces with their corners from the lowest-ranked one (sums in that order).
    const int nf = static_cast<int>(quads.n_faces());
    corners_.resize(nf);
    isQuad_.assign(nf, 0);
    for (auto f : quads.faces()) {
      std::vector<int> c;
      for (auto v : f.vertices()) c.push_back(v.idx());
      if (c.size() != 4) continue;
      isQuad_[f.idx()] = 1;
      auto lowest = std::min_element(c.begin(), c.end(), [&](int a, int b) { return rank_[a] < rank_[b]; });
      std::rotate(c.begin(), lowest, c.end());
      std::copy(c.begin(), c.end(), corners_[f.idx()].begin());
    }
  }

  CageRelaxationResult run() {
    CageRelaxationResult result;
    std::vector<int> degenerate = nearDegenerateFaces();
    result.nearDegenerateBefore = result.nearDegenerateAfter = static_cast<int>(degenerate.size());
    if (degenerate.empty()) return result;
    result.ran = true;
    const std::vector<Vec3> grid = pos_;
    if (options_.projector) {
      projector_ = &options_.projector->of(surface_);
    } else {
      ownProjector_ = std::make_unique<SurfaceProjector>(surface_);
      projector_ = ownProjector_.get();
    }
    if (projector_->empty()) return result;
    int rings = 1;
    for (int round = 0; round < options_.rounds && !degenerate.empty(); ++round) {
      std::vector<int> active = activeVertices(degenerate, rings);
      std::vector<char> activeFace(quads_.n_faces(), 0);
      std::vector<int> activeFaces;
      for (int v : active) {
        if (role(v) == Role::Fixed) ++result.fixedVertices;
        else if (role(v) == Role::Slide) ++result.slidingVertices;
        for (int f : facesAround(v))
          if (!activeFace[f]) activeFace[f] = 1, activeFaces.push_back(f);
      }
      result.activeVertices += static_cast<int>(active.size());
      std::sort(activeFaces.begin(), activeFaces.end(), [&](int a, int b) { return faceLess(a, b); });
      allowance_ = 0;
      for (int f : activeFaces) allowance_ = std::max(allowance_, deviation(f, -1, Vec3()));
      result.largestDeviationBefore = std::max(result.largestDeviationBefore, allowance_);
      // Round-off of the closest points on a flat cage (its own deviation 0).
      allowance_ = std::max(allowance_, 1e-9 * projector_->boundingBoxDiagonal());
      int moves = 0;
      for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
        int moved = 0;
        for (int v : active) moved += relaxVertex(v);
        moves += moved;
        if (moved == 0) break;
      }
      result.acceptedMoves += moves;
      double after = 0;
      for (int f : activeFaces) after = std::max(after, deviation(f, -1, Vec3()));
      result.largestDeviationAfter = std::max(result.largestDeviationAfter, after);
      const size_t left = degenerate.size();
      if (moves > 0) degenerate = nearDegenerateFaces();
      if (degenerate.size() >= left) {
        if (rings >= options_.maxRings) break;
        ++rings;
      }
    }
    result.nearDegenerateAfter = static_cast<int>(nearDegenerateFaces().size());
    if (result.acceptedMoves == 0) result.largestDeviationAfter = result.largestDeviationBefore;
    for (auto v : quads_.vertices()) {
      const int i = v.idx();
      if (std::memcmp(&pos_[i], &grid[i], sizeof(Vec3)) == 0) continue;
      result.movedVertices.push_back(i);
      result.gridPositions.push_back({grid[i][0], grid[i][1], grid[i][2]});
      quads_.set_point(v, pos_[i]);
    }
    return result;
  }

 private:
  const TriMesh& surface_;
  PolyMesh& quads_;
  const std::vector<CageVertexKey>& keys_;
  const std::vector<char>& onBoundary_;
  const CageRelaxationOptions& options_;
  double fine_ = 30;
  std::vector<Vec3> pos_;
  std::vector<int> order_, rank_;
  std::vector<std::array<int, 4>> corners_;
  std::vector<char> isQuad_;
  std::unique_ptr<SurfaceProjector> ownProjector_;
  const SurfaceProjector* projector_ = nullptr;
  double allowance_ = 0;
  // Per cage vertex, computed when first asked.
  std::vector<std::vector<int>> facesAround_;
  std::vector<char> facesKnown_;
  std::vector<signed char> role_;
  std::vector<int> segment_;             // Slide: the mesh edge it lies on
  mutable std::vector<signed char> chainDegree_;  // per mesh vertex: chainDegree (-1: not yet)

  bool faceLess(int a, int b) const {
    for (int k = 0; k < 4; ++k)
      if (corners_[a][k] != corners_[b][k]) return rank_[corners_[a][k]] < rank_[corners_[b][k]];
    return false;
  }

  std::vector<int> nearDegenerateFaces() const {
    std::vector<int> faces;
    for (int f = 0; f < static_cast<int>(corners_.size()); ++f)
      if (isQuad_[f] && score(f, -1, Vec3()).nearDegenerate) faces.push_back(f);
    return faces;
  }

  QuadScore score(int f, int moved, const Vec3& at) const {
    std::array<Vec3, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = corners_[f][k] == moved ? at : pos_[corners_[f][k]];
    return scoreQuad(p, options_.degenerateAngle);
  }

  // Largest distance to the surface over the quad's centre and edge midpoints.
  double deviation(int f, int moved, const Vec3& at) const {
    std::array<Vec3, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = corners_[f][k] == moved ? at : pos_[corners_[f][k]];
    double d = projector_->closest(0.25 * (p[0] + p[1] + p[2] + p[3])).squaredDistance;
    for (int k = 0; k < 4; ++k) d = std::max(d, projector_->closest(0.5 * (p[k] + p[(k + 1) % 4])).squaredDistance);
    return std::sqrt(d);
  }

  // The quads at v, ordered by the rank of the corner after v (independent of numbering).
  const std::vector<int>& facesAround(int v) {
    if (facesKnown_.empty()) facesKnown_.assign(pos_.size(), 0), facesAround_.resize(pos_.size());
    if (!facesKnown_[v]) {
      facesKnown_[v] = 1;
      auto& list = facesAround_[v];
      for (auto f : quads_.vf_range(quads_.vertex_handle(static_cast<unsigned>(v))))
        if (isQuad_[f.idx()]) list.push_back(f.idx());
      std::sort(list.begin(), list.end(), [&](int a, int b) { return rank_[after(a, v)] < rank_[after(b, v)]; });
    }
    return facesAround_[v];
  }

  int cornerIndex(int f, int v) const {
    for (int k = 0; k < 4; ++k)
      if (corners_[f][k] == v) return k;
    return 0;
  }
  int after(int f, int v) const { return corners_[f][(cornerIndex(f, v) + 1) % 4]; }

  bool chainEdge(OpenMesh::SmartEdgeHandle e) const {
    return e.is_boundary() || (!options_.featureEdges.empty() && options_.featureEdges[e.idx()]);
  }
  // Chain edges at a mesh vertex; a vertex where two of them turn by more than
  // cornerAngle counts as a junction (3).
  int chainDegree(OpenMesh::SmartVertexHandle mv) const {
    if (chainDegree_.empty()) chainDegree_.assign(surface_.n_vertices(), -1);
    signed char& d = chainDegree_[mv.idx()];
    if (d < 0) {
      int n = 0;
      std::array<Vec3, 2> away;
      for (auto e : mv.edges())
        if (chainEdge(e)) {
          if (n < 2) away[n] = surface_.point(e.v0() == mv ? e.v1() : e.v0()) - surface_.point(mv);
          ++n;
        }
      if (n == 2) {
        const double l = away[0].norm() * away[1].norm();
        const double turn = l > 0 ? 180 - std::acos(std::clamp(dot(away[0], away[1]) / l, -1.0, 1.0)) * kDegrees : 180;
        if (turn > options_.cornerAngle) n = 3;
      }
      d = static_cast<signed char>(std::min(n, 100));
    }
    return d;
  }

  Role role(int v) {
    if (role_.empty()) role_.assign(pos_.size(), -1), segment_.assign(pos_.size(), -1);
    if (role_[v] >= 0) return static_cast<Role>(role_[v]);
    Role r = Role::Free;
    const CageVertexKey& key = keys_[v];
    auto vh = quads_.vertex_handle(static_cast<unsigned>(v));
    int quadsAround = 0, facesAt = 0;
    for (auto f : quads_.vf_range(vh)) ++facesAt, quadsAround += isQuad_[f.idx()];
    if (facesAt == 0 || quadsAround != facesAt) r = Role::Fixed;
    else if (key.kind == extract::GridVertexKind::Edge) {
      auto e = extractionHalfedge(surface_, key.element).edge();
      if (chainEdge(e)) r = Role::Slide, segment_[v] = e.idx();
    } else if (key.kind == extract::GridVertexKind::Vertex) {
      auto mv = OpenMesh::make_smart(surface_.vertex_handle(static_cast<unsigned>(key.element)), surface_);
      const int degree = chainDegree(mv);
      if (degree == 2) {
        r = Role::Slide;
        for (auto e : mv.edges())
          if (chainEdge(e)) {
            segment_[v] = e.idx();
            break;
          }
      } else if (degree != 0) {
        r = Role::Fixed;  // an end, junction or corner of a polyline
      }
    }
    if (r == Role::Free && onBoundary_[v]) r = Role::Fixed;  // on the boundary but on no boundary edge: stay
    role_[v] = static_cast<signed char>(r);
    return r;
  }

  // The closest point to q on the polyline through v's segment: the walk goes along the
  // chain (through mesh vertices with two chain edges) up to 3 x the step length.
  Vec3 slide(int v, const Vec3& q, int& segment) const {
    const double reach = 3 * (q - pos_[v]).norm();
    std::vector<std::pair<int, double>> queue{{segment_[v], 0.0}};
    std::vector<int> seen{segment_[v]};
    Vec3 best = pos_[v];
    double bestDistance = -1;
    for (size_t k = 0; k < queue.size() && k < 256; ++k) {
      auto e = OpenMesh::make_smart(surface_.edge_handle(static_cast<unsigned>(queue[k].first)), surface_);
      const Vec3 &a = surface_.point(e.v0()), &b = surface_.point(e.v1());
      const Vec3 c = closestOnSegment(a, b, q);
      const double d = (c - q).sqrnorm();
      if (bestDistance < 0 || d < bestDistance) bestDistance = d, best = c, segment = e.idx();
      const double walked = queue[k].second + (b - a).norm();
      if (walked > reach) continue;
      for (auto end : {e.v0(), e.v1()}) {
        if (chainDegree(end) != 2) continue;  // a polyline end, junction or corner: not passed
        for (auto g : end.edges())
          if (chainEdge(g) && std::find(seen.begin(), seen.end(), g.idx()) == seen.end()) {
            seen.push_back(g.idx());
            queue.push_back({g.idx(), walked});
          }
      }
    }
    return best;
  }

  // One vertex: the best accepted trial position, if any. Returns whether it moved.
  int relaxVertex(int v) {
    const Role r = role(v);
    if (r == Role::Fixed) return 0;
    const std::vector<int>& faces = facesAround(v);
    if (faces.empty()) return 0;
    std::vector<double> before(faces.size());
    double badness = 0;
    for (size_t k = 0; k < faces.size(); ++k) {
      before[k] = score(faces[k], -1, Vec3()).score;
      badness += std::pow(std::max(0.0, fine_ - before[k]), 2);
    }
    if (badness <= 0) return 0;  // every quad here is fine: nothing to gain
    const Vec3 p = pos_[v];
    // Targets: where the quads would be parallelograms, the mean of the edge neighbours.
    Vec3 parallelogram(0, 0, 0), normal(0, 0, 0);
    std::vector<int> neighbours;
    for (int f : faces) {
      const int k = cornerIndex(f, v);
      const int a = corners_[f][(k + 1) % 4], o = corners_[f][(k + 2) % 4], b = corners_[f][(k + 3) % 4];
      parallelogram += pos_[a] + pos_[b] - pos_[o];
      neighbours.push_back(a);
      neighbours.push_back(b);
      normal += cross(pos_[a] - p, pos_[b] - p);
    }
    parallelogram /= static_cast<double>(faces.size());
    std::sort(neighbours.begin(), neighbours.end(), [&](int a, int b) { return rank_[a] < rank_[b]; });
    neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
    Vec3 mean(0, 0, 0);
    for (int w : neighbours) mean += pos_[w];
    mean /= static_cast<double>(neighbours.size());
    const double nl = normal.norm();
    if (r == Role::Free && !(nl > 0)) return 0;
    if (nl > 0) normal /= nl;

    const double worst = *std::min_element(before.begin(), before.end());
    struct Trial {
      Vec3 at;
      int segment;
      double badness;
      double worst;
    };
    // Kept: no quad worse and less badness. Rescue (a near-degenerate quad here only):
    // the worst quad better, the others kept at or above the degenerate score.
    std::vector<Trial> trials, rescues;
    for (const Vec3& target : {parallelogram, mean})
      for (double step : {1.0, 0.5, 0.25}) {
        Vec3 q = p + step * (target - p);
        int segment = segment_[v];
        if (r == Role::Free) {
          Vec3 d = q - p;
          d -= dot(d, normal) * normal;
          q = projector_->closest(p + d).point;
        } else {
          q = slide(v, q, segment);
        }
        if (std::memcmp(&q, &p, sizeof(Vec3)) == 0) continue;
        double trialBadness = 0, trialWorst = 180;
        bool worse = false, degenerates = false;
        for (size_t k = 0; k < faces.size(); ++k) {
          const double s = score(faces[k], v, q).score;
          worse = worse || s < std::min(before[k], fine_);
          degenerates = degenerates || s < std::min(before[k], options_.degenerateAngle);
          trialBadness += std::pow(std::max(0.0, fine_ - s), 2);
          trialWorst = std::min(trialWorst, s);
        }
        if (!worse && trialBadness < badness * (1 - 1e-9)) trials.push_back({q, segment, trialBadness, trialWorst});
        else if (worst < options_.degenerateAngle && !degenerates && trialWorst > worst + 1e-6)
          rescues.push_back({q, segment, trialBadness, trialWorst});
      }
    std::stable_sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.badness < b.badness; });
    std::stable_sort(rescues.begin(), rescues.end(), [](const Trial& a, const Trial& b) { return a.worst > b.worst; });
    trials.insert(trials.end(), rescues.begin(), rescues.end());
    for (const Trial& t : trials) {
      bool close = true;
      for (int f : faces) close = close && deviation(f, v, t.at) <= allowance_;
      if (!close) continue;
      pos_[v] = t.at;
      if (r == Role::Slide) segment_[v] = t.segment;
      return 1;
    }
    return 0;
  }

  // The corners of the near-degenerate quads and of `rings` rings of quads around
  // those, in key order.
  std::vector<int> activeVertices(const std::vector<int>& degenerate, int rings) {
    std::vector<char> in(pos_.size(), 0);
    std::vector<int> list;
    for (int f : degenerate)
      for (int c : corners_[f])
        if (!in[c]) in[c] = 1, list.push_back(c);
    size_t from = 0;
    for (int ring = 0; ring < rings; ++ring) {
      const size_t to = list.size();
      for (size_t k = from; k < to; ++k)
        for (int f : facesAround(list[k]))
          for (int c : corners_[f])
            if (!in[c]) in[c] = 1, list.push_back(c);
      from = to;
    }
    std::sort(list.begin(), list.end(), [&](int a, int b) { return rank_[a] < rank_[b]; });
    return list;
  }
};

}  // namespace

CageRelaxationResult relaxCage(const TriMesh& surface, PolyMesh& quads, const std::vector<CageVertexKey>& keys,
                               const std::vector<char>& onBoundary, const CageRelaxationOptions& options) {
  const auto t = Clock::now();
  CageRelaxationResult result;
  if (!options.enabled || keys.size() != quads.n_vertices() || onBoundary.size() != quads.n_vertices()) return result;
  if (!options.featureEdges.empty() && options.featureEdges.size() != surface.n_edges()) return result;
  result = Relaxer(surface, quads, keys, onBoundary, options).run();
  result.seconds = std::chrono::duration<double>(Clock::now() - t).count();
  return result;
}

void restoreGridPositions(PolyMesh& quads, const CageRelaxationResult& relaxation) {
  for (size_t k = 0; k < relaxation.movedVertices.size(); ++k) {
    const auto& g = relaxation.gridPositions[k];
    quads.set_point(quads.vertex_handle(static_cast<unsigned>(relaxation.movedVertices[k])), Vec3(g[0], g[1], g[2]));
  }
}

std::vector<CageVertexKey> extractionKeys(const extract::QuadExtractionResult& report) {
  std::vector<CageVertexKey> keys(report.vertexKind.size());
  for (size_t v = 0; v < keys.size(); ++v)
    keys[v] = {report.vertexKind[v], report.vertexElement[v], report.vertexGridUv[v][0], report.vertexGridUv[v][1]};
  return keys;
}

PolyMesh relaxedCagePolyMesh(const TriMesh& surface, const StitchableCage& cage, const CageRelaxationOptions& options,
                             CageRelaxationResult* result) {
  PolyMesh quads = cagePolyMesh(cage);
  std::vector<CageVertexKey> keys;
  std::vector<char> onBoundary;
  for (size_t v = 0; v < cage.key.size(); ++v)
    if (cage.alive[v]) keys.push_back(cage.key[v]), onBoundary.push_back(cage.onBoundary[v]);
  CageRelaxationResult r = relaxCage(surface, quads, keys, onBoundary, options);
  if (result) *result = std::move(r);
  return quads;
}

}  // namespace quadcage
