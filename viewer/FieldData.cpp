#include "FieldData.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "Style.h"
#include "cut/CutGraph.h"
#include "field/FieldConstraints.h"
#include "field/SurfaceGeometry.h"
#include "session/Pipeline.h"

namespace quadcage::viewer {

namespace {

void pushSegment(std::vector<float>& out, const Vec3& a, const Vec3& b, const std::array<float, 3>& colour,
                 float width = 1.0f) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(a[k]));
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(b[k]));
  for (int k = 0; k < 3; ++k) out.push_back(colour[k]);
  out.push_back(width);
}

const std::array<float, 3>& crossColour(ConstraintSource source) {
  switch (source) {
    case ConstraintSource::Boundary: return style::kCrossBoundary;
    case ConstraintSource::Feature: return style::kCrossFeature;
    case ConstraintSource::Curvature: return style::kCrossCurvature;
    case ConstraintSource::User:
    case ConstraintSource::FeatureLine: return style::kCrossUser;
  }
  return style::kCrossFree;
}

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

}  // namespace

std::vector<int> chooseCrossFaces(const std::vector<Vec3>& centroids, const std::vector<double>& areas,
                                  size_t budget, double minCell, double* cellSize) {
  const size_t n = centroids.size();
  if (cellSize) *cellSize = 0;
  if (budget == 0) budget = n;
  if (n <= budget && !(minCell > 0)) {
    std::vector<int> all(n);
    for (size_t i = 0; i < n; ++i) all[i] = static_cast<int>(i);
    return all;
  }

  Vec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  double area = 0;
  for (size_t i = 0; i < n; ++i) {
    lo.minimize(centroids[i]);
    hi.maximize(centroids[i]);
    area += std::isfinite(areas[i]) ? areas[i] : 0.0;
  }
  // About one surface cell of side h per crossing: area / h^2 = budget.
  double h = n > budget ? std::sqrt(std::max(area, 1e-300) / static_cast<double>(budget)) : 0.0;
  if (n > budget && (!(h > 0) || !std::isfinite(h))) h = (hi - lo).norm() / std::sqrt(static_cast<double>(budget));
  h = std::max(h, minCell);
  if (!(h > 0) || !std::isfinite(h)) {  // all centroids in one point: nothing to spread
    std::vector<int> first(std::min(n, budget));
    for (size_t i = 0; i < first.size(); ++i) first[i] = static_cast<int>(i);
    return first;
  }
  auto pick = [&](double side) {
    std::unordered_map<CellKey, std::pair<int, double>, CellHash> best;
    best.reserve(2 * std::min(n, budget));
    for (size_t i = 0; i < n; ++i) {
      const Vec3 q = (centroids[i] - lo) / side;
      const CellKey key{static_cast<int64_t>(std::floor(q[0])), static_cast<int64_t>(std::floor(q[1])),
                        static_cast<int64_t>(std::floor(q[2]))};
      const Vec3 centre(key.x + 0.5, key.y + 0.5, key.z + 0.5);
      const double d = (q - centre).sqrnorm();
      auto [it, inserted] = best.try_emplace(key, static_cast<int>(i), d);
      // Nearest to the cell centre; ties go to the lower face index (i grows).
      if (!inserted && d < it->second.second) it->second = {static_cast<int>(i), d};
    }
    std::vector<int> faces;
    faces.reserve(best.size());
    for (const auto& [key, face] : best) faces.push_back(face.first);
    return faces;
  };
  std::vector<int> chosen = pick(h);
  if (n > budget) {
    // The densest subset within the budget: bracket the side between one that gives
    // too many crosses and one that does not, then bisect (occupied cells do not
    // follow area / side^2 closely near the triangle size).
    double tooSmall = 0;
    for (int attempt = 0; attempt < 16 && chosen.size() > budget; ++attempt) {
      tooSmall = h;
      h *= std::sqrt(static_cast<double>(chosen.size()) / static_cast<double>(budget)) * 1.05;
      chosen = pick(h);
    }
    for (int attempt = 0; attempt < 16 && tooSmall == 0; ++attempt) {
      const double smaller = 0.7 * h;
      if (smaller < minCell) break;
      std::vector<int> candidate = pick(smaller);
      if (candidate.size() > budget) {
        tooSmall = smaller;
      } else {
        h = smaller;
        chosen = std::move(candidate);
      }
    }
    for (int step = 0; step < 8 && tooSmall > 0; ++step) {
      const double mid = 0.5 * (tooSmall + h);
      std::vector<int> candidate = pick(mid);
      if (candidate.size() <= budget) {
        h = mid;
        chosen = std::move(candidate);
      } else {
        tooSmall = mid;
      }
    }
  }
  std::sort(chosen.begin(), chosen.end());
  if (chosen.size() > budget) chosen.resize(budget);  // only if the growth did not converge
  if (cellSize) *cellSize = h;
  return chosen;
}

