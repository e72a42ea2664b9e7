#include "mesh/Validation.h"

#include "mesh/SoupAnalysis.h"

namespace quadcage {

const char* toString(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::NonFiniteCoordinate: return "non_finite_coordinate";
    case ProblemKind::IndexOutOfRange: return "index_out_of_range";
    case ProblemKind::DegenerateFace: return "degenerate_face";
    case ProblemKind::ZeroAreaFace: return "zero_area_face";
    case ProblemKind::DuplicateFace: return "duplicate_face";
    case ProblemKind::NonManifoldEdge: return "non_manifold_edge";
    case ProblemKind::NonManifoldVertex: return "non_manifold_vertex";
    case ProblemKind::InconsistentOrientation: return "inconsistent_orientation";
    case ProblemKind::NonOrientable: return "non_orientable";
    case ProblemKind::UnreferencedVertex: return "unreferenced_vertex";
    case ProblemKind::CoincidentVertices: return "coincident_vertices";
    case ProblemKind::Polygon: return "polygon";
  }
  return "unknown";
}

const char* toString(Severity severity) {
  switch (severity) {
    case Severity::Warning: return "warning";
    case Severity::Repaired: return "repaired";
    case Severity::Error: return "error";
  }
  return "unknown";
}

static const char* describe(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::NonFiniteCoordinate: return "NaN or infinite coordinate";
    case ProblemKind::IndexOutOfRange: return "face index past the vertex list (truncated file?)";
    case ProblemKind::DegenerateFace: return "face repeats a vertex or has fewer than 3 vertices";
    case ProblemKind::ZeroAreaFace: return "zero-area face";
    case ProblemKind::DuplicateFace: return "duplicate face";
    case ProblemKind::NonManifoldEdge: return "non-manifold edge (more than two faces on one edge)";
    case ProblemKind::NonManifoldVertex: return "non-manifold vertex (faces around it form several fans)";
    case ProblemKind::InconsistentOrientation: return "faces with inconsistent orientation";
    case ProblemKind::NonOrientable: return "non-orientable surface";
    case ProblemKind::UnreferencedVertex: return "vertices used by no face";
    case ProblemKind::CoincidentVertices: return "coincident vertices";
    case ProblemKind::Polygon: return "polygons (triangulated)";
  }
  return "problem";
}

bool ValidationReport::hasErrors() const {
  for (const auto& p : problems)
    if (p.severity == Severity::Error) return true;
  return false;
}

const MeshProblem* ValidationReport::find(ProblemKind kind) const {
  for (const auto& p : problems)
    if (p.kind == kind) return &p;
  return nullptr;
}

std::string ValidationReport::firstErrorMessage() const {
  for (const auto& p : problems) {
    if (p.severity != Severity::Error) continue;
    std::string text = file + ": " + describe(p.kind);
    if (p.count > 1) text += ", " + std::to_string(p.count) + " times";
    if (p.firstIndex >= 0) text += " (first at " + p.element + " " + std::to_string(p.firstIndex) + ")";
    return text;
  }
  return {};
}

std::string describeProblem(const MeshProblem& problem) { return describe(problem.kind); }

ValidationReport validateSoup(const PolygonSoup& soup, const ValidationOptions& options) {
  return analyzeSoup(soup, options).report;
}

}  // namespace quadcage
