#pragma once
// Smooth direct parametrization (seed 000, ALGORITHMS.md 6): the mesh is cut along the
// complement of a dual spanning tree and laid out isometrically (seed 3.1); then
// projected Newton minimises
//   w_sd  sum_t A_t (|J|^2 + |J^-1|^2)                      (barrier: no triangle flips)
// + sum over cut edges  w_angle P_angle + w_length P_length + w_translation P_translation
// + w_singularity sum over singular instances |defect| P_integer
// + w_direction sum over combed faces A_t (1 - cos 4 theta(J d_t))
// in grid units (the mesh is scaled by 1/h first, so one uv unit is one quad).
//
// Steppable: step() does one Newton iteration of the current stage, run() goes through
// the whole schedule. Weights can be changed between steps (setWeights); the rotation
// k of each seam (for the translation term) and the singularity weights are frozen at
// the start of a stage (refreeze() re-evaluates them), so within a stage the energy is
// one smooth function and decreases monotonically.
//
// What the continuous optimisation reaches (bench_smooth --report, 1000 quads): seams
// seamless to a fraction of a degree and a few hundredths of a cell in translation on
// torus, sphere, bob, kitten, spot; but singular vertices are whatever the seams
// produced (torus 0, sphere 8, kitten 34, spot 52, where MIQ's field has about 20 on
// kitten), and after the translations lock, a cone sits either on a grid point or on
// a cell centre (the fixed point of x -> R x + t with t integer), which the periodic
// singularity term cannot change continuously: cones stay off the grid unless the
// singularity stages run before the translation stages (then the translations of
// meshes with surplus cones stay off instead).
//
// The exact integer-grid finish is param/SmoothFinish.h (session/SmoothMapStage.h chains
// both; `quadcage remesh --method smooth`, the viewer's Smooth optimizer panel); it
// cancels the close opposite cone pairs the schedule creates and separates same-sign
// ones. Boundary and feature alignment exists as a term (SmoothOptions::alignBoundary /
// featureEdges) but is off: see there.
#include <memory>
#include <string>
#include <vector>

#include "cut/CutGraph.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "param/SmoothEnergies.h"

