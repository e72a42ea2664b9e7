#include "comb/StrokeDirections.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace quadcage {

std::vector<SampleDirection> strokeSampleDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                    const std::vector<SurfaceSample>& samples, int k) {
  const int n = static_cast<int>(samples.size());
  std::vector<Vec3> points(n);
  for (int i = 0; i < n; ++i) points[i] = samplePoint(mesh, samples[i]);
  std::vector<SampleDirection> result(n);
  for (int i = 0; i < n; ++i) {
    SampleDirection& d = result[i];
    d.face = samples[i].face;
    const FaceFrame& fr = geometry.frames[d.face];
    if (!(fr.area > 0)) continue;
    const int lo = std::max(0, i - k), hi = std::min(n - 1, i + k);
    // Tangent-plane coordinates around the sample (centred for conditioning).
    double mx = 0, my = 0;
    std::vector<std::array<double, 2>> q;
    for (int j = lo; j <= hi; ++j) {
      const Vec3 r = points[j] - points[i];
      q.push_back({dot(r, fr.e1), dot(r, fr.e2)});
      mx += q.back()[0];
      my += q.back()[1];
    }
    mx /= q.size();
    my /= q.size();
    double sxx = 0, syy = 0, sxy = 0;
    for (auto& p : q) {
      const double x = p[0] - mx, y = p[1] - my;
      sxx += x * x;
      syy += y * y;
      sxy += x * y;
    }
    if (!(sxx + syy > 0)) continue;
    // Total least squares: the major axis of the scatter matrix.
    double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    // Along the drawing order: the line's direction points from the first to the last neighbour.
    const double ex = q.back()[0] - q.front()[0], ey = q.back()[1] - q.front()[1];
    if (std::cos(angle) * ex + std::sin(angle) * ey < 0) angle += M_PI;
    d.theta = wrapAngle(angle);
    d.valid = true;
  }
  return result;
}

std::vector<FaceDirection> strokeConstraints(const SurfaceGeometry& geometry,
                                             const std::vector<SampleDirection>& directions) {
  std::map<int, std::array<double, 2>> sums;  // ascending by face
  for (const SampleDirection& d : directions) {
    if (!d.valid) continue;
    auto& s = sums[d.face];
    s[0] += std::cos(d.theta);
    s[1] += std::sin(d.theta);
  }
  std::vector<FaceDirection> result;
  for (auto& [face, s] : sums) {
    if (!(geometry.frames[face].area > 0) || !(s[0] * s[0] + s[1] * s[1] > 0)) continue;
    const double theta = std::atan2(s[1], s[0]);
    double canonical = snapAngle(theta - M_PI_2 * std::floor(theta / M_PI_2));
    if (canonical >= M_PI_2) canonical = 0.0;
    result.push_back({face, canonical, ConstraintSource::User});
  }
  return result;
}

}  // namespace quadcage