FieldStageOptions fieldStageOptions(const FieldSettings& settings) {
  FieldStageOptions options;
  options.constraints.alignToBoundary = settings.boundary;
  options.constraints.alignToFeatures = settings.features;
  options.constraints.featureAngleDegrees = settings.featureAngleDegrees;
  options.constraints.useCurvature = settings.curvature;
  options.constraints.curvatureThreshold = settings.curvatureThreshold;
  options.field.solver = settings.solver;
  return options;
}

FieldStage runFieldStageWithCancellation(const TriMesh& mesh, const FieldSettings& settings, int targetFaces,
                                         double edgeLength) {
  const FieldStageOptions options = fieldStageOptions(settings);
  FieldStage stage = runFieldStage(mesh, options);
  if (settings.cancelPairs > 0) {
    MiqOptions miq;
    miq.targetFaces = targetFaces;
    miq.edgeLength = edgeLength > 0 ? edgeLength : 0.0;
    PairCancellationOptions cancel;
    cancel.distance = settings.cancelPairs;
    cancelCloseSingularPairs(mesh, stage, options, miq, cancel);
  }
  return stage;
}

FieldOutput computeFieldView(const TriMesh& mesh, const FieldSettings& settings, size_t crossBudget) {
  return makeFieldView(mesh, settings,
                       runFieldStageWithCancellation(mesh, settings, settings.mapFaces, settings.mapEdgeLength),
                       crossBudget);
}

FieldDrawData makeSessionFieldDraw(const TriMesh& mesh, const SurfaceGeometry& geometry, const LocalState& state,
                                   size_t crossBudget) {
  FieldStage stage;
  stage.geometry = geometry;
  stage.constraints = state.constraints;
  stage.field.field = state.field;
  stage.field.indices = computeFieldIndicesAt(mesh, geometry, state.field, state.singularVertices);
  stage.cut = state.cut;
  return makeFieldView(mesh, FieldSettings{}, stage, crossBudget).draw;
}

