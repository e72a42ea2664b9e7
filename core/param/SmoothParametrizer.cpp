#include "param/SmoothParametrizer.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include <Eigen/SparseCholesky>

#include "cut/DualSpanningTree.h"
#include "solve/SparseCholesky.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

using smooth::HessianMode;
using smooth::Matrix6d;
using smooth::Matrix8d;
using smooth::Vector6d;
using smooth::Vector8d;

struct FaceData {
  std::array<int, 3> instance;   // p0, p1, p2 (face frame order)
  std::array<int, 3> corner;     // halfedge whose to-corner is p0, p1, p2
  smooth::TriangleRest rest;     // in grid units
  std::array<int, 36> slot;      // CSC value index per local (r, c), -1 for the upper triangle
  // Alignment weight of local edge k (corner k -> corner k+1): boundary / feature edges.
  std::array<double, 3> alignWeight{0.0, 0.0, 0.0};
  bool aligned() const { return alignWeight[0] > 0 || alignWeight[1] > 0 || alignWeight[2] > 0; }
};

struct SeamData {
  int edge = -1;
  std::array<int, 4> instance;   // a_i, b_i (face(h0)), a_j, b_j (face(h1)); a = from(h0)
  std::array<int, 64> slot;
  int rotation = 0;              // frozen k: e_j ~ R^k e_i
  double lengthScale = 1;        // factor of the length term (1 / l^4 when normalized)
};

struct SingularInstance {
  int instance = -1;
  double weight = 0;
};

Eigen::Vector2d at(const Eigen::VectorXd& x, int instance) { return x.segment<2>(2 * instance); }

double wrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

double distanceToInteger(double v) { return std::fabs(v - std::round(v)); }

}  // namespace

std::vector<SmoothStage> defaultSmoothSchedule() {
  std::vector<SmoothStage> stages;
  auto add = [&](const char* name, SmoothWeights w, int iterations) {
    SmoothStage s;
    s.name = name;
    s.weights = w;
    s.maxIterations = iterations;
    stages.push_back(s);
  };
  add("plain", SmoothWeights{1, 0, 0, 0, 0, 0}, 100);
  // Seamless weights raised slowly from small values: while the seam terms are weak,
  // SD couples neighbouring seams, so the quarter turns are chosen collectively (a
  // jump straight to weight 1 rounds every cut edge to its nearest quarter turn on its
  // own and leaves ~3x more singular vertices: kitten 106 instead of 34, bob 54 / 21).
  const char* names[] = {"seamless 0.01", "seamless 0.03", "seamless 0.1", "seamless 0.3", "seamless 1",
                         "seamless 3",    "seamless 10",   "seamless 30"};
  double w = 0.01;
  for (const char* name : names) {
    add(name, SmoothWeights{1, w, w, 0, 0, 0}, 200);
    w *= std::sqrt(10.0);
  }
  add("seamless 100", SmoothWeights{1, 100, 100, 0, 0, 0}, 200);
  // Then the translations, ramped the same way (a jump to 10 trades seam angle for
  // translation: torus angle residual 0.3 -> 7 degrees; ramped it ends at 0.01).
  const char* translationNames[] = {"translation 0.1", "translation 0.3", "translation 1", "translation 3",
                                    "translation 10"};
  w = 0.1;
  for (const char* name : translationNames) {
    add(name, SmoothWeights{1, 100, 100, w, 0, 0}, 200);
    w *= std::sqrt(10.0);
  }
  // Singular points towards the grid (the half-shift gauge runs first). Only up to 1:
  // with more cones than the surface needs, heavier weights fight the seams (kitten at
  // 3 and 10: seam angle 0.7 -> 11 degrees); exact placement is the finishing step's.
  const char* singularityNames[] = {"singularity 0.1", "singularity 0.3", "singularity 1"};
  w = 0.1;
  for (const char* name : singularityNames) {
    add(name, SmoothWeights{1, 100, 100, 10, w, 0}, 200);
    w *= std::sqrt(10.0);
  }
  add("tighten", SmoothWeights{1, 1000, 1000, 100, 1, 0}, 200);
  return stages;
}

CutGraph dualTreeComplementCut(const TriMesh& mesh, int seedFace) {
  CutGraph cut;
  cut.edgeKind.assign(mesh.n_edges(), CutKind::None);
  const std::vector<char> inTree = dualSpanningTree(mesh, seedFace);
  for (auto e : mesh.edges()) {
    if (e.is_boundary() || inTree[e.idx()]) continue;
    cut.edgeKind[e.idx()] = CutKind::Disk;
    ++cut.diskCutEdges;
  }
  return cut;
}

struct SmoothParametrizer::Impl {
  const TriMesh& mesh;
  SmoothOptions options;
  double h = 1, s = 1;
  CutGraph cut;
  CutMeshTopology topo;
  std::vector<FaceData> faces;
  std::vector<SeamData> seams;
  std::vector<Eigen::Vector2d> direction;  // per face, unit in the rest frame; NaN: none
  std::vector<std::vector<std::pair<int, int>>> vertexCorners;  // per interior vertex: (face, local corner)
  std::vector<char> boundaryVertex;
  std::vector<SingularInstance> singular;
  std::vector<int> singularVertexList;
  Eigen::VectorXd x;
  int n = 0;

