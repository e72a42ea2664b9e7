#include "comb/FeatureLoop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "edit/SurfacePaths.h"

namespace quadcage {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kNotFixed = std::numeric_limits<int>::min();

// Faces reachable from `seed` without crossing a loop edge (or a mesh boundary).
std::vector<char> floodSide(const TriMesh& mesh, int seed, const std::vector<char>& loopEdge) {
  std::vector<char> side(mesh.n_faces(), 0);
  std::vector<int> stack{seed};
  side[seed] = 1;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      if (loopEdge[h.edge().idx()] || h.opp().is_boundary()) continue;
      const int g = h.opp().face().idx();
      if (!side[g]) side[g] = 1, stack.push_back(g);
    }
  }
  return side;
}

// x minus the nearest multiple of pi/2: in [-pi/4, pi/4].
double offAxis(double x) { return x - M_PI_2 * std::round(x / M_PI_2); }

Vec3 point(const TriMesh& mesh, int v) { return mesh.point(mesh.vertex_handle(static_cast<unsigned>(v))); }

}  // namespace

LoopInterior loopInterior(const TriMesh& mesh, const FeatureLinePath& path) {
  LoopInterior d;
  const size_t n = path.vertices.size();
  if (!path.closed || n < 3 || path.edges.size() != n) {
    d.why = "the line is not a loop";
    return d;
  }
  std::vector<char> onLoop(mesh.n_vertices(), 0), loopEdge(mesh.n_edges(), 0);
  for (int v : path.vertices) {
    if (onLoop[v]) {
      d.why = "the loop passes vertex " + std::to_string(v) + " twice";
      return d;
    }
    onLoop[v] = 1;
  }
  for (int e : path.edges) loopEdge[e] = 1;
  auto h = mesh.find_halfedge(mesh.vertex_handle(static_cast<unsigned>(path.vertices[0])),
                              mesh.vertex_handle(static_cast<unsigned>(path.vertices[1])));
  if (!h.is_valid() || mesh.is_boundary(h) || mesh.is_boundary(mesh.opposite_halfedge_handle(h))) {
    d.why = "the loop runs along the mesh boundary";
    return d;
  }
  const int leftSeed = mesh.face_handle(h).idx(), rightSeed = mesh.opposite_face_handle(h).idx();
  const std::vector<char> left = floodSide(mesh, leftSeed, loopEdge);
  if (left[rightSeed]) {
    d.why = "the loop does not split the surface in two (both sides are connected)";
    return d;
  }
  const std::vector<char> right = floodSide(mesh, rightSeed, loopEdge);
  const auto leftCount = std::count(left.begin(), left.end(), 1), rightCount = std::count(right.begin(), right.end(), 1);
  d.onLeft = leftCount <= rightCount;
  const std::vector<char>& side = d.onLeft ? left : right;
  std::set<int> vertices, edges;
  for (int f = 0; f < static_cast<int>(mesh.n_faces()); ++f) {
    if (!side[f]) continue;
    d.faces.push_back(f);
    for (auto g : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      edges.insert(g.edge().idx());
      if (!onLoop[g.to().idx()]) vertices.insert(g.to().idx());
    }
  }
  d.vertices.assign(vertices.begin(), vertices.end());
  for (int v : d.vertices)
    if (mesh.is_boundary(mesh.vertex_handle(static_cast<unsigned>(v)))) {
      d.why = "the loop's interior reaches the mesh boundary (vertex " + std::to_string(v) + ")";
      return d;
    }
  d.euler = static_cast<int>(d.vertices.size() + n) - static_cast<int>(edges.size()) + static_cast<int>(d.faces.size());
  d.valid = true;
  return d;
}

