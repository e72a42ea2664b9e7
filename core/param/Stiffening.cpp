#include "param/Stiffening.h"

#include <algorithm>
#include <cmath>

#include "field/SurfaceGeometry.h"

namespace quadcage {

double stiffeningDistortion(double sigma1, double sigma2, double target, bool folded) {
  const double tau = folded ? -1.0 : 1.0;
  return std::fabs(tau * sigma1 / target - 1) + std::fabs(tau * sigma2 / target - 1);
}

std::vector<double> stiffeningIncrements(const TriMesh& mesh, const std::vector<double>& distortion,
                                         const std::vector<char>& folded, StiffeningRule rule, double rate,
                                         double cap) {
  std::vector<double> increment(mesh.n_faces(), 0.0);
  for (auto f : mesh.faces()) {
    const size_t i = size_t(f.idx());
    double measure = 0;
    if (rule == StiffeningRule::DistortionLaplacian) {
      double laplacian = 0;
      for (auto g : f.faces()) laplacian += distortion[i] - distortion[size_t(g.idx())];
      measure = std::fabs(laplacian);
    } else {
      bool nearFold = folded[i] != 0;
      for (auto g : f.faces()) nearFold = nearFold || folded[size_t(g.idx())];
      if (!nearFold) continue;
      measure = distortion[i];
    }
    increment[i] = snapToGrid(std::min(rate * measure, cap), std::ldexp(1.0, -20));
  }
  return increment;
}

}  // namespace quadcage