  // Fixed sparsity pattern (lower triangle, dof level) and the factorization.
  Eigen::SparseMatrix<double> H;
  std::vector<int> diagonalSlot;
  // The element Hessians and gradients (reused every iteration) and, per Hessian slot
  // and per variable, where its contributions are (offsets into the flat fh|sh and fg|sg
  // arrays, in face-then-seam order): the sum is gathered per slot, so assembly runs in
  // parallel without races and adds in the same order as a serial scatter would.
  std::vector<Matrix6d> fh;
  std::vector<Matrix8d> sh;
  std::vector<Vector6d> fg;
  std::vector<Vector8d> sg;
  std::vector<int> slotStart, slotSource, varStart, varSource;
  // energyOf(x, current) after the last step, while nothing changed it since.
  bool energyCached = false;
  double cachedEnergy = 0;
  SparseCholesky cholesky;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> simplicial;
  bool analyzed = false;
  // The factor of an earlier iteration, kept as a CG preconditioner (SmoothOptions::
  // maxLaggedIterations): valid, its shift, and how many iterations have reused it.
  bool factorValid = false;
  double factorShift = 0;
  int laggedIterations = 0;
  // After a lagged solve missed its tolerance (the Hessian moves fast, e.g. early in a
  // stage), the next `laggedPause` iterations factor directly; the pause doubles on
  // every miss (at most 8) and ends with the next hit, so wasted CG runs stay rare.
  int laggedPause = 0, laggedPauseLength = 1;

  // Stepping state.
  int stageIndex = 0;
  int iterationInStage = 0;
  bool stageStarted = false;
  SmoothWeights current;
  std::vector<SmoothIteration> history;
  std::vector<SmoothStageSummary> summaries;
  int maxFlipped = 0;
  double minDetSeen = kInf;
  double seconds = 0;

  explicit Impl(const TriMesh& m, const SmoothOptions& o) : mesh(m), options(o) {
    if (options.stages.empty()) options.stages = defaultSmoothSchedule();
    double area = 0;
    for (auto f : mesh.faces()) {
      auto hh = f.halfedge();
      Vec3 p0 = mesh.point(hh.from()), p1 = mesh.point(hh.to()), p2 = mesh.point(hh.next().to());
      area += 0.5 * OpenMesh::cross(p1 - p0, p2 - p0).norm();
    }
    h = options.edgeLength > 0 ? options.edgeLength : std::sqrt(area / std::max(1, options.targetFaces));
    if (!(h > 0)) throw std::invalid_argument("smooth parametrization: the target edge length must be positive");
    s = 1.0 / h;
  }

  // Local rest corners of face f in its frame (ALGORITHMS 1.1), scaled to grid units.
  std::array<Eigen::Vector2d, 3> restCorners(OpenMesh::SmartFaceHandle f) const {
    auto hh = f.halfedge();
    Vec3 p0 = mesh.point(hh.from()), p1 = mesh.point(hh.to()), p2 = mesh.point(hh.next().to());
    Vec3 e1 = p1 - p0;
    double l = e1.norm();
    std::array<Eigen::Vector2d, 3> x;
    x[0] = {0, 0};
    if (l <= 0) {
      x[1] = x[2] = {0, 0};
      return x;
    }
    e1 /= l;
    Vec3 nrm = OpenMesh::cross(p1 - p0, p2 - p0);
    double nl = nrm.norm();
    Vec3 e2 = nl > 0 ? OpenMesh::cross(nrm / nl, e1) : Vec3(0, 0, 0);
    x[1] = {s * l, 0};
    x[2] = {s * OpenMesh::dot(p2 - p0, e1), s * OpenMesh::dot(p2 - p0, e2)};
    return x;
  }

  void setupTopology(const CutGraph& c) {
    if (!options.featureEdges.empty() && options.featureEdges.size() != mesh.n_edges())
      throw std::invalid_argument("smooth parametrization: one feature flag per edge expected");
    cut = c;
    topo = cutMeshTopology(mesh, cut);
    n = 2 * topo.instances;
    faces.resize(mesh.n_faces());
    for (auto f : mesh.faces()) {
      FaceData& fd = faces[f.idx()];
      auto hh = f.halfedge();
      fd.corner = {hh.prev().idx(), hh.idx(), hh.next().idx()};
      for (int i = 0; i < 3; ++i) fd.instance[i] = topo.cornerInstance[fd.corner[i]];
      auto rc = restCorners(f);
      fd.rest = smooth::makeTriangleRest(rc[0], rc[1], rc[2]);
      // Local edge k runs corner k -> k+1: halfedges hh, next(hh), prev(hh).
      const OpenMesh::SmartHalfedgeHandle sides[3] = {hh, hh.next(), hh.prev()};
      for (int k = 0; k < 3; ++k) {
        auto e = sides[k].edge();
        const bool boundary = e.is_boundary() && options.alignBoundary;
        const bool feature = static_cast<size_t>(e.idx()) < options.featureEdges.size() && options.featureEdges[e.idx()];
        if (!boundary && !feature) continue;
        const double l = s * (mesh.point(sides[k].to()) - mesh.point(sides[k].from())).norm();
        fd.alignWeight[k] = options.alignmentWeight * l / (e.is_boundary() ? 1.0 : 2.0);
      }
    }
    seams.clear();
    for (auto e : mesh.edges()) {
      if (e.is_boundary() || !cut.isCut(e.idx())) continue;
      auto h0 = e.h0(), h1 = e.h1();
      SeamData sd;
      sd.edge = e.idx();
      // a = from(h0) = to(h1); b = to(h0) = to(prev(h1)).
      sd.instance = {topo.cornerInstance[h0.prev().idx()], topo.cornerInstance[h0.idx()],
                     topo.cornerInstance[h1.idx()], topo.cornerInstance[h1.prev().idx()]};
      const double l = s * (mesh.point(h0.to()) - mesh.point(h0.from())).norm();
      sd.lengthScale = options.normalizeLength && l > 0 ? 1.0 / (l * l * l * l) : 1.0;
      seams.push_back(sd);
    }
    boundaryVertex.assign(mesh.n_vertices(), 0);
    for (auto v : mesh.vertices()) boundaryVertex[v.idx()] = v.is_boundary() ? 1 : 0;
    vertexCorners.assign(mesh.n_vertices(), {});
    for (auto f : mesh.faces()) {
      auto hh = f.halfedge();
      int vid[3] = {hh.from().idx(), hh.to().idx(), hh.next().to().idx()};
      for (int i = 0; i < 3; ++i) vertexCorners[vid[i]].push_back({f.idx(), i});
    }
    setDirections(options.directionAngle);
    buildPattern();
  }

