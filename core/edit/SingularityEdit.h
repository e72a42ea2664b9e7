#pragma once
// Operations on the singularities of a LocalState (issue 9; thesis ch. 3, "index
// constraints"), each one local remeshing operation (LocalRemesh: validate, grow and
// retry, or roll back exactly) on a corridor of faces around the vertices involved:
// - move a singularity from a to b (corridor around the shortest edge path a -> b);
// - merge two or more singularities into one vertex (the sum of their indices);
// - split one of index k/4, |k| >= 2, into two (k/2 each, rounded to quarters);
// - delete a pair of opposite indices.
// The rule for the field solve: the operation sets the indices of the vertices it
// names (a: 0, b: I(a), ...) and every other interior vertex of the (grown) corridor
// keeps its current index (LocalRemeshOptions::keepOtherIndices), so nothing else
// appears, disappears or moves; Poincare-Hopf holds by construction (the targets'
// changes sum to 0), and a request that breaks it is refused before any solve.
// - pin: every interior singularity gets its current index as a stored target, so
//   later strokes cannot move it; unpin clears stored targets. No remeshing.
// A pinned singularity that an operation moves, merges, splits or deletes takes its
// pin along (the stored targets follow the operation's targets).
#include <string>
#include <vector>

#include "local/LocalRemesh.h"

namespace quadcage {

enum class SingularityEditKind { Move, Merge, Split, DeletePair, Pin, Unpin };
const char* toString(SingularityEditKind kind);

struct SingularityEditOptions {
  SingularityEditKind kind = SingularityEditKind::Move;
  // Move, DeletePair: {a, b}; Merge: the singularities (>= 2); Split: {v}; Unpin: the
  // vertices to unpin (empty: all); Pin: the vertices to pin (empty: every singularity).
  std::vector<int> vertices;
  int mergeAt = -1;              // Merge: the vertex (-1: the one nearest the geodesic centre)
  std::vector<int> splitTo;      // Split: {A, B} (empty: along the field at v, splitDistance either side)
  double corridorRadius = 0;     // faces within this distance of the path (<= 0: 2.5 target edge lengths)
  double splitDistance = 0;      // <= 0: one target edge length
  LocalRemeshOptions remesh;     // param.miq: the global map's options; targets set by the operation
  // Unpin without vertices: the stored targets at these vertices stay (not the user's:
  // the session's pair cancellation, Session::cancellationTargets).
  std::vector<int> keepOnUnpinAll;
};

struct SingularityEditResult {
  std::vector<IndexTarget> targets;  // the indices the operation sets (everything else in the corridor keeps its own)
  std::vector<int> path;             // the corridor's spine: vertices of the shortest paths
  int mergeAt = -1;                  // Merge: the vertex chosen
  std::vector<int> splitTo;          // Split: the two vertices chosen
  int pinned = 0, unpinned = 0;      // Pin / Unpin: stored targets added / removed (not the kept ones)
  int boundarySingularities = 0;     // Pin: mesh-boundary singularities (not pinnable)
  LocalRemeshResult remesh;          // success / rolledBack / grown / regionFaces / message / seconds
};

// 4 * index of vertex v in `field` (interior: 4 I0 - sum p; boundary: rounded I_b).
int vertexIndex4(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field, int v);

// `state` changes only on success. Throws std::invalid_argument for a request that
// does not fit the state: a vertex outside the mesh or on its boundary, a vertex that
// is not a singularity where one is needed (or is one where it must not be), a pair
// whose indices do not cancel, a singularity of index +-1/4 to split.
SingularityEditResult editSingularities(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                                        const SingularityEditOptions& options);

}  // namespace quadcage
