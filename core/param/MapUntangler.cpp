#include "param/MapUntangler.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "mesh/FaceRings.h"
#include "param/FoldScope.h"
#include "param/UntangleEnergy.h"
#include "param/UntangleProblem.h"
#include "param/VertexFan.h"

namespace quadcage {

namespace {

bool folded(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartFaceHandle f) {
  return foldedFace(mesh, map, f);
}

struct SolveCounts {
  int outer = 0, newton = 0;
};

// Garanzha et al.'s schedule: minimise for eps, then shrink eps by how much the energy
// dropped, down to the barrier limit once every triangle is unfolded. Ends on the
// iterate with the fewest folds; stops when that has not improved for
// options.patience eps updates (a fold the fixed vertices force).
SolveCounts untangleRegion(const UntangleProblem& problem, IntegerGridMap& map, const MapUntangleOptions& options) {
  SolveCounts counts;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(problem.unknowns());
  Eigen::VectorXd best = x;
  int bestFolds = problem.foldedTriangles(map), sinceBest = 0;
  double detMin = problem.minDeterminant(map);
  double eps = std::sqrt(1e-12 + 0.04 * std::pow(std::min(detMin, 0.0), 2));
  // Eigen's simplicial LL^T: the groups have tens to a few thousand unknowns, where
  // CHOLMOD's per-call set-up costs more than the factorisation.
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
  bool analysed = false;
  Eigen::VectorXd gradient;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> H(problem.unknowns(), problem.unknowns());
  for (int outer = 0; outer < options.outerIterations; ++outer) {
    ++counts.outer;
    const double energyBefore = problem.energy(map, eps);
    double energy = energyBefore;
    for (int step = 0; step < options.newtonSteps; ++step) {
      problem.derivatives(map, eps, gradient, triplets);
      H.setFromTriplets(triplets.begin(), triplets.end());
      double diagonal = 0;
      for (int k = 0; k < H.rows(); ++k) diagonal += H.coeff(k, k);
      const double shift = 1e-9 * std::max(diagonal / std::max<Eigen::Index>(1, H.rows()), 1e-12);
      for (int k = 0; k < H.rows(); ++k) H.coeffRef(k, k) += shift;
      if (!analysed) cholesky.analyzePattern(H);
      analysed = true;
      cholesky.factorize(H);
      if (cholesky.info() != Eigen::Success) break;
      const Eigen::VectorXd direction = -cholesky.solve(gradient);
      const double slope = gradient.dot(direction);
      if (!(slope < 0)) break;
      ++counts.newton;
      double alpha = 1, next = energy;
      bool accepted = false;
      for (int halving = 0; halving < 40; ++halving, alpha *= 0.5) {
        problem.place(map, x + alpha * direction);
        next = problem.energy(map, eps);
        if (std::isfinite(next) && next <= energy + 1e-4 * alpha * slope) {
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        problem.place(map, x);
        break;
      }
      x += alpha * direction;
      const double decrease = energy - next;
      energy = next;
      if (decrease <= 1e-9 * std::abs(energy)) break;
    }
    detMin = problem.minDeterminant(map);
    const int folds = problem.foldedTriangles(map);
    if (folds < bestFolds || (folds == bestFolds && folds == 0)) {
      bestFolds = folds;
      best = x;
      sinceBest = 0;
    } else if (++sinceBest >= options.patience) {
      break;
    }
    if (detMin > 0 && std::abs(energyBefore - energy) <= 1e-5 * energy) break;
    const double sigma = std::max(1 - energy / energyBefore, 0.1);
    const double mu = (1 - sigma) * regularizedDeterminant(detMin, eps);
    eps = detMin < mu ? 2 * std::sqrt(mu * (mu - detMin)) : 1e-10;
  }
  problem.place(map, best);
  return counts;
}

// Groups of movable vertices joined by a triangle: independent problems, so that one
// fold the constraints force does not hold the regularisation of the others.
std::vector<std::vector<MovableVertex>> connectedGroups(const TriMesh& mesh, std::vector<MovableVertex> movable) {
  std::vector<int> index(mesh.n_vertices(), -1);
  for (size_t i = 0; i < movable.size(); ++i) index[movable[i].v.idx()] = static_cast<int>(i);
  std::vector<int> group(movable.size(), -1);
  std::vector<std::vector<MovableVertex>> groups;
  for (size_t seed = 0; seed < movable.size(); ++seed) {
    if (group[seed] >= 0) continue;
    const int g = static_cast<int>(groups.size());
    groups.emplace_back();
    std::vector<int> stack{static_cast<int>(seed)};
    group[seed] = g;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (auto w : movable[i].v.vertices())
        if (const int j = index[w.idx()]; j >= 0 && group[j] < 0) {
          group[j] = g;
          stack.push_back(j);
        }
    }
  }
  for (size_t i = 0; i < movable.size(); ++i) groups[group[i]].push_back(std::move(movable[i]));
  return groups;
}

}  // namespace

MapUntangleResult untangleMap(const TriMesh& mesh, IntegerGridMap& map, const std::vector<int>& fixedVertices,
                              const MapUntangleOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MapUntangleResult result;
  const FoldScope scope = makeFoldScope(mesh, map, options.movableVertices);
  const std::vector<int> candidates = scopeVertices(mesh, scope);
  result.flippedBefore = result.flippedAfter = countFoldedFaces(mesh, map, scope);
  // Outside a scope every vertex is pinned (as if listed in fixedVertices).
  std::vector<char> pinned(mesh.n_vertices(), scope.whole ? 0 : 1);
  for (int v : scope.vertices) pinned[size_t(v)] = 0;
  for (int v : fixedVertices)
    if (v >= 0 && v < static_cast<int>(mesh.n_vertices())) pinned[v] = 1;

  int rings = std::max(1, options.rings);
  for (int round = 0; round < options.growthRounds && result.flippedAfter > 0; ++round, rings *= 2) {
    ++result.rounds;
    // Region: the folded faces grown by `rings` vertex rings.
    const std::vector<char> inRegion = facesWithinVertexRings(mesh, foldedFaces(mesh, map, scope), rings);
    std::vector<MovableVertex> movable;
    for (int vi : candidates) {
      auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(vi)), mesh);
      if (pinned[v.idx()]) continue;
      bool inside = true;
      for (auto f : v.faces()) inside = inside && inRegion[f.idx()];
      MovableVertex mv;
      if (inside && makeMovableVertex(mesh, map, v, options.alignedEdges, mv, false)) movable.push_back(std::move(mv));
    }
    result.movableVertices = static_cast<int>(movable.size());
    const int flippedBefore = result.flippedAfter;
    for (auto& group : connectedGroups(mesh, std::move(movable))) {
      UntangleProblem problem(mesh, map, std::move(group), options.theta);
      const int folds = problem.foldedTriangles(map);
      if (problem.empty() || folds == 0) continue;
      const auto before = problem.corners(map);
      // While eps is large a neighbour can pass over a vertex, which changes the map's
      // turning there by a full turn: a cone of index -1/2 (3 pi) unfolded as one of
      // +1/2 (pi), or a regular vertex covered twice, both without a fold. The caller's
      // fixed vertices (singularities) end unfolded with the turning of their field index
      // when it is known, else keep their turning unless it was not positive (a cone the
      // map winds the wrong way, which only such a pass unfolds); any other vertex whose faces
      // end unfolded must turn once (2 pi) unless it is on the boundary.
      std::vector<int> touched = problem.fixedVertices(mesh);
      for (const MovableVertex& mv : problem.movable()) touched.push_back(mv.v.idx());
      std::vector<double> turning;
      for (int v : touched) turning.push_back(cornerAngleSum(map, OpenMesh::make_smart(mesh.vertex_handle(v), mesh)));
      const SolveCounts counts = untangleRegion(problem, map, options);
      result.outerIterations += counts.outer;
      result.newtonSteps += counts.newton;
      auto unfoldedAt = [&](OpenMesh::SmartVertexHandle v) {
        for (auto f : v.faces())
          if (folded(mesh, map, f)) return false;
        return true;
      };
      bool keepsTurning = true;
      for (size_t k = 0; k < touched.size() && keepsTurning; ++k) {
        auto v = OpenMesh::make_smart(mesh.vertex_handle(touched[k]), mesh);
        const double after = cornerAngleSum(map, v);
        const bool known = !options.vertexIndex4.empty() && !v.is_boundary();
        if (pinned[v.idx()] && known && unfoldedAt(v)) {
          // The turning of the field's index there: (4 - index4) quarter turns.
          keepsTurning = std::abs(after - (4 - options.vertexIndex4[v.idx()]) * M_PI_2) < M_PI_4;
        } else if (pinned[v.idx()]) {
          // Unchanged, or (from a turning no unfolded map has) the first positive one.
          keepsTurning = std::abs(after - turning[k]) < M_PI || (turning[k] < M_PI / 4 && after > 0 && after < 2.5 * M_PI);
        } else if (!v.is_boundary() && unfoldedAt(v)) {
          keepsTurning = std::abs(after - 2 * M_PI) < M_PI;
        }
      }
      if (!keepsTurning) ++result.rejectedTurning;
      if (!keepsTurning || problem.foldedTriangles(map) >= folds)
        UntangleProblem::restore(map, before);  // no better: exactly as it was
    }
    result.flippedAfter = countFoldedFaces(mesh, map, scope);
    if (result.flippedAfter >= flippedBefore) break;  // growing will not help either
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace quadcage