  void setDirections(const std::vector<double>& angles) {
    energyCached = false;
    options.directionAngle = angles;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    direction.assign(mesh.n_faces(), Eigen::Vector2d(nan, nan));
    if (angles.empty()) return;
    for (size_t f = 0; f < mesh.n_faces() && f < angles.size(); ++f)
      if (std::isfinite(angles[f])) direction[f] = {std::cos(angles[f]), std::sin(angles[f])};
  }

  void buildPattern() {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(21 * faces.size() + 36 * seams.size() + n);
    auto addBlock = [&](const int* inst, int count) {
      for (int a = 0; a < 2 * count; ++a)
        for (int b = 0; b < 2 * count; ++b) {
          int r = 2 * inst[a / 2] + a % 2, c = 2 * inst[b / 2] + b % 2;
          if (r >= c) triplets.emplace_back(r, c, 0.0);
        }
    };
    for (const FaceData& f : faces) addBlock(f.instance.data(), 3);
    for (const SeamData& sd : seams) addBlock(sd.instance.data(), 4);
    for (int i = 0; i < n; ++i) triplets.emplace_back(i, i, 0.0);
    H.resize(n, n);
    H.setFromTriplets(triplets.begin(), triplets.end());
    H.makeCompressed();
    auto slotOf = [&](int r, int c) {
      const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[c];
      const int* end = H.innerIndexPtr() + H.outerIndexPtr()[c + 1];
      const int* it = std::lower_bound(begin, end, r);
      if (it == end || *it != r) throw std::logic_error("smooth parametrization: pattern lookup failed");
      return static_cast<int>(it - H.innerIndexPtr());
    };
    auto fill = [&](const int* inst, int count, int* slot) {
      const int m = 2 * count;
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b) {
          int r = 2 * inst[a / 2] + a % 2, c = 2 * inst[b / 2] + b % 2;
          slot[a * m + b] = r >= c ? slotOf(r, c) : -1;
        }
    };
    for (FaceData& f : faces) fill(f.instance.data(), 3, f.slot.data());
    for (SeamData& sd : seams) fill(sd.instance.data(), 4, sd.slot.data());
    diagonalSlot.resize(n);
    for (int i = 0; i < n; ++i) diagonalSlot[i] = slotOf(i, i);
    // Gather lists (counting sort by slot / variable; faces first, then seams).
    const int nf = static_cast<int>(faces.size()), ns = static_cast<int>(seams.size());
    const int seamHessianBase = 36 * nf, seamGradientBase = 6 * nf;
    auto buildGather = [](int targets, const std::vector<std::pair<int, int>>& pairs, std::vector<int>& start,
                          std::vector<int>& source) {
      start.assign(targets + 1, 0);
      for (const auto& [target, src] : pairs) ++start[target + 1];
      for (int t = 0; t < targets; ++t) start[t + 1] += start[t];
      source.resize(pairs.size());
      std::vector<int> fillAt(start.begin(), start.end() - 1);
      for (const auto& [target, src] : pairs) source[fillAt[target]++] = src;
    };
    std::vector<std::pair<int, int>> hs, gs;  // (slot or variable, flat source)
    hs.reserve(21 * nf + 36 * ns);
    gs.reserve(6 * nf + 8 * ns);
    for (int f = 0; f < nf; ++f)
      for (int a = 0; a < 6; ++a) {
        gs.push_back({2 * faces[f].instance[a / 2] + a % 2, 6 * f + a});
        for (int b = 0; b < 6; ++b)
          if (faces[f].slot[a * 6 + b] >= 0) hs.push_back({faces[f].slot[a * 6 + b], 36 * f + a + 6 * b});
      }
    for (int k = 0; k < ns; ++k)
      for (int a = 0; a < 8; ++a) {
        gs.push_back({2 * seams[k].instance[a / 2] + a % 2, seamGradientBase + 8 * k + a});
        for (int b = 0; b < 8; ++b)
          if (seams[k].slot[a * 8 + b] >= 0) hs.push_back({seams[k].slot[a * 8 + b], seamHessianBase + 64 * k + a + 8 * b});
      }
    buildGather(static_cast<int>(H.nonZeros()), hs, slotStart, slotSource);
    buildGather(n, gs, varStart, varSource);
    fh.assign(nf, Matrix6d::Zero());
    fg.assign(nf, Vector6d::Zero());
    sh.assign(ns, Matrix8d::Zero());
    sg.assign(ns, Vector8d::Zero());
    analyzed = false;
  }

  // Isometric layout of a tree-cut mesh (seed 3.1): faces in BFS order across uncut
  // edges; each new face shares the edge it was reached over.
  std::vector<Uv> isometricTreeLayout(int seedFace) const {
    std::vector<Uv> cornerUv(mesh.n_halfedges(), Uv{0.0, 0.0});
    std::vector<char> placed(mesh.n_faces(), 0);
    // Roots: reuse the cut's BFS seeds is not necessary; any face per component works.
    std::queue<int> queue;
    auto placeRoot = [&](OpenMesh::SmartFaceHandle f) {
      auto rc = restCorners(f);
      const FaceData& fd = faces[f.idx()];
      for (int i = 0; i < 3; ++i) cornerUv[fd.corner[i]] = {rc[i][0], rc[i][1]};
      placed[f.idx()] = 1;
      queue.push(f.idx());
    };
    auto flood = [&]() {
      while (!queue.empty()) {
        auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(queue.front())), mesh);
        queue.pop();
        for (auto hf : f.halfedges()) {
          auto hg = hf.opp();
          auto g = hg.face();
          if (!g.is_valid() || placed[g.idx()] || cut.isCut(hf.edge().idx())) continue;
          // Edge a -> b in f (a = from(hf), b = to(hf)); in g it runs b -> a and the third
          // vertex c lies to the right of a -> b.
          Eigen::Vector2d A(cornerUv[hf.prev().idx()][0], cornerUv[hf.prev().idx()][1]);
          Eigen::Vector2d B(cornerUv[hf.idx()][0], cornerUv[hf.idx()][1]);
          Vec3 pa = mesh.point(hf.from()), pb = mesh.point(hf.to()), pc = mesh.point(hg.next().to());
          Vec3 ab = pb - pa;
          double l = ab.norm();
          Eigen::Vector2d dir = B - A;
          double dl = dir.norm();
          Eigen::Vector2d C = A;
          if (l > 0 && dl > 0) {
            double along = OpenMesh::dot(pc - pa, ab) / l;
            double height = OpenMesh::cross(ab, pc - pa).norm() / l;
            Eigen::Vector2d u = dir / dl, left(-u[1], u[0]);
            C = A + s * along * u - s * height * left;
          }
          cornerUv[hg.idx()] = {A[0], A[1]};          // to(hg) = a
          cornerUv[hg.prev().idx()] = {B[0], B[1]};   // to(prev(hg)) = from(hg) = b
          cornerUv[hg.next().idx()] = {C[0], C[1]};   // to(next(hg)) = c
          placed[g.idx()] = 1;
          queue.push(g.idx());
        }
      }
    };
    if (seedFace >= 0 && static_cast<size_t>(seedFace) < mesh.n_faces()) {
      placeRoot(OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(seedFace)), mesh));
      flood();
    }
    for (auto f : mesh.faces())
      if (!placed[f.idx()]) {
        placeRoot(f);
        flood();
      }
    return cornerUv;
  }

  void setVariables(const std::vector<Uv>& cornerUv) {
    energyCached = false;
    x = Eigen::VectorXd::Zero(n);
    std::vector<char> set(topo.instances, 0);
    for (auto hh : mesh.halfedges()) {
      if (hh.is_boundary()) continue;
      int i = topo.cornerInstance[hh.idx()];
      if (i < 0) continue;
      Eigen::Vector2d p(cornerUv[hh.idx()][0], cornerUv[hh.idx()][1]);
      if (!set[i]) {
        x.segment<2>(2 * i) = p;
        set[i] = 1;
      } else if ((x.segment<2>(2 * i) - p).norm() > 1e-9 * (1 + p.norm())) {
        throw std::invalid_argument("smooth parametrization: corners of one vertex instance have different uv");
      }
    }
  }

  Vector6d faceVars(const FaceData& f, const Eigen::VectorXd& v) const {
    Vector6d out;
    for (int i = 0; i < 3; ++i) out.segment<2>(2 * i) = at(v, f.instance[i]);
    return out;
  }
  Vector8d seamVars(const SeamData& sd, const Eigen::VectorXd& v) const {
    Vector8d out;
    for (int i = 0; i < 4; ++i) out.segment<2>(2 * i) = at(v, sd.instance[i]);
    return out;
  }

  double faceDet(const FaceData& f, const Eigen::VectorXd& v) const {
    Eigen::Vector2d p0 = at(v, f.instance[0]), p1 = at(v, f.instance[1]), p2 = at(v, f.instance[2]);
    Eigen::Vector2d a = p1 - p0, b = p2 - p0;
    return a[0] * b[1] - a[1] * b[0];
  }

  // Defect 2 pi - sum of uv corner angles per interior vertex.
  std::vector<double> uvDefects(const Eigen::VectorXd& v) const {
    std::vector<double> defect(mesh.n_vertices(), 0.0);
    for (size_t vi = 0; vi < mesh.n_vertices(); ++vi) {
      if (boundaryVertex[vi] || vertexCorners[vi].empty()) continue;
      double sum = 0;
      for (auto [f, i] : vertexCorners[vi]) {
        const FaceData& fd = faces[f];
        Eigen::Vector2d p = at(v, fd.instance[i]), a = at(v, fd.instance[(i + 1) % 3]) - p,
                        b = at(v, fd.instance[(i + 2) % 3]) - p;
        sum += std::atan2(a[0] * b[1] - a[1] * b[0], a.dot(b));
      }
      defect[vi] = 2 * kPi - sum;
    }
    return defect;
  }

  void freeze() {
    energyCached = false;
    for (SeamData& sd : seams) {
      Vector8d xv = seamVars(sd, x);
      sd.rotation = smooth::nearestQuarterTurn(xv.segment<2>(2) - xv.segment<2>(0), xv.segment<2>(6) - xv.segment<2>(4));
    }
    singular.clear();
    singularVertexList.clear();
    std::vector<double> defect = uvDefects(x);
    std::vector<std::vector<int>> instancesOf(mesh.n_vertices());
    for (int i = 0; i < topo.instances; ++i) instancesOf[topo.instanceVertex[i]].push_back(i);
    for (size_t vi = 0; vi < mesh.n_vertices(); ++vi) {
      if (boundaryVertex[vi]) continue;
      double w = 0;
      long q = std::lround(defect[vi] / (0.5 * kPi));
      if (options.singularityWeighting == SingularityWeighting::Defect) w = std::fabs(defect[vi]);
      else w = std::fabs(static_cast<double>(q)) * 0.5 * kPi;
      if (q != 0) singularVertexList.push_back(static_cast<int>(vi));
      if (w <= 0) continue;
      for (int i : instancesOf[vi]) singular.push_back({i, w});
    }
  }

  // Energy (weighted) of v; +inf when a triangle is not positive. Per-term sums
  // (unweighted) in raw when given.
  double energyOf(const Eigen::VectorXd& v, const SmoothWeights& w, SmoothTerms* raw = nullptr) const {
    double sd = 0, dir = 0, ang = 0, len = 0, tra = 0, sing = 0, aln = 0;
    bool bad = false;
    const int nf = static_cast<int>(faces.size());
    const bool useDir = w.direction != 0;
    const bool useAlign = w.angle != 0 || raw;
#pragma omp parallel for reduction(+ : sd, dir, aln) reduction(|| : bad) schedule(static) if (nf >= options.parallelMinElements)
    for (int f = 0; f < nf; ++f) {
      const FaceData& fd = faces[f];
      if (!(fd.rest.area > 0)) continue;
      if (!(faceDet(fd, v) > 0)) {
        bad = true;
        continue;
      }
      Vector6d xf = faceVars(fd, v);
      sd += smooth::symmetricDirichlet(fd.rest, xf, HessianMode::None).value;
      if (useDir && std::isfinite(direction[f][0]))
        dir += smooth::directionPenalty(fd.rest, direction[f], xf, HessianMode::None).value;
      if (useAlign && fd.aligned())
        for (int k = 0; k < 3; ++k)
          if (fd.alignWeight[k] > 0)
            aln += fd.alignWeight[k] * smooth::edgeAlignmentPenalty(k, (k + 1) % 3, xf, HessianMode::None).value;
    }
    if (bad) return kInf;
    const int ns = static_cast<int>(seams.size());
    const bool useA = w.angle != 0 || raw, useL = w.length != 0 || raw, useT = w.translation != 0 || raw;
#pragma omp parallel for reduction(+ : ang, len, tra) schedule(static) if (ns >= options.parallelMinElements)
    for (int k = 0; k < ns; ++k) {
      const SeamData& sdat = seams[k];
      Vector8d xs = seamVars(sdat, v);
      if (useA) ang += smooth::anglePenalty(xs, HessianMode::None).value;
      if (useL) len += sdat.lengthScale * smooth::lengthPenalty(xs, HessianMode::None).value;
      if (useT) tra += smooth::translationPenalty(xs, sdat.rotation, HessianMode::None).value;
    }
    for (const SingularInstance& si : singular)
      sing += si.weight * smooth::integerPointPenalty(at(v, si.instance), HessianMode::None).value;
    if (raw) {
      raw->dirichlet = sd;
      raw->direction = dir;
      raw->alignment = aln;
      raw->angle = ang;
      raw->length = len;
      raw->translation = tra;
      raw->singularity = sing;
    }
    return w.dirichlet * sd + w.direction * dir + w.angle * (ang + aln) + w.length * len + w.translation * tra +
           w.singularity * sing;
  }

  static SmoothTerms weighted(const SmoothTerms& raw, const SmoothWeights& w) {
    SmoothTerms t;
    t.dirichlet = w.dirichlet * raw.dirichlet;
    t.angle = w.angle * raw.angle;
    t.length = w.length * raw.length;
    t.translation = w.translation * raw.translation;
    t.singularity = w.singularity * raw.singularity;
    t.direction = w.direction * raw.direction;
    t.alignment = w.angle * raw.alignment;
    return t;
  }

  // Gradient and projected Hessian (into H's values) at x.
  void assemble(const SmoothWeights& w, Eigen::VectorXd& g) {
    g = Eigen::VectorXd::Zero(n);
    double* values = H.valuePtr();
    std::fill(values, values + H.nonZeros(), 0.0);
    const int nf = static_cast<int>(faces.size());
    const int ns = static_cast<int>(seams.size());
    const bool useDir = w.direction != 0;
#pragma omp parallel for schedule(static) if (nf >= options.parallelMinElements)
    for (int f = 0; f < nf; ++f) {
      const FaceData& fd = faces[f];
      fg[f].setZero();
      fh[f].setZero();
      if (!(fd.rest.area > 0)) continue;
      Vector6d xf = faceVars(fd, x);
      if (w.dirichlet != 0) {
        auto e = smooth::symmetricDirichlet(fd.rest, xf, HessianMode::Projected);
        fg[f] += w.dirichlet * e.gradient;
        fh[f] += w.dirichlet * e.hessian;
      }
      if (useDir && std::isfinite(direction[f][0])) {
        auto e = smooth::directionPenalty(fd.rest, direction[f], xf, HessianMode::Projected);
        fg[f] += w.direction * e.gradient;
        fh[f] += w.direction * e.hessian;
      }
      if (w.angle != 0 && fd.aligned())
        for (int k = 0; k < 3; ++k) {
          if (!(fd.alignWeight[k] > 0)) continue;
          auto e = smooth::edgeAlignmentPenalty(k, (k + 1) % 3, xf, HessianMode::Projected);
          fg[f] += w.angle * fd.alignWeight[k] * e.gradient;
          fh[f] += w.angle * fd.alignWeight[k] * e.hessian;
        }
    }
    const bool any = w.angle != 0 || w.length != 0 || w.translation != 0;
#pragma omp parallel for schedule(static) if (ns >= options.parallelMinElements)
    for (int k = 0; k < ns; ++k) {
      sg[k].setZero();
      sh[k].setZero();
      if (!any) continue;
      Vector8d xs = seamVars(seams[k], x);
      if (w.angle != 0) {
        auto e = smooth::anglePenalty(xs, HessianMode::Projected);
        sg[k] += w.angle * e.gradient;
        sh[k] += w.angle * e.hessian;
      }
      if (w.length != 0) {
        auto e = smooth::lengthPenalty(xs, HessianMode::Projected);
        sg[k] += w.length * seams[k].lengthScale * e.gradient;
        sh[k] += w.length * seams[k].lengthScale * e.hessian;
      }
      if (w.translation != 0) {
        auto e = smooth::translationPenalty(xs, seams[k].rotation, HessianMode::Projected);
        sg[k] += w.translation * e.gradient;
        sh[k] += w.translation * e.hessian;
      }
    }
    // Gather per slot and per variable (zero seam blocks when no seam term is on add
    // nothing: x + 0 = x).
    const double* hFlat = fh.empty() ? nullptr : fh[0].data();
    const double* shFlat = sh.empty() ? nullptr : sh[0].data();
    const double* gFlat = fg.empty() ? nullptr : fg[0].data();
    const double* sgFlat = sg.empty() ? nullptr : sg[0].data();
    const int hBase = 36 * nf, gBase = 6 * nf;
    const int nnz = static_cast<int>(H.nonZeros());
#pragma omp parallel for schedule(static) if (nf >= options.parallelMinElements)
    for (int k = 0; k < nnz; ++k) {
      double sum = 0;
      for (int i = slotStart[k]; i < slotStart[k + 1]; ++i) {
        const int src = slotSource[i];
        sum += src < hBase ? hFlat[src] : shFlat[src - hBase];
      }
      values[k] = sum;
    }
#pragma omp parallel for schedule(static) if (nf >= options.parallelMinElements)
    for (int v = 0; v < n; ++v) {
      double sum = 0;
      for (int i = varStart[v]; i < varStart[v + 1]; ++i) {
        const int src = varSource[i];
        sum += src < gBase ? gFlat[src] : sgFlat[src - gBase];
      }
      g[v] = sum;
    }
    if (w.singularity != 0)
      for (const SingularInstance& si : singular) {
        auto e = smooth::integerPointPenalty(at(x, si.instance), HessianMode::Projected);
        const double ws = w.singularity * si.weight;
        g.segment<2>(2 * si.instance) += ws * e.gradient;
        values[diagonalSlot[2 * si.instance]] += ws * e.hessian(0, 0);
        values[diagonalSlot[2 * si.instance + 1]] += ws * e.hessian(1, 1);
      }
  }

  double maxStep(const Eigen::VectorXd& d) const {
    double t = kInf;
    const int nf = static_cast<int>(faces.size());
#pragma omp parallel for reduction(min : t) schedule(static) if (nf >= options.parallelMinElements)
    for (int f = 0; f < nf; ++f) {
      const FaceData& fd = faces[f];
      if (!(fd.rest.area > 0)) continue;
      t = std::min(t, smooth::flipFreeStep(faceVars(fd, x), faceVars(fd, d)));
    }
    return t;
  }

  std::pair<double, int> detStats(const Eigen::VectorXd& v) const {
    double minDet = kInf;
    int flipped = 0;
    for (const FaceData& fd : faces) {
      if (!(fd.rest.area > 0)) continue;
      double d = faceDet(fd, v) / (2 * fd.rest.area);  // det J
      minDet = std::min(minDet, d);
      if (!(d > 0)) ++flipped;
    }
    return {minDet, flipped};
  }

  bool finished() const { return stageIndex >= static_cast<int>(options.stages.size()); }

  // A global translation c keeps SD, angle and length; it keeps the translation term
  // when c - R^k c is integer for every seam, which c = (1/2, 1/2) satisfies for every
  // k (and (1/2, 0), (0, 1/2) for k even). Seamless maps often arrive with all singular
  // points on half-integers, a maximum of the singularity term where its gradient
  // vanishes: try the four half shifts and keep the lowest energy.
  void halfShiftGauge(const SmoothWeights& w) {
    if (w.singularity == 0 || singular.empty()) return;
    double best = energyOf(x, w);
    Eigen::Vector2d bestShift(0, 0);
    for (Eigen::Vector2d c : {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0), Eigen::Vector2d(0, 0.5)}) {
      Eigen::VectorXd shifted = x;
      for (int i = 0; i < topo.instances; ++i) shifted.segment<2>(2 * i) += c;
      double e = energyOf(shifted, w);
      if (e < best) {
        best = e;
        bestShift = c;
      }
    }
    if (bestShift.squaredNorm() > 0)
      for (int i = 0; i < topo.instances; ++i) x.segment<2>(2 * i) += bestShift;
  }

  void startStage() {
    current = options.stages[stageIndex].weights;
    factorValid = false;  // new weights: the old factor would be a poor preconditioner
    freeze();
    halfShiftGauge(current);
    SmoothStageSummary summary;
    summary.name = options.stages[stageIndex].name;
    SmoothTerms raw;
    energyOf(x, current, &raw);
    summary.startTerms = weighted(raw, current);
    summary.startEnergy = summary.startTerms.total();
    summaries.push_back(summary);
    iterationInStage = 0;
    stageStarted = true;
  }

  void endStage(bool converged) {
    SmoothStageSummary& summary = summaries.back();
    SmoothTerms raw;
    energyOf(x, current, &raw);
    summary.endRaw = raw;
    summary.endTerms = weighted(raw, current);
    summary.endEnergy = summary.endTerms.total();
    summary.iterations = iterationInStage;
    summary.converged = converged;
    ++stageIndex;
    stageStarted = false;
  }

  // Preconditioned CG on H d = -g (H shifted as it will be factored), the preconditioner
  // being the last factor. True when the relative residual reached the tolerance.
  template <class Preconditioner>
  bool laggedSolve(const Eigen::VectorXd& g, const Preconditioner& precondition, Eigen::VectorXd& d,
                   int& iterations) const {
    const double gNorm = g.norm();
    d = Eigen::VectorXd::Zero(n);
    if (!(gNorm > 0)) return false;
    Eigen::VectorXd r = -g;
    Eigen::VectorXd z = precondition(r);
    Eigen::VectorXd p = z;
    double rz = r.dot(z);
    for (iterations = 1; iterations <= options.maxPcgIterations; ++iterations) {
      Eigen::VectorXd Hp = H.selfadjointView<Eigen::Lower>() * p;
      const double pHp = p.dot(Hp);
      if (!(pHp > 0) || !(rz > 0)) return false;
      const double a = rz / pHp;
      d += a * p;
      r -= a * Hp;
      if (r.norm() <= options.pcgRelativeTolerance * gNorm) return d.allFinite();
      z = precondition(r);
      const double rzNext = r.dot(z);
      p = z + (rzNext / rz) * p;
      rz = rzNext;
    }
    iterations = options.maxPcgIterations;
    return false;
  }

  bool step() {
    if (finished()) return false;
    auto tStart = Clock::now();
    if (!stageStarted) startStage();
    const SmoothWeights w = current;
    SmoothIteration it;
    it.stage = stageIndex;
    it.iteration = iterationInStage + 1;
    it.summary = static_cast<int>(summaries.size()) - 1;

    const double E = energyCached ? cachedEnergy : energyOf(x, w);
    auto t0 = Clock::now();
    Eigen::VectorXd g;
    assemble(w, g);
    it.gradientNorm = g.size() ? g.cwiseAbs().maxCoeff() : 0.0;
    it.secondsAssembly = since(t0);

    bool converged = false, stalled = false;
    Eigen::VectorXd d;
    if (it.gradientNorm <= options.gradientTolerance) {
      converged = true;
    } else {
      const bool useCholmod = options.linearSolver == SmoothOptions::LinearSolver::Cholmod;
      auto factorSolve = [&](const Eigen::VectorXd& rhs) -> Eigen::VectorXd {
        return useCholmod ? cholesky.solve(rhs) : Eigen::VectorXd(simplicial.solve(rhs));
      };
      double meanDiag = 0;
      for (int i = 0; i < n; ++i) meanDiag += H.valuePtr()[diagonalSlot[i]];
      meanDiag = n ? meanDiag / n : 1.0;
      if (!(meanDiag > 0)) meanDiag = 1.0;
      bool ok = false;
      const bool tryLagged = factorValid && laggedIterations < options.maxLaggedIterations && laggedPause == 0;
      if (laggedPause > 0) --laggedPause;
      if (tryLagged) {
        auto t2 = Clock::now();
        for (int i = 0; i < n; ++i) H.valuePtr()[diagonalSlot[i]] += factorShift;
        int iterations = 0;
        ok = laggedSolve(g, factorSolve, d, iterations);
        it.pcgIterations = iterations;
        it.regularization = factorShift;
        it.secondsSolve = since(t2);
        if (ok) {
          ++laggedIterations;
          laggedPauseLength = 1;
        } else {
          for (int i = 0; i < n; ++i) H.valuePtr()[diagonalSlot[i]] -= factorShift;
          laggedPause = laggedPauseLength;
          laggedPauseLength = std::min(2 * laggedPauseLength, 8);
        }
      }
      if (!ok) {
        auto t1 = Clock::now();
        if (!analyzed) {
          if (useCholmod) cholesky.analyze(H);
          else simplicial.analyzePattern(H);
          analyzed = true;
        }
        double mu = options.regularization * meanDiag;
        std::vector<double> diag(n);
        for (int i = 0; i < n; ++i) diag[i] = H.valuePtr()[diagonalSlot[i]];
        for (int attempt = 0; attempt < 12 && !ok; ++attempt) {
          for (int i = 0; i < n; ++i) H.valuePtr()[diagonalSlot[i]] = diag[i] + mu;
          if (useCholmod) {
            ok = cholesky.factorize(H);
          } else {
            simplicial.factorize(H);
            ok = simplicial.info() == Eigen::Success;
          }
          if (!ok) mu = std::max(mu * 10, 1e-12);
        }
        it.refactored = true;
        it.regularization = mu;
        factorValid = ok;
        factorShift = mu;
        laggedIterations = 0;
        it.secondsFactorization = since(t1);
        auto t2 = Clock::now();
        if (ok) d = factorSolve(Eigen::VectorXd(-g));
        it.secondsSolve += since(t2);
      }
      if (!ok || !d.allFinite() || g.dot(d) >= 0) d = -g / meanDiag;  // gradient fallback
      it.decrement = -0.5 * g.dot(d);
      if (it.decrement <= options.decrementTolerance * std::fabs(E)) converged = true;
    }

    if (!converged) {
      auto t3 = Clock::now();
      it.stepBound = maxStep(d);
      double alpha = std::min(1.0, options.maxStepFraction * it.stepBound);
      const double slope = g.dot(d);
      Eigen::VectorXd trial;
      bool accepted = false;
      double Enew = E;
      for (int k = 0; k <= options.maxHalvings; ++k) {
        trial = x + alpha * d;
        Enew = energyOf(trial, w);
        if (std::isfinite(Enew) && Enew <= E + options.armijo * alpha * slope) {
          accepted = true;
          break;
        }
        alpha *= 0.5;
        ++it.halvings;
      }
      if (accepted) {
        x = trial;
        it.alpha = alpha;
        if ((E - Enew) <= options.relativeDecrease * std::fabs(E)) converged = true;
      } else {
        stalled = true;
      }
      it.secondsLineSearch = since(t3);
    }

    ++iterationInStage;
    SmoothTerms raw;
    it.energy = energyOf(x, w, &raw);
    cachedEnergy = it.energy;
    energyCached = true;
    it.terms = weighted(raw, w);
    auto [minDet, flipped] = detStats(x);
    it.minDet = minDet;
    it.flipped = flipped;
    maxFlipped = std::max(maxFlipped, flipped);
    minDetSeen = std::min(minDetSeen, minDet);
    const bool outOfIterations = iterationInStage >= options.stages[stageIndex].maxIterations;
    it.converged = converged || stalled || outOfIterations;
    history.push_back(it);
    if (it.converged) endStage(converged || stalled);
    seconds += since(tStart);
    return true;
  }

  SmoothResiduals residuals() const {
    SmoothResiduals r;
    for (const SeamData& sd : seams) {
      Vector8d xs = seamVars(sd, x);
      Eigen::Vector2d ei = xs.segment<2>(2) - xs.segment<2>(0), ej = xs.segment<2>(6) - xs.segment<2>(4);
      int k = smooth::nearestQuarterTurn(ei, ej);
      double di = std::atan2(ei[1], ei[0]), dj = std::atan2(ej[1], ej[0]);
      r.maxAngleDegrees = std::max(r.maxAngleDegrees, std::fabs(wrapPi(dj - di - k * 0.5 * kPi)) * 180 / kPi);
      if (ei.norm() > 0) r.maxLengthRatio = std::max(r.maxLengthRatio, std::fabs(ej.norm() / ei.norm() - 1));
      Eigen::Matrix2d R = quarterTurns(k);
      for (int e = 0; e < 2; ++e) {
        Eigen::Vector2d t = xs.segment<2>(4 + 2 * e) - R * xs.segment<2>(2 * e);
        r.maxTranslation = std::max({r.maxTranslation, distanceToInteger(t[0]), distanceToInteger(t[1])});
      }
    }
    std::vector<double> defect = uvDefects(x);
    for (size_t vi = 0; vi < mesh.n_vertices(); ++vi) {
      if (boundaryVertex[vi]) continue;
      long q = std::lround(defect[vi] / (0.5 * kPi));
      r.indexSum4 += static_cast<int>(q);
      if (q != 0) ++r.singularVertices;
    }
    for (int i = 0; i < topo.instances; ++i) {
      int vi = topo.instanceVertex[i];
      if (boundaryVertex[vi]) continue;
      if (std::lround(defect[vi] / (0.5 * kPi)) == 0) continue;
      r.maxSingularity =
          std::max({r.maxSingularity, distanceToInteger(x[2 * i]), distanceToInteger(x[2 * i + 1])});
    }
    return r;
  }

  IntegerGridMap map() const {
    IntegerGridMap m;
    m.scale = s;
    m.cornerUv.assign(mesh.n_halfedges(), Uv{0.0, 0.0});
    for (auto hh : mesh.halfedges()) {
      if (hh.is_boundary()) continue;
      int i = topo.cornerInstance[hh.idx()];
      if (i >= 0) m.cornerUv[hh.idx()] = {x[2 * i], x[2 * i + 1]};
    }
    return m;
  }
};