std::vector<int> loopCornerQuarters(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                                    const LoopInterior& interior, const std::vector<double>& theta) {
  const int n = static_cast<int>(path.vertices.size());
  std::vector<char> inside(mesh.n_faces(), 0);
  for (int f : interior.faces) inside[f] = 1;
  // The face of D along the path edge a -> b, and how far the field there is off the ray
  // from `from` (a or b) along the edge (field minus ray, counter-clockwise).
  auto sideFace = [&](int a, int b) {
    auto h = mesh.find_halfedge(mesh.vertex_handle(static_cast<unsigned>(a)), mesh.vertex_handle(static_cast<unsigned>(b)));
    return (interior.onLeft ? mesh.face_handle(h) : mesh.opposite_face_handle(h)).idx();
  };
  auto fieldOffRay = [&](int f, int from, int to) {
    return offAxis(theta[f] - angleInFace(geometry.frames[f], point(mesh, to) - point(mesh, from)));
  };
  std::vector<int> quarters(n, 2);
  for (int i = 0; i < n; ++i) {
    const int v = path.vertices[i], prev = path.vertices[(i + n - 1) % n], next = path.vertices[(i + 1) % n];
    double angle = 0;  // of D's faces at v
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).incoming_halfedges()) {
      if (h.is_boundary() || !inside[h.face().idx()]) continue;
      const Vec3 a = mesh.point(h.from()) - mesh.point(h.to()), b = mesh.point(h.next().to()) - mesh.point(h.to());
      angle += std::atan2(cross(a, b).norm(), dot(a, b));
    }
    const double offOut = fieldOffRay(sideFace(v, next), v, next);
    const double offIn = fieldOffRay(sideFace(prev, v), v, prev);
    // Counter-clockwise through D: from the outgoing ray to the incoming one when D is
    // on the left, else the other way; the field's turn across D's fan is the least
    // one, so the map's corner is the nearest multiple of pi/2 to
    // angle + (field off the last ray) - (field off the first ray).
    const double turn = interior.onLeft ? angle + offIn - offOut : angle + offOut - offIn;
    quarters[i] = static_cast<int>(std::lround(turn / M_PI_2));
  }
  return quarters;
}

int loopInteriorIndex4(const LoopInterior& interior, const std::vector<int>& cornerQuarters) {
  int sum = 4 * interior.euler;
  for (int q : cornerQuarters) sum -= 2 - q;
  return sum;
}

int fixedVertexIndex4(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<double>& theta, int v) {
  int sum = 0;
  for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges()) {
    const auto e = h.edge();
    const int f = e.h0().face().idx(), g = e.h1().face().idx();
    sum += acrossSign(h) * static_cast<int>(std::lround((theta[g] - theta[f] - geometry.kappa[e.idx()]) / M_PI_2));
  }
  return geometry.baseIndex4[v] - sum;
}

namespace {

// The cones' charges (4 * index each): |index4| quarters, or for Merged as many +-1/2
// as fit in index4 and a quarter for the odd rest (empty for an index of +-1/4).
std::vector<int> coneCharges(int index4, LoopPlacement placement) {
  const int sign = index4 > 0 ? 1 : -1, pieces = std::abs(index4);
  if (placement != LoopPlacement::Merged) return std::vector<int>(pieces, sign);
  if (pieces < 2) return {};
  std::vector<int> charges(pieces / 2, 2 * sign);
  if (pieces % 2) charges.push_back(sign);
  return charges;
}

// `count` free vertices on a circle around `deepest` of radius rho / (1 + 2 sin(pi / k)):
// as far from each other (2 r sin(pi / k)) as from the loop (rho - r). For four the
// circle's points are on the field's diagonals at the centre (the corners of the grid
// square the concentric loops go around).
std::vector<int> circlePlacement(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<double>& theta,
                                 const std::vector<int>& free, int deepest, double rho, int count) {
  if (count == 1) return {deepest};
  std::vector<int> chosen;
  const double radius = rho / (1 + 2 * std::sin(M_PI / count));
  auto c = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(deepest)), mesh);
  Vec3 normal(0, 0, 0);
  for (auto f : c.faces()) normal += geometry.frames[f.idx()].n;
  normal.normalize();
  const int f0 = c.faces().begin()->idx();
  Vec3 t = directionInFace(geometry.frames[f0], theta[f0]);
  t = (t - dot(t, normal) * normal).normalized();
  const Vec3 b = cross(normal, t);
  for (int j = 0; j < count; ++j) {
    const double a = M_PI / count + 2 * M_PI * j / count;
    const Vec3 goal = mesh.point(c) + radius * (std::cos(a) * t + std::sin(a) * b);
    int best = -1;
    for (int v : free) {
      if (std::find(chosen.begin(), chosen.end(), v) != chosen.end()) continue;
      if (best < 0 || (point(mesh, v) - goal).sqrnorm() < (point(mesh, best) - goal).sqrnorm()) best = v;
    }
    chosen.push_back(best);
  }
  return chosen;
}

// Farthest-point ascent from `cones`: each cone in turn moves to the free vertex that
// maximises its least distance to the loop and to the other cones, until no cone moves
// (a few sweeps; the lowest vertex on a tie, so the result is deterministic).
std::vector<int> spreadPlacement(const TriMesh& mesh, const std::vector<double>& toLoop, const std::vector<int>& free,
                                 std::vector<int> cones, double bound) {
  for (int sweep = 0; sweep < 6; ++sweep) {
    bool moved = false;
    for (size_t i = 0; i < cones.size(); ++i) {
      std::vector<std::vector<double>> others;
      for (size_t j = 0; j < cones.size(); ++j)
        if (j != i) others.push_back(edgeDistances(mesh, cones[j], bound));
      auto clearance = [&](int v) {
        double c = toLoop[v];
        for (const auto& d : others) c = std::min(c, d[v]);
        return c;
      };
      int best = cones[i];
      double bestClearance = clearance(best);
      for (int v : free) {
        const double c = clearance(v);
        if (c > bestClearance || (c == bestClearance && v < best)) best = v, bestClearance = c;
      }
      if (best != cones[i]) cones[i] = best, moved = true;
    }
    if (!moved) break;
  }
  return cones;
}