namespace quadcage {

struct SmoothWeights {
  double dirichlet = 1.0;
  double angle = 0.0;
  double length = 0.0;
  double translation = 0.0;
  double singularity = 0.0;
  double direction = 0.0;
};

struct SmoothStage {
  std::string name;
  SmoothWeights weights;
  int maxIterations = 200;
};

// Which vertices the singularity term acts on and with what weight (defect = 2 pi -
// sum of the uv corner angles around an interior vertex, frozen per stage).
enum class SingularityWeighting {
  Defect,           // the seed: |defect| for every interior vertex
  QuantizedDefect,  // |round(defect / (pi/2))| * pi/2: only vertices whose uv defect is
                    // nearest a non-zero quarter turn (the default)
};

struct SmoothOptions {
  // Grid resolution: target quad edge length h in mesh units, or (when <= 0) from
  // targetFaces: h = sqrt(area / targetFaces).
  double edgeLength = 0.0;
  int targetFaces = 2000;
  // Empty: defaultSmoothSchedule().
  std::vector<SmoothStage> stages;
  SingularityWeighting singularityWeighting = SingularityWeighting::QuantizedDefect;
  // Length term per cut edge divided by l^4 (l = the surface edge's length in grid
  // units), i.e. ((|e_i|^2 - |e_j|^2) / l^2)^2: scale free, comparable with the angle
  // term. false: the seed's raw (|e_i|^2 - |e_j|^2)^2.
  bool normalizeLength = true;
  // Direction term (the comb): per face a target tangent direction given as an angle in
  // the face frame of ALGORITHMS 1.1; NaN (or an empty vector) = no target.
  std::vector<double> directionAngle;
  // Convergence of a stage: Newton decrement -g.d/2 <= decrementTolerance * E, or a
  // relative decrease below relativeDecrease, or |g|_inf <= gradientTolerance.
  double decrementTolerance = 1e-9;
  double relativeDecrease = 1e-10;
  double gradientTolerance = 1e-9;
  // Line search: start at min(1, maxStepFraction * flip-free bound), Armijo c1, halvings.
  double maxStepFraction = 0.8;
  double armijo = 1e-4;
  int maxHalvings = 40;
  // Tikhonov shift of the Newton system: regularization * mean diagonal (rigid motions
  // are a null space); multiplied by 10 on every failed factorization.
  double regularization = 1e-9;
  // OpenMP over elements once a loop has at least this many (below it the fork/join,
  // and on a loaded machine descheduled threads, cost more than the work; 768
  // triangles with 4 threads on a busy 2-core machine: 61 s instead of 5 s). The Hessian
  // and gradient are gathered per slot in a fixed order, so the iterates do not depend
  // on it. On an oversubscribed machine libgomp's spinning barriers dominate: fandisk
  // with all loops parallel, load 6 on 2 cores, 298 ms per iteration, with
  // OMP_WAIT_POLICY=passive 147 ms, serial 174 ms.
  int parallelMinElements = 20000;
  // Sparse Cholesky: CHOLMOD supernodal through SparseCholesky (the project default), or
  // Eigen's SimplicialLLT (AMD), faster on these 2D-mesh systems of a few 10k unknowns.
  enum class LinearSolver { Cholmod, EigenSimplicial } linearSolver = LinearSolver::Cholmod;
  // Inexact Newton with a lagged factor: the numeric factorisation is ~80% of an
  // iteration, and the PSD-projected Hessian changes slowly between iterations, so
  // after a factorisation up to maxLaggedIterations further iterations solve H d = -g
  // by conjugate gradients preconditioned with that (older) factor, accepted when
  // |H d + g| <= pcgRelativeTolerance |g| within maxPcgIterations; otherwise the
  // iteration refactors. CG from zero on an SPD system always gives a descent
  // direction, and the flip-free line search is unchanged. 0 = exact Newton (factor
  // every iteration).
  int maxLaggedIterations = 6;
  int maxPcgIterations = 12;
  double pcgRelativeTolerance = 1e-3;
  int seedFace = -1;  // root of the dual spanning tree; -1: face nearest the centroid
  // Boundary and feature alignment (the smooth counterpart of MIQ's boundary / feature
  // iso-lines): per side of each such edge (l / sides) (1 - cos 4 theta(uv edge)), l the
  // edge length in grid units, times the stage's angle weight and alignmentWeight.
  // Off by default: measured (bench_smooth --features --align W) it does not pay yet.
  // The schedule's cones are not where the features need them, so aligning fights the
  // seams: fandisk at 3000 quads, sharp edges aligned and iso-lines in the finish, gives
  // 13-26 non-quads for W in 0.01..0.1 (with or without the cross field as direction
  // targets) where the unaligned map gives 0; camelhead's boundary at 1000: 8 non-quads
  // instead of 4.
  bool alignBoundary = false;
  std::vector<char> featureEdges;  // per edge: a sharp feature to align (empty: none)
  double alignmentWeight = 1.0;
};

// Plain map -> seamless weights raised from 0.01 to 100 by sqrt(10) per stage -> translation ->
// singularity on -> all raised x10 (seed fig. 1; weights in grid units, SD ~ 4 per unit area).
std::vector<SmoothStage> defaultSmoothSchedule();

struct SmoothTerms {
  double dirichlet = 0, angle = 0, length = 0, translation = 0, singularity = 0, direction = 0;
  double alignment = 0;  // boundary / feature edges (raw: already times alignmentWeight; weighted by angle)
  double total() const { return dirichlet + angle + length + translation + singularity + direction + alignment; }
};

struct SmoothIteration {
  int stage = 0, iteration = 0;       // iteration within the stage (1-based)
  int summary = 0;                    // index into SmoothResult::stages (differs from stage after setStage)
  double energy = 0;                  // after the step (weighted total)
  SmoothTerms terms;                  // weighted, after the step
  double gradientNorm = 0;            // |g|_inf before the step
  double decrement = 0;               // -g.d / 2 before the step
  double stepBound = 0;               // flip-free bound t_max
  double alpha = 0;                   // accepted step (0: none found)
  int halvings = 0;
  double minDet = 0;                  // min over triangles of det J after the step
  int flipped = 0;                    // triangles with det J <= 0 after the step (must be 0)
  double regularization = 0;          // shift used
  double secondsAssembly = 0, secondsFactorization = 0, secondsSolve = 0, secondsLineSearch = 0;
  bool refactored = false;            // a numeric factorisation was done in this iteration
  int pcgIterations = 0;              // CG iterations with a lagged factor (0: direct solve)
  bool converged = false;             // this step ended the stage
};

struct SmoothStageSummary {
  std::string name;
  int iterations = 0;
  double startEnergy = 0, endEnergy = 0;
  SmoothTerms startTerms, endTerms;    // weighted
  SmoothTerms endRaw;                  // unweighted sums at the end
  bool converged = false;
};

// How far the map is from seamless and integral (before any exact finish).
struct SmoothResiduals {
  double maxAngleDegrees = 0;      // |theta_i - theta_j - k 90deg| over cut edges
  double maxLengthRatio = 0;       // | |e_j| / |e_i| - 1 |
  double maxTranslation = 0;       // distance of t_a, t_b (after R^k) to Z^2, max norm
  double maxSingularity = 0;       // distance of singular instances to Z^2, max norm
  int singularVertices = 0;        // vertices whose uv defect is nearest a non-zero quarter turn
  int indexSum4 = 0;               // sum of round(defect / (pi/2)) over those (= 4 chi for closed)
};

struct SmoothResult {
  IntegerGridMap map;              // corner uv in grid units
  double edgeLength = 0;           // h
  int instances = 0, cutEdges = 0;
  std::vector<SmoothStageSummary> stages;
  std::vector<SmoothIteration> history;
  SmoothResiduals residuals;
  std::vector<int> singularVertices;
  int totalIterations = 0;
  int maxFlipped = 0;              // over all accepted iterates (must be 0)
  double minDet = 0;               // over all accepted iterates
  double seconds = 0;
};

class SmoothParametrizer {
 public:
  // Seed 3.1: cut along the complement of a BFS dual spanning tree, isometric layout.
  SmoothParametrizer(const TriMesh& mesh, const SmoothOptions& options = {});
  // Given cut (any; the cut mesh need not be a disk) and initial corner uv in grid units
  // (per halfedge, the corner at to(h) in face(h); corners of one instance must agree),
  // flip-free. For tests and for warm starts.
  SmoothParametrizer(const TriMesh& mesh, const CutGraph& cut, const std::vector<Uv>& cornerUv,
                     const SmoothOptions& options = {});
  ~SmoothParametrizer();
  SmoothParametrizer(SmoothParametrizer&&) noexcept;
  SmoothParametrizer& operator=(SmoothParametrizer&&) noexcept;

