#include "subdiv/Subdivision.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <stdexcept>
#include <string>

namespace quadcage {

namespace {

using namespace OpenSubdiv;

// Primvar type for Far::PrimvarRefiner: a 3D point with the interface it expects.
struct Point3 {
  double x = 0, y = 0, z = 0;
  void Clear() { x = y = z = 0; }
  void AddWithWeight(const Point3& p, double w) {
    x += w * p.x;
    y += w * p.y;
    z += w * p.z;
  }
};

Sdc::Options catmarkOptions() {
  Sdc::Options options;
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  options.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_ALL);
  return options;
}

std::unique_ptr<Far::TopologyRefiner> createRefiner(const PolyMesh& cage) {
  std::vector<int> vertsPerFace;
  std::vector<int> faceVerts;
  vertsPerFace.reserve(cage.n_faces());
  for (auto f : cage.faces()) {
    int n = 0;
    for (auto v : f.vertices()) {
      faceVerts.push_back(v.idx());
      ++n;
    }
    vertsPerFace.push_back(n);
  }
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = static_cast<int>(cage.n_vertices());
  descriptor.numFaces = static_cast<int>(cage.n_faces());
  descriptor.numVertsPerFace = vertsPerFace.data();
  descriptor.vertIndicesPerFace = faceVerts.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, catmarkOptions())));
  if (!refiner) throw std::runtime_error("OpenSubdiv could not build the cage topology");
  return refiner;
}

Vec3 toVec3(const double* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

SubdivisionResult subdivide(const PolyMesh& cage, const SubdivisionOptions& options) {
  if (options.levels < 0 || options.levels > 8)
    throw std::invalid_argument("subdivision levels must be in 0..8, got " + std::to_string(options.levels));
  if (cage.n_faces() == 0) throw std::invalid_argument("cannot subdivide a mesh without faces");
  auto refiner = createRefiner(cage);
  Far::TopologyRefiner::UniformOptions uniform(options.levels);
  uniform.fullTopologyInLastLevel = true;  // PrimvarRefiner::Limit needs it
  refiner->RefineUniform(uniform);

  std::vector<Point3> points(static_cast<size_t>(refiner->GetNumVerticesTotal()));
  size_t offset = 0;
  for (auto v : cage.vertices()) {
    const auto& p = cage.point(v);
    points[offset++] = Point3{p[0], p[1], p[2]};
  }
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  Point3* src = points.data();
  for (int level = 1; level <= options.levels; ++level) {
    Point3* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  const Far::TopologyLevel& last = refiner->GetLevel(options.levels);
  const int nv = last.GetNumVertices();

  SubdivisionResult result;
  std::vector<Point3> limit;
  if (options.projectToLimit) {
    limit.resize(static_cast<size_t>(nv));
    std::vector<Point3> du(static_cast<size_t>(nv)), dv(static_cast<size_t>(nv));
    Point3* limitData = limit.data();
    Point3* duData = du.data();
    Point3* dvData = dv.data();
    primvar.Limit(src, limitData, duData, dvData);
    result.limitNormals.resize(static_cast<size_t>(nv));
    for (int i = 0; i < nv; ++i) {
      Vec3 n = cross(Vec3(du[i].x, du[i].y, du[i].z), Vec3(dv[i].x, dv[i].y, dv[i].z));
      double len = n.norm();
      result.limitNormals[i] = len > 0 ? n / len : Vec3(0, 0, 0);
    }
    src = limit.data();
  }
  result.mesh.reserve(static_cast<size_t>(nv), static_cast<size_t>(last.GetNumEdges()),
                      static_cast<size_t>(last.GetNumFaces()));
  for (int i = 0; i < nv; ++i) result.mesh.add_vertex(Vec3(src[i].x, src[i].y, src[i].z));
  std::vector<OpenMesh::VertexHandle> face;
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = last.GetFaceVertices(f);
    face.clear();
    for (int k = 0; k < fv.size(); ++k) face.emplace_back(fv[k]);
    if (!result.mesh.add_face(face).is_valid())
      throw std::runtime_error("subdivided face " + std::to_string(f) + " is not manifold");
  }
  return result;
}

struct LimitEvaluator::Impl {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Bfr::RefinerSurfaceFactory<>> factory;
  std::vector<double> controlPoints;  // xyz per cage vertex
};

LimitEvaluator::LimitEvaluator(const PolyMesh& cage) : impl_(std::make_unique<Impl>()) {
  if (cage.n_faces() == 0) throw std::invalid_argument("cannot evaluate the limit of a mesh without faces");
  impl_->refiner = createRefiner(cage);
  Bfr::SurfaceFactory::Options options;
  options.EnableCaching(false);  // no shared cache: evaluate() stays thread-safe
  impl_->factory = std::make_unique<Bfr::RefinerSurfaceFactory<>>(*impl_->refiner, options);
  impl_->controlPoints.reserve(3 * cage.n_vertices());
  for (auto v : cage.vertices()) {
    const auto& p = cage.point(v);
    impl_->controlPoints.insert(impl_->controlPoints.end(), {p[0], p[1], p[2]});
  }
}

LimitEvaluator::~LimitEvaluator() = default;
LimitEvaluator::LimitEvaluator(LimitEvaluator&&) noexcept = default;
LimitEvaluator& LimitEvaluator::operator=(LimitEvaluator&&) noexcept = default;

int LimitEvaluator::numFaces() const { return impl_->refiner->GetLevel(0).GetNumFaces(); }

std::vector<LimitSample> LimitEvaluator::evaluate(int face, const std::vector<std::array<double, 2>>& st) const {
  if (face < 0 || face >= numFaces()) throw std::out_of_range("limit evaluation: face " + std::to_string(face) + " out of range");
  Bfr::Surface<double> surface;
  if (!impl_->factory->InitVertexSurface(face, &surface) || !surface.IsValid())
    throw std::runtime_error("limit evaluation: face " + std::to_string(face) + " has no limit surface");
  std::vector<double> patchPoints(3 * static_cast<size_t>(surface.GetNumPatchPoints()));
  Bfr::Surface<double>::PointDescriptor desc(3);
  surface.PreparePatchPoints(impl_->controlPoints.data(), desc, patchPoints.data(), desc);
  std::vector<LimitSample> samples(st.size());
  for (size_t i = 0; i < st.size(); ++i) {
    double uv[2] = {st[i][0], st[i][1]};
    double p[3], du[3], dv[3];
    surface.Evaluate(uv, patchPoints.data(), desc, p, du, dv);
    LimitSample& s = samples[i];
    s.position = toVec3(p);
    s.du = toVec3(du);
    s.dv = toVec3(dv);
    Vec3 n = cross(s.du, s.dv);
    double len = n.norm();
    s.normal = len > 0 ? n / len : Vec3(0, 0, 0);
  }
  return samples;
}

LimitSample LimitEvaluator::evaluate(int face, double s, double t) const { return evaluate(face, {{s, t}}).front(); }

}  // namespace quadcage
