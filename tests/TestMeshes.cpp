#include "TestMeshes.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "mesh/MeshIO.h"

namespace quadcage::test {

namespace {
TriMesh fromSoup(PolygonSoup soup) {
  soup.sourcePath = "<generated>";
  return buildTriMesh(soup).mesh;
}
}  // namespace

TriMesh makeGridPatch(int n, double size) {
  PolygonSoup soup;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) soup.positions.push_back({size * i / n, size * j / n, 0.0});
  auto id = [&](int i, int j) { return static_cast<int64_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return fromSoup(soup);
}

TriMesh makeTorus(double R, double r, int nu, int nv) {
  PolygonSoup soup;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      soup.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<int64_t>(((j + nv) % nv) * nu + (i + nu) % nu); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return fromSoup(soup);
}

TriMesh makeCubeSurface(int n, bool sphere) {
  PolygonSoup soup;
  std::map<std::array<long, 3>, int64_t> index;
  auto vertex = [&](std::array<double, 3> p) {
    std::array<long, 3> key{std::lround(p[0] * n), std::lround(p[1] * n), std::lround(p[2] * n)};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    if (sphere) {
      double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      for (double& c : p) c /= l;
    }
    soup.positions.push_back(p);
    return index[key] = static_cast<int64_t>(soup.positions.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int64_t q[4];
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<double, 3> p{};
            p[axis] = sign;
            p[(axis + 1) % 3] = -1.0 + 2.0 * corners[k][0] / n;
            p[(axis + 2) % 3] = -1.0 + 2.0 * corners[k][1] / n;
            q[k] = vertex(p);
          }
          if (sign > 0) {
            soup.faces.push_back({q[0], q[1], q[2]});
            soup.faces.push_back({q[0], q[2], q[3]});
          } else {
            soup.faces.push_back({q[0], q[2], q[1]});
            soup.faces.push_back({q[0], q[3], q[2]});
          }
        }
  return fromSoup(soup);
}

void applyRigidMotion(TriMesh& mesh, const Vec3& axis, double angle, const Vec3& translation) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto v : mesh.vertices()) {
    Vec3 p = mesh.point(v);
    Vec3 rotated = p * c + cross(axis, p) * s + axis * dot(axis, p) * (1 - c);
    mesh.set_point(v, rotated + translation);
  }
}

}  // namespace quadcage::test