  // One Newton iteration of the current stage; moves to the next stage when it
  // converges. Returns false when the schedule is finished (nothing was done).
  bool step();
  // step() until the schedule is finished; returns result().
  SmoothResult run();
  bool finished() const;

  int stage() const;                       // current stage index
  const SmoothWeights& weights() const;    // of the current stage
  void setWeights(const SmoothWeights& w); // takes effect at the next iteration
  void setStage(int stage);                // jump (restarts its iteration count, refreezes)
  void refreeze();                         // re-evaluate seam rotations and singularity weights
  void setDirections(const std::vector<double>& directionAngle);  // comb targets, per face

  double energy() const;                   // current weighted total
  SmoothTerms terms() const;               // weighted
  SmoothTerms rawTerms() const;            // unweighted sums
  SmoothResiduals residuals() const;
  IntegerGridMap map() const;
  SmoothResult result() const;
  const std::vector<SmoothIteration>& history() const;  // every step() so far
  std::vector<double> variables() const;  // (u, v) per instance
  const CutGraph& cut() const;
  const CutMeshTopology& topology() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The seed's cut: every interior edge the BFS dual spanning tree does not cross
// (kind Disk), no pruning.
CutGraph dualTreeComplementCut(const TriMesh& mesh, int seedFace = -1);

}  // namespace quadcage
