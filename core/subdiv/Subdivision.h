#pragma once
// Catmull-Clark subdivision of a quad (or mixed) cage through OpenSubdiv.
#include <array>
#include <memory>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct SubdivisionOptions {
  int levels = 2;           // uniform refinement levels (0..8)
  bool projectToLimit = false;  // move refined vertices onto the limit surface
};

struct SubdivisionResult {
  PolyMesh mesh;                       // refined mesh (quads after level >= 1)
  std::vector<Vec3> limitNormals;      // per refined vertex, filled when projectToLimit
};

// Boundary interpolation: edge-and-corner. Throws std::invalid_argument on levels out of range.
SubdivisionResult subdivide(const PolyMesh& cage, const SubdivisionOptions& options = {});

struct LimitSample {
  Vec3 position;
  Vec3 du, dv;   // partial derivatives in the face's (s, t)
  Vec3 normal;   // unit normal (du x dv normalised)
};

// Exact limit-surface evaluation at parameter (s, t) in [0,1]^2 of a face of the cage
// (for a non-quad face, OpenSubdiv's sub-face parameterisation). Builds the
// evaluation tables once; evaluate() is thread-safe.
class LimitEvaluator {
 public:
  explicit LimitEvaluator(const PolyMesh& cage);
  ~LimitEvaluator();
  LimitEvaluator(LimitEvaluator&&) noexcept;
  LimitEvaluator& operator=(LimitEvaluator&&) noexcept;

  LimitSample evaluate(int face, double s, double t) const;
  // Many points of one face (the face's patch is prepared once).
  std::vector<LimitSample> evaluate(int face, const std::vector<std::array<double, 2>>& st) const;
  int numFaces() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