// The free vertex nearest the area-weighted centroid of D's faces.
int centroidVertex(const TriMesh& mesh, const SurfaceGeometry& geometry, const LoopInterior& d,
                   const std::vector<int>& free) {
  Vec3 c(0, 0, 0);
  double area = 0;
  for (int f : d.faces) {
    c += mesh.calc_face_centroid(mesh.face_handle(static_cast<unsigned>(f))) * geometry.frames[f].area;
    area += geometry.frames[f].area;
  }
  c /= area;
  int best = free.front();
  for (int v : free)
    if ((point(mesh, v) - c).sqrnorm() < (point(mesh, best) - c).sqrnorm()) best = v;
  return best;
}

}  // namespace

LoopTargets loopIndexTargets(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                             const std::vector<double>& theta, const LoopTargetOptions& options) {
  LoopTargets r;
  r.placement = options.placement;
  r.interior = loopInterior(mesh, path);
  if (!r.interior.valid) {
    r.message = r.interior.why;
    return r;
  }
  const LoopInterior& d = r.interior;
  r.cornerQuarters = loopCornerQuarters(mesh, geometry, path, d, theta);
  r.index4 = loopInteriorIndex4(d, r.cornerQuarters);
  const double h = options.edgeLength;
  const double band = (options.band > 0 ? options.band : h) * (options.placement == LoopPlacement::Inset ? 1.5 : 1.0);
  r.band = band;
  const std::vector<double> toLoop = edgeDistances(mesh, path.vertices, kInfinity);
  // The index of every vertex (D or band) whose faces are all fixed: known already.
  std::vector<int> fixed4(mesh.n_vertices(), kNotFixed);
  if (options.fixedFaces)
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
      if (!(toLoop[v] <= band) && !std::binary_search(d.vertices.begin(), d.vertices.end(), v)) continue;
      if (geometry.boundaryVertex[v]) continue;
      bool all = true;
      for (auto f : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).faces())
        all = all && (*options.fixedFaces)[f.idx()];
      if (!all) continue;
      fixed4[v] = fixedVertexIndex4(mesh, geometry, theta, v);
      if (fixed4[v] != 0) r.fixedSingular.push_back(v);
    }
  std::vector<int> free;  // interior vertices beyond the band: where cones may go
  int deepest = -1;
  for (int v : d.vertices) {
    if (fixed4[v] != kNotFixed) {
      r.fixedIndex4 += fixed4[v];
      continue;
    }
    if (toLoop[v] > band) free.push_back(v);
    if (deepest < 0 || toLoop[v] > toLoop[deepest]) deepest = v;
  }
  const int cone4 = r.index4 - r.fixedIndex4;  // what the cones carry
  const std::vector<int> charges = coneCharges(cone4, options.placement);
  const int cones = static_cast<int>(charges.size());
  std::ostringstream msg;
  if (cone4 != 0 && cones == 0) {
    r.message = "an index of " + quarterIndexString(cone4) + " is one quarter: nothing to merge";
    return r;
  }
  if (cones > 0 && static_cast<int>(free.size()) < cones) {
    msg << "the loop is too small: its interior needs index " << quarterIndexString(cone4) << " (" << cones
        << " singularities";
    if (options.placement != LoopPlacement::Merged) msg << " of " << (cone4 > 0 ? "+" : "-") << "1/4";
    msg << ") farther than " << band << " from the line, and has " << free.size() << " such vertices";
    r.message = msg.str();
    return r;
  }
  const double rho = deepest >= 0 ? toLoop[deepest] : 0.0;  // no free vertex: no cone either (refused above)
  if (cones > 0) {
    if (options.placement == LoopPlacement::Circle)
      r.singularVertices = circlePlacement(mesh, geometry, theta, free, deepest, rho, cones);
    else if (cones == 1)
      r.singularVertices = {centroidVertex(mesh, geometry, d, free)};
    else
      r.singularVertices = spreadPlacement(mesh, toLoop, free, circlePlacement(mesh, geometry, theta, free, deepest, rho, cones),
                                           4 * rho + h);
    r.singularIndex4 = charges;
  }
  r.spacing = kInfinity;
  for (size_t i = 0; i < r.singularVertices.size(); ++i) {
    const int v = r.singularVertices[i];
    r.spacing = std::min(r.spacing, toLoop[v]);
    const std::vector<double> from = edgeDistances(mesh, v, rho * 4 + h);
    for (size_t j = i + 1; j < r.singularVertices.size(); ++j) r.spacing = std::min(r.spacing, from[r.singularVertices[j]]);
  }
  for (int v : d.vertices) {
    const auto at = std::find(r.singularVertices.begin(), r.singularVertices.end(), v);
    const int other = fixed4[v] != kNotFixed ? fixed4[v] : 0;
    r.targets.push_back({v, at == r.singularVertices.end() ? other : r.singularIndex4[at - r.singularVertices.begin()]});
  }
  std::vector<char> inside(mesh.n_vertices(), 0);
  for (int v : d.vertices) inside[v] = 1;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (inside[v] || !(toLoop[v] <= band) || geometry.boundaryVertex[v]) continue;
    r.targets.push_back({v, fixed4[v] != kNotFixed ? fixed4[v] : 0});
    ++r.bandVertices;
  }
  std::sort(r.targets.begin(), r.targets.end(), [](const IndexTarget& a, const IndexTarget& b) { return a.vertex < b.vertex; });
  r.valid = true;
  msg << "loop interior: " << d.faces.size() << " faces, chi " << d.euler << ", index " << quarterIndexString(r.index4);
  if (cones > 0) {
    msg << " as";
    for (size_t i = 0; i < charges.size(); ++i) msg << (i ? " " : " ") << (charges[i] > 0 ? "+" : "") << quarterIndexString(charges[i]);
    msg << " (" << toString(options.placement) << ", spacing " << r.spacing / h << " edge lengths)";
  }
  msg << "; no singularity within " << band / h << " edge lengths of the line (" << r.bandVertices << " vertices)";
  if (!r.fixedSingular.empty()) {
    msg << " but at";
    for (int v : r.fixedSingular) msg << " " << v << " (" << quarterIndexString(fixed4[v]) << ")";
    msg << ", whose faces all have fixed directions";
    if (r.fixedIndex4 != 0) msg << " (" << quarterIndexString(r.fixedIndex4) << " of the interior's index)";
  }
  r.message = msg.str();
  return r;
}

