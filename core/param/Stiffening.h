#pragma once
// Stiffening weights of the integer-grid map (BZK09 section 5): after a solve that folds,
// the weights w_t of distorted triangles are raised, w_t += min(c * m_t, d), and the map
// is solved again. What m_t is and on which triangles it is raised is the rule.
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

enum class StiffeningRule {
  // libigl: m_t = |L D|_t, the uniform dual Laplacian of the distortion, on every face.
  // It is large wherever the distortion changes (around every cone, on both sides of a
  // fold's border), so most of the raise lands on faces that do not fold (armadillo
  // @2000: ~99% of the raised faces, ~90% of the summed raise), and across re-rounded
  // rounds the weights become a field of stiff patches whose soft gaps fold next
  // (flips per round 138 164 401 808 971).
  DistortionLaplacian,
  // m_t = D_t on the folded faces and their edge neighbours only: the fold and a ring
  // around it get stiffer, the rest of the metric (in which the integers round) stays.
  FoldNeighbourhood,
};

// D_t = |tau s1 / t - 1| + |tau s2 / t - 1| of the Jacobian's singular values s1, s2 and
// the target gradient length t (s times the density), tau = -1 on a folded face.
double stiffeningDistortion(double sigma1, double sigma2, double target, bool folded);

// The increments for one round: per face, distortion D (faces without area: 10, as
// libigl) and folded flags (faces without area never folded). Increments are snapped to
// 2^-20 so that round-off in the map does not reach the weights.
std::vector<double> stiffeningIncrements(const TriMesh& mesh, const std::vector<double>& distortion,
                                         const std::vector<char>& folded, StiffeningRule rule, double rate,
                                         double cap);

}  // namespace quadcage
