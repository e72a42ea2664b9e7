#pragma once
// A small deterministic CPU renderer for pictures without a display (quadcage report):
// orthographic view from an azimuth/elevation, z-buffered triangles (polygons split as
// fans), two-sided Lambert shading from a head light, polygon edges as depth-tested
// lines, box-filtered supersampling. Single-threaded, plain double arithmetic: the same
// mesh and options give the same pixels on every run.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct RenderOptions {
  int width = 512, height = 512;
  int supersample = 2;           // samples per pixel along each axis, box-filtered
  double azimuthDegrees = 0;     // about +Y; 0 looks from +Z towards -Z, 90 from +X
  double elevationDegrees = 15;  // camera above the equator
  // The sphere that fills the image (the same for several meshes keeps them aligned);
  // radius <= 0: the mesh's bounding sphere (box centre, half diagonal).
  Vec3 center{0, 0, 0};
  double radius = 0;
  double margin = 1.04;  // the sphere's diameter spans min(width, height) / margin pixels
  bool drawEdges = true;
  double ambient = 0.25;  // shade = albedo * (ambient + (1 - ambient) |n . light|)
  std::array<uint8_t, 3> background{255, 255, 255};
  std::array<uint8_t, 3> surface{196, 200, 206};
  std::array<uint8_t, 3> edge{30, 34, 40};
  // Albedo of a point of a face (overrides `surface`): face index and its (s, t), corner
  // k of a quad at (0,0), (1,0), (1,1), (0,1) as in bake/TextureAtlas.h, interpolated
  // per fan triangle; other polygons get their corners' (s, t) on a circle.
  std::function<std::array<uint8_t, 3>(int face, double s, double t)> faceColor;
};

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;       // rows from the top
  std::vector<float> coverage;    // per pixel: fraction of its samples on the mesh
  std::vector<float> depth;       // per pixel: the nearest sample's depth towards the eye (NaN: none)
  std::vector<int> face;          // per pixel: the face of its centre-most nearest sample (-1: none)
};

RenderedImage renderMesh(const PolyMesh& mesh, const RenderOptions& options);
RenderedImage renderMesh(const TriMesh& mesh, const RenderOptions& options);  // as a PolyMesh, same face order
// Bounding sphere of a mesh's vertices used by faces: (box centre, half diagonal).
std::pair<Vec3, double> boundingSphere(const PolyMesh& mesh);
// The smallest RenderOptions::radius (about `center`) that keeps every vertex of the
// mesh inside the image from each of these views: tighter than the bounding sphere for
// flat or long shapes, and one framing for all views.
double framingRadius(const PolyMesh& mesh, const Vec3& center, const std::vector<double>& azimuthsDegrees,
                     double elevationDegrees);

}  // namespace quadcage