FieldOutput makeFieldView(const TriMesh& mesh, const FieldSettings& settings, const FieldStage& stage,
                          size_t crossBudget) {
  const auto start = std::chrono::steady_clock::now();
  FieldOutput out;
  out.settings = settings;
  out.faces = mesh.n_faces();

  const SurfaceGeometry& geometry = stage.geometry;
  const FieldConstraints& constraints = stage.constraints;
  const CrossFieldResult& field = stage.field;
  const CutGraph& cut = stage.cut;

  out.energy = field.energy;
  out.indexSum = field.indices.indexSum;
  out.singularities = static_cast<int>(field.indices.singularities.size());
  out.constraintBoundary = constraints.count(ConstraintSource::Boundary);
  out.constraintFeature = constraints.count(ConstraintSource::Feature);
  out.constraintCurvature = constraints.count(ConstraintSource::Curvature);
  out.constraintUser = constraints.count(ConstraintSource::User);
  out.featureEdges = static_cast<int>(std::count(constraints.featureEdge.begin(), constraints.featureEdge.end(), 1));
  out.diskCutEdges = cut.diskCutEdges;
  out.singularityCutEdges = cut.singularityCutEdges;
  out.integerVariables = field.integerVariables;
  out.cancelledPairs = stage.cancellation.applied ? static_cast<int>(stage.cancellation.plan.pairs.size()) : 0;
  out.singularitiesBeforeCancellation = stage.cancellation.singularitiesBefore;
  out.cancellationMessage = stage.cancellation.message;
  out.fieldSeconds = field.seconds;

  FieldDrawData& draw = out.draw;
  draw.meanEdgeLength = static_cast<float>(geometry.meanEdgeLength);

  // Crosses: through the centroid, along theta and theta + pi/2 of core's field.
  const size_t nf = mesh.n_faces();
  std::vector<Vec3> centroids(nf, Vec3(0.0));
  std::vector<double> areas(nf, 0.0), localEdge(nf, 0.0);
  for (auto f : mesh.faces()) {
    Vec3 c(0.0);
    int corners = 0;
    for (auto v : f.vertices()) {
      c += mesh.point(v);
      ++corners;
    }
    double length = 0;
    int edges = 0;
    for (auto e : f.edges()) {
      length += geometry.edgeLength[e.idx()];
      ++edges;
    }
    centroids[f.idx()] = corners ? c / corners : c;
    areas[f.idx()] = geometry.frames[f.idx()].area;
    localEdge[f.idx()] = edges ? length / edges : geometry.meanEdgeLength;
  }
  std::vector<ConstraintSource> source(nf);
  std::vector<char> constrained(nf, 0);
  for (const FaceDirection& d : constraints.directions) {
    if (d.face < 0 || static_cast<size_t>(d.face) >= nf) continue;
    constrained[d.face] = 1;
    source[d.face] = d.source;
  }
  // Levels of detail: every face (or the budget), then hash cells of sqrt(2) times
  // the side each (about half the crosses), down to a few hundred crosses.
  double cell = 0;
  std::vector<int> faces = chooseCrossFaces(centroids, areas, crossBudget, 0.0, &cell);
  draw.crossFaces = faces.size();
  double spacing = cell > 0 ? cell : geometry.meanEdgeLength;
  double totalArea = 0;
  for (double a : areas) totalArea += std::isfinite(a) ? a : 0.0;
  for (int level = 0; level < 16 && !faces.empty(); ++level) {
    CrossLevel info;
    info.firstSegment = draw.crossSegments();
    // The mean distance between neighbouring crosses, from how many share the area.
    info.spacing = static_cast<float>(std::sqrt(totalArea / static_cast<double>(faces.size())));
    for (int f : faces) {
      const FaceFrame& frame = geometry.frames[f];
      const double theta = field.field.theta[f];
      if (!std::isfinite(theta)) continue;
      // Full arm length 0.45 of the local edge length; a sparse subset gets crosses
      // sized by its spacing instead so it does not look emptier than it is.
      const double length = 0.45 * std::max(localEdge[f], 0.8 * cell);
      const Vec3 centre = centroids[f] + frame.n * (0.03 * localEdge[f]);
      const auto& colour = constrained[f] ? crossColour(source[f]) : style::kCrossFree;
      for (int k = 0; k < 2; ++k) {
        const Vec3 d = directionInFace(frame, theta + k * M_PI_2) * (0.5 * length);
        pushSegment(draw.crosses, centre - d, centre + d, colour, constrained[f] ? 1.8f : 1.0f);
      }
    }
    info.segments = draw.crossSegments() - info.firstSegment;
    draw.crossLevels.push_back(info);
    if (faces.size() < 400) break;
    spacing *= std::sqrt(2.0);
    faces = chooseCrossFaces(centroids, areas, 0, spacing, &cell);
  }

  for (auto e : mesh.edges()) {
    const auto h = e.h0();
    const Vec3 a = mesh.point(h.from()), b = mesh.point(h.to());
    const CutKind kind = static_cast<size_t>(e.idx()) < cut.edgeKind.size() ? cut.edgeKind[e.idx()] : CutKind::None;
    if (kind != CutKind::None)
      pushSegment(draw.cut, a, b, kind == CutKind::Disk ? style::kCutDisk : style::kCutSingularity);
    if (static_cast<size_t>(e.idx()) < constraints.featureEdge.size() && constraints.featureEdge[e.idx()])
      pushSegment(draw.featureEdges, a, b, style::kCrossFeature);
  }

  for (const Singularity& s : field.indices.singularities) {
    const Vec3 p = mesh.point(mesh.vertex_handle(static_cast<unsigned>(s.vertex)));
    const auto colour = style::toFloat(style::singularityRGB8(s.index4));
    for (int k = 0; k < 3; ++k) draw.singularities.push_back(static_cast<float>(p[k]));
    for (int k = 0; k < 3; ++k) draw.singularities.push_back(colour[k]);
    draw.singularities.push_back(s.boundary ? 1.0f : 0.0f);
    auto it = std::find_if(out.counts.begin(), out.counts.end(), [&](const SingularityCount& c) {
      return c.index4 == s.index4 && c.boundary == s.boundary;
    });
    if (it == out.counts.end())
      out.counts.push_back({s.index4, s.boundary, 1});
    else
      ++it->count;
  }
  std::sort(out.counts.begin(), out.counts.end(), [](const SingularityCount& a, const SingularityCount& b) {
    if (a.boundary != b.boundary) return !a.boundary;
    // +1, -1, +2, -2, ...: the common valences 3 and 5 first.
    const int ma = std::abs(a.index4), mb = std::abs(b.index4);
    if (ma != mb) return ma < mb;
    return a.index4 > b.index4;
  });
  out.totalSeconds = stage.secondsGeometry + stage.secondsConstraints + stage.secondsField + stage.secondsCut +
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace quadcage::viewer