SmoothParametrizer::SmoothParametrizer(const TriMesh& mesh, const SmoothOptions& options)
    : impl_(std::make_unique<Impl>(mesh, options)) {
  impl_->setupTopology(dualTreeComplementCut(mesh, options.seedFace));
  impl_->setVariables(impl_->isometricTreeLayout(options.seedFace));
}

SmoothParametrizer::SmoothParametrizer(const TriMesh& mesh, const CutGraph& cut, const std::vector<Uv>& cornerUv,
                                       const SmoothOptions& options)
    : impl_(std::make_unique<Impl>(mesh, options)) {
  impl_->setupTopology(cut);
  impl_->setVariables(cornerUv);
  auto [minDet, flipped] = impl_->detStats(impl_->x);
  if (flipped > 0) throw std::invalid_argument("smooth parametrization: the initial map has flipped triangles");
}

SmoothParametrizer::~SmoothParametrizer() = default;
SmoothParametrizer::SmoothParametrizer(SmoothParametrizer&&) noexcept = default;
SmoothParametrizer& SmoothParametrizer::operator=(SmoothParametrizer&&) noexcept = default;

bool SmoothParametrizer::step() { return impl_->step(); }

SmoothResult SmoothParametrizer::run() {
  while (impl_->step()) {
  }
  return result();
}