LoopPlacements::LoopPlacements(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                               const std::vector<double>& theta, const LoopTargetOptions& options)
    : mesh_(mesh), geometry_(geometry), path_(path), theta_(theta), options_(options) {
  options_.placement = LoopPlacement::Circle;
  circle_ = loopIndexTargets(mesh, geometry, path, theta, options_);
}

bool LoopPlacements::next(LoopTargets& out) {
  auto cones = [](const LoopTargets& x) {
    std::vector<std::pair<int, int>> c;
    for (size_t i = 0; i < x.singularVertices.size(); ++i) c.push_back({x.singularVertices[i], x.singularIndex4[i]});
    std::sort(c.begin(), c.end());
    return c;
  };
  // No cone to place: the circle's targets are the one placement, whatever the list.
  const bool noCone = circle_.valid && circle_.singularVertices.empty();
  const std::vector<LoopPlacement>& order = options_.tryOrder;
  while (kind_ < (noCone ? 1 : order.size())) {
    const LoopPlacement p = noCone ? LoopPlacement::Circle : order[kind_];
    ++kind_;
    LoopTargets t;
    if (p == LoopPlacement::Circle) {
      t = circle_;
    } else {
      LoopTargetOptions o = options_;
      o.placement = p;
      t = loopIndexTargets(mesh_, geometry_, path_, theta_, o);
    }
    if (!t.valid) continue;
    const bool seen = std::any_of(given_.begin(), given_.end(),
                                  [&](const LoopTargets& e) { return cones(e) == cones(t) && e.band == t.band; });
    if (seen) continue;
    LoopTargets key;
    key.singularVertices = t.singularVertices, key.singularIndex4 = t.singularIndex4, key.band = t.band;
    given_.push_back(std::move(key));
    out = std::move(t);
    return true;
  }
  return false;
}

std::vector<LoopTargets> loopTargetAlternatives(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                const FeatureLinePath& path, const std::vector<double>& theta,
                                                const LoopTargetOptions& options, LoopTargets* refusal) {
  LoopPlacements placements(mesh, geometry, path, theta, options);
  if (refusal) *refusal = placements.circle();
  std::vector<LoopTargets> result;
  LoopTargets t;
  while (placements.next(t)) result.push_back(std::move(t));
  return result;
}

}  // namespace quadcage
