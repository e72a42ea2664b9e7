#include "ExtractionMesh.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

namespace quadcage::extract {

namespace {

void buildConnectivity(const ExtractionInput& input, ExtractionMesh& mesh) {
  const int n = static_cast<int>(input.triangles.size());
  mesh.faceCount = n;
  mesh.vertexCount = static_cast<int>(input.positions.size());
  mesh.from.resize(3 * n);
  mesh.opposite.assign(3 * n, -1);
  // Directed edges as sorted (from, to) keys: a sort and binary searches instead of a
  // tree map (bunny, 208k halfedges: 0.1 s -> 0.02 s).
  const auto vertexCount = static_cast<std::uint64_t>(mesh.vertexCount);
  std::vector<std::pair<std::uint64_t, int>> directed;
  directed.reserve(3 * static_cast<size_t>(n));
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = input.triangles[t][k], b = input.triangles[t][(k + 1) % 3];
      if (a < 0 || a >= mesh.vertexCount || b < 0 || b >= mesh.vertexCount || a == b)
        throw std::invalid_argument("extraction: triangle " + std::to_string(t) + " has an invalid vertex index");
      mesh.from[3 * t + k] = a;
      directed.push_back({static_cast<std::uint64_t>(a) * vertexCount + static_cast<std::uint64_t>(b), 3 * t + k});
    }
  std::sort(directed.begin(), directed.end());
  for (size_t i = 1; i < directed.size(); ++i)
    if (directed[i].first == directed[i - 1].first) {
      const int h = directed[i].second;
      throw std::invalid_argument("extraction: edge " + std::to_string(mesh.from[h]) + "-" +
                                  std::to_string(input.triangles[h / 3][(h % 3 + 1) % 3]) +
                                  " is used twice in the same direction (non-manifold or inconsistently oriented)");
    }
  for (const auto& [key, h] : directed) {
    const std::uint64_t a = key / vertexCount, b = key % vertexCount;
    const std::uint64_t reverse = b * vertexCount + a;
    auto it = std::lower_bound(directed.begin(), directed.end(), std::make_pair(reverse, -1));
    if (it != directed.end() && it->first == reverse) mesh.opposite[h] = it->second;
  }
}

// Vertex fans in counter-clockwise order: the next outgoing halfedge after h is
// opposite(prev(h)); a boundary fan starts at the outgoing halfedge without opposite.
void buildFans(ExtractionMesh& mesh, std::vector<std::string>& warnings) {
  std::vector<int> anyOutgoing(mesh.vertexCount, -1), startOutgoing(mesh.vertexCount, -1);
  for (int h = 0; h < 3 * mesh.faceCount; ++h) {
    int v = mesh.from[h];
    if (anyOutgoing[v] < 0) anyOutgoing[v] = h;
    if (mesh.opposite[h] < 0) startOutgoing[v] = h;
  }
  mesh.fan.assign(mesh.vertexCount, {});
  mesh.fanOpen.assign(mesh.vertexCount, 0);
  mesh.halfedgeFanIndex.assign(3 * mesh.faceCount, -1);
  int nonManifold = 0;
  for (int v = 0; v < mesh.vertexCount; ++v) {
    if (anyOutgoing[v] < 0) continue;
    int start = startOutgoing[v] >= 0 ? startOutgoing[v] : anyOutgoing[v];
    mesh.fanOpen[v] = startOutgoing[v] >= 0;
    int h = start;
    do {
      mesh.halfedgeFanIndex[h] = static_cast<int>(mesh.fan[v].size());
      mesh.fan[v].push_back(h);
      h = mesh.opposite[prevOf(h)];
    } while (h >= 0 && h != start && mesh.fan[v].size() <= static_cast<size_t>(3 * mesh.faceCount));
  }
  for (int h = 0; h < 3 * mesh.faceCount; ++h)
    if (mesh.halfedgeFanIndex[h] < 0) ++nonManifold;
  if (nonManifold > 0)
    throw std::invalid_argument("extraction: " + std::to_string(nonManifold) +
                                " corners lie outside their vertex's fan (non-manifold vertex)");
  (void)warnings;
}

using Complex = std::complex<double>;
Complex toComplex(const std::array<double, 2>& uv) { return {uv[0], uv[1]}; }

}  // namespace