bool SmoothParametrizer::finished() const { return impl_->finished(); }
int SmoothParametrizer::stage() const { return impl_->stageIndex; }

const SmoothWeights& SmoothParametrizer::weights() const {
  if (impl_->stageStarted) return impl_->current;
  if (impl_->finished()) return impl_->current;
  return impl_->options.stages[impl_->stageIndex].weights;
}

void SmoothParametrizer::setWeights(const SmoothWeights& w) {
  if (impl_->finished()) return;
  impl_->options.stages[impl_->stageIndex].weights = w;
  if (impl_->stageStarted) impl_->current = w;
  impl_->energyCached = false;
  impl_->factorValid = false;
}

void SmoothParametrizer::setStage(int stage) {
  if (impl_->stageStarted && !impl_->finished()) impl_->summaries.pop_back();
  impl_->stageIndex = std::clamp(stage, 0, static_cast<int>(impl_->options.stages.size()));
  impl_->stageStarted = false;
  impl_->energyCached = false;
}

void SmoothParametrizer::refreeze() { impl_->freeze(); }
void SmoothParametrizer::setDirections(const std::vector<double>& angles) { impl_->setDirections(angles); }

double SmoothParametrizer::energy() const { return terms().total(); }

SmoothTerms SmoothParametrizer::terms() const { return Impl::weighted(rawTerms(), weights()); }

