#include "ParamData.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "quality/MapQuality.h"
#include "session/Pipeline.h"

namespace quadcage::viewer {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void push3(std::vector<float>& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
}

}  // namespace

ParamDrawData makeParamDrawData(const TriMesh& mesh, const IntegerGridMap& map) {
  ParamDrawData out;
  const size_t nf = mesh.n_faces();
  const bool haveUvs = map.cornerUv.size() >= mesh.n_halfedges();

  // Vertex normals for smooth shading: area-weighted face normals (like RenderData).
  std::vector<Vec3> vertexNormal(mesh.n_vertices(), Vec3(0.0));
  for (auto f : mesh.faces()) {
    const auto h = f.halfedge();
    const Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
    const Vec3 n = cross(p1 - p0, p2 - p0);  // length = twice the area
    for (auto v : f.vertices()) vertexNormal[v.idx()] += n;
  }
  for (Vec3& n : vertexNormal) {
    const double length = n.norm();
    n = length > 0 && std::isfinite(length) ? n / length : Vec3(0.0, 0.0, 1.0);
  }

  out.positions.reserve(9 * nf);
  out.normals.reserve(9 * nf);
  out.uvs.reserve(6 * nf);
  out.flags.reserve(3 * nf);
  for (auto f : mesh.faces()) {
    const auto h = f.halfedge();
    const OpenMesh::SmartVertexHandle corner[3] = {h.from(), h.to(), h.next().to()};
    const Vec3 p0 = mesh.point(corner[0]), p1 = mesh.point(corner[1]), p2 = mesh.point(corner[2]);
    const double area3 = 0.5 * cross(p1 - p0, p2 - p0).norm();
    std::array<Uv, 3> uv{Uv{0.0, 0.0}, Uv{0.0, 0.0}, Uv{0.0, 0.0}};
    double areaUv = 0;
    if (haveUvs) {
      uv = faceUvs(mesh, map, f);
      areaUv = uvSignedArea(mesh, map, f);
    }
    // As measureMapQuality: no 3D area or zero uv area first, then the sign.
    float flag = kParamOk;
    if (!(area3 > 0) || areaUv == 0 || !std::isfinite(areaUv)) {
      flag = kParamDegenerate;
      ++out.degenerate;
    } else if (areaUv < 0) {
      flag = kParamFlipped;
      ++out.flipped;
    }
    for (int k = 0; k < 3; ++k) {
      push3(out.positions, mesh.point(corner[k]));
      push3(out.normals, vertexNormal[corner[k].idx()]);
      out.uvs.push_back(static_cast<float>(uv[k][0]));
      out.uvs.push_back(static_cast<float>(uv[k][1]));
      out.flags.push_back(flag);
    }
  }
  return out;
}

ParamOutput computeParamView(const TriMesh& mesh, const FieldSettings& fieldSettings, const ParamSettings& settings,
                             size_t crossBudget) {
  if (!(settings.edgeLength > 0) && settings.targetFaces <= 0)
    throw std::invalid_argument("the map needs a positive target face count or edge length");
  if (!std::isfinite(settings.edgeLength)) throw std::invalid_argument("the map's edge length must be finite");
  const auto start = Clock::now();
  ParamOutput out;
  out.fieldSettings = fieldSettings;
  out.settings = settings;
  out.faces = mesh.n_faces();

  const FieldStage stage = runFieldStageWithCancellation(mesh, fieldSettings, settings.targetFaces, settings.edgeLength);
  MiqOptions miq;
  miq.targetFaces = settings.targetFaces;
  miq.edgeLength = settings.edgeLength > 0 ? settings.edgeLength : 0.0;
  const MiqResult map = runMiqStage(mesh, stage, miq, settings.features);

  auto t = Clock::now();
  const MapQuality quality = measureMapQuality(mesh, map.map, stage.singularVertices);
  for (auto f : mesh.faces()) out.mapArea += std::fabs(uvSignedArea(mesh, map.map, f));
  out.secondsQuality = since(t);

  out.edgeLength = map.edgeLength;
  out.flipped = quality.flipped;
  out.degenerate = quality.degenerate;
  out.flippedBeforeStiffening = map.flippedBeforeStiffening;
  out.stiffeningRounds = map.stiffeningRoundsUsed;
  out.seamlessResidual = quality.seamlessResidual;
  out.integerResidual = quality.integerResidual;
  out.secondsGeometry = stage.secondsGeometry;
  out.secondsConstraints = stage.secondsConstraints;
  out.secondsField = stage.secondsField;
  out.secondsCut = stage.secondsCut;
  out.secondsCombing = map.seconds.combing;
  out.secondsAssembly = map.seconds.assembly;
  out.secondsSolve = map.seconds.solve;
  out.secondsStiffening = map.seconds.stiffening;

  out.draw = makeParamDrawData(mesh, map.map);
  out.field = makeFieldView(mesh, fieldSettings, stage, crossBudget);
  out.secondsTotal = since(start);
  return out;
}

std::string paramTimings(const ParamOutput& out) {
  char text[320];
  std::snprintf(text, sizeof text,
                "geometry %.2f s, constraints %.2f s, field %.2f s, cut %.2f s, combing %.2f s, assembly %.2f s, "
                "solve %.2f s, stiffening %.2f s, quality %.2f s; total %.2f s",
                out.secondsGeometry, out.secondsConstraints, out.secondsField, out.secondsCut, out.secondsCombing,
                out.secondsAssembly, out.secondsSolve, out.secondsStiffening, out.secondsQuality, out.secondsTotal);
  return text;
}

}  // namespace quadcage::viewer