ExtractionMesh buildExtractionMesh(const ExtractionInput& input, const ExtractionOptions& options,
                                   ExtractionStats& stats, std::vector<std::string>& warnings) {
  if (input.cornerUv.size() != input.triangles.size())
    throw std::invalid_argument("extraction: one uv triple per triangle is required");
  double largest = 1;
  for (const auto& tri : input.cornerUv)
    for (const auto& uv : tri)
      for (double x : uv) {
        if (!std::isfinite(x)) throw std::invalid_argument("extraction: the map has a non-finite coordinate");
        largest = std::max(largest, std::fabs(x));
      }
  stats.largestCoordinate = largest;
  if (options.coordinateBound > 0) {
    if (options.coordinateBound < largest)
      throw std::invalid_argument("extraction: coordinateBound is below the map's largest coordinate");
    largest = options.coordinateBound;
  }
  ExtractionMesh mesh;
  buildConnectivity(input, mesh);
  buildFans(mesh, warnings);
  stats.triangles = mesh.faceCount;

  // Fixed point with 2^40 units for the largest coordinate (+ translations, hence x4):
  // differences stay below 2^43 and cross products below 2^87, exact in 128 bits.
  int exponent = 40 - static_cast<int>(std::ceil(std::log2(4 * largest + 4)));
  if (exponent < 2) throw std::invalid_argument("extraction: the map's coordinates are too large for exact arithmetic");
  mesh.unit = Fixed(1) << exponent;
  const double unit = static_cast<double>(mesh.unit);

  // One grid automorphism per interior halfedge, from the uv alone.
  const int halfedges = 3 * mesh.faceCount;
  mesh.across.assign(halfedges, Transition{});
  auto uvOf = [&](int h) { return toComplex(input.cornerUv[faceOf(h)][h % 3]); };
  for (int h = 0; h < halfedges; ++h) {
    int o = mesh.opposite[h];
    if (o < 0 || o < h) continue;
    Complex l0 = uvOf(h), l1 = uvOf(nextOf(h)), r0 = uvOf(nextOf(o)), r1 = uvOf(o);
    int rotation = 0;
    if (std::abs(l0 - l1) > 0 && std::abs(r0 - r1) > 0)
      rotation = static_cast<int>(std::lround(2 * std::arg((r0 - r1) / (l0 - l1)) / M_PI)) & 3;
    const Complex turn = std::pow(Complex(0, 1), rotation);
    Complex t = r0 - turn * l0;
    Complex tRounded(std::round(t.real()), std::round(t.imag()));
    double misfit = std::max(std::abs(r0 - turn * l0 - tRounded), std::abs(r1 - turn * l1 - tRounded));
    if (!(misfit <= options.seamTolerance)) ++stats.nonSeamlessEdges;
    Transition T{rotation, {static_cast<Fixed>(tRounded.real()) * mesh.unit, static_cast<Fixed>(tRounded.imag()) * mesh.unit}};
    mesh.across[h] = T;
    mesh.across[o] = T.inverse();
  }
  if (stats.nonSeamlessEdges > 0)
    warnings.push_back(std::to_string(stats.nonSeamlessEdges) + " edges have no grid automorphism within " +
                       std::to_string(options.seamTolerance) + " grid units: the map is not seamless there");

  // One reference value per vertex, propagated around its fan by the transitions.
  mesh.corner.assign(halfedges, FixedPoint{});
  mesh.fanTransition.assign(mesh.vertexCount, {});
  mesh.singular.assign(mesh.vertexCount, 0);
  auto toFixed = [&](double x) {
    double nearest = std::round(x);
    if (std::fabs(x - nearest) <= options.snapTolerance) x = nearest;
    return static_cast<Fixed>(std::llround(x * unit));
  };
  for (int v = 0; v < mesh.vertexCount; ++v) {
    const auto& fan = mesh.fan[v];
    if (fan.empty()) continue;
    auto& transitions = mesh.fanTransition[v];
    transitions.assign(1, Transition{});
    for (size_t k = 0; k + 1 < fan.size(); ++k) transitions.push_back(mesh.across[prevOf(fan[k])].after(transitions[k]));
    const auto& uv0 = input.cornerUv[faceOf(fan[0])][fan[0] % 3];
    FixedPoint ref{toFixed(uv0[0]), toFixed(uv0[1])};
    if (!mesh.fanOpen[v]) {
      Transition holonomy = mesh.across[prevOf(fan.back())].after(transitions.back());
      const FixedPoint t = holonomy.translation;
      switch (holonomy.rotation & 3) {
        case 0:
          if (t.u != 0 || t.v != 0) ++stats.inconsistentHolonomies;
          break;
        case 1: ref = {(t.u - t.v) / 2, (t.u + t.v) / 2}; break;
        case 2: ref = {t.u / 2, t.v / 2}; break;
        default: ref = {(t.u + t.v) / 2, (t.v - t.u) / 2}; break;
      }
      if ((holonomy.rotation & 3) != 0) {
        mesh.singular[v] = 1;
        ++stats.singularVertices;
      }
    }
    for (size_t k = 0; k < fan.size(); ++k) mesh.corner[fan[k]] = transitions[k].apply(ref);
  }
  if (stats.inconsistentHolonomies > 0)
    warnings.push_back(std::to_string(stats.inconsistentHolonomies) +
                       " vertices have a translation as holonomy: the map is not an integer-grid map there");

  mesh.orientation.assign(mesh.faceCount, 0);
  for (int f = 0; f < mesh.faceCount; ++f) {
    mesh.orientation[f] = orient(mesh.corner[3 * f], mesh.corner[3 * f + 1], mesh.corner[3 * f + 2]);
    if (mesh.orientation[f] < 0) ++stats.flippedTriangles;
    if (mesh.orientation[f] == 0) ++stats.degenerateTriangles;
  }
  return mesh;
}

}  // namespace quadcage::extract