SmoothTerms SmoothParametrizer::rawTerms() const {
  SmoothTerms raw;
  impl_->energyOf(impl_->x, weights(), &raw);
  return raw;
}

SmoothResiduals SmoothParametrizer::residuals() const { return impl_->residuals(); }
IntegerGridMap SmoothParametrizer::map() const { return impl_->map(); }

SmoothResult SmoothParametrizer::result() const {
  SmoothResult r;
  r.map = impl_->map();
  r.edgeLength = impl_->h;
  r.instances = impl_->topo.instances;
  r.cutEdges = static_cast<int>(impl_->seams.size());
  r.stages = impl_->summaries;
  r.history = impl_->history;
  r.residuals = impl_->residuals();
  std::vector<double> defect = impl_->uvDefects(impl_->x);
  for (size_t vi = 0; vi < impl_->mesh.n_vertices(); ++vi)
    if (!impl_->boundaryVertex[vi] && std::lround(defect[vi] / (0.5 * kPi)) != 0)
      r.singularVertices.push_back(static_cast<int>(vi));
  for (const auto& s : impl_->summaries) r.totalIterations += s.iterations;
  r.maxFlipped = impl_->maxFlipped;
  r.minDet = impl_->minDetSeen;
  r.seconds = impl_->seconds;
  return r;
}

const std::vector<SmoothIteration>& SmoothParametrizer::history() const { return impl_->history; }

std::vector<double> SmoothParametrizer::variables() const {
  return std::vector<double>(impl_->x.data(), impl_->x.data() + impl_->x.size());
}

const CutGraph& SmoothParametrizer::cut() const { return impl_->cut; }
const CutMeshTopology& SmoothParametrizer::topology() const { return impl_->topo; }

}  // namespace quadcage
