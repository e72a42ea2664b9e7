#include "Report.h"

#include <iomanip>

namespace quadcage::cli {

nlohmann::json toJson(const ValidationReport& report) {
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : report.problems) {
    problems.push_back({{"kind", toString(p.kind)},
                        {"severity", toString(p.severity)},
                        {"count", p.count},
                        {"first_index", p.firstIndex},
                        {"element", p.element},
                        {"description", describeProblem(p)}});
  }
  return {{"file", report.file},
          {"file_vertices", report.fileVertices},
          {"file_faces", report.fileFaces},
          {"vertices", report.vertices},
          {"edges", report.edges},
          {"faces", report.faces},
          {"components", report.components},
          {"boundary_loops", report.boundaryLoops},
          {"euler_characteristic", report.eulerCharacteristic},
          {"genus", report.genus},
          {"manifold", report.manifold},
          {"orientable", report.orientable},
          {"signed_volume", report.signedVolume},
          {"bbox_diagonal", report.bboxDiagonal},
          {"valid", !report.hasErrors()},
          {"problems", problems}};
}

void printReport(std::ostream& out, const ValidationReport& report) {
  auto row = [&](const char* name, const auto& value) {
    out << "  " << std::left << std::setw(22) << name << value << "\n";
  };
  out << report.file << "\n";
  row("vertices", report.vertices);
  row("faces (triangles)", report.faces);
  row("edges", report.edges);
  if (report.fileFaces != report.faces || report.fileVertices != report.vertices) {
    row("in file", std::to_string(report.fileVertices) + " vertices, " + std::to_string(report.fileFaces) + " faces");
  }
  row("components", report.components);
  row("boundary loops", report.boundaryLoops);
  row("euler characteristic", report.eulerCharacteristic);
  row("genus", report.genus < 0 ? std::string("undefined (non-manifold)") : std::to_string(report.genus));
  row("manifold", report.manifold ? "yes" : "no");
  row("orientable", report.orientable ? "yes" : "no");
  if (report.boundaryLoops == 0 && report.manifold)
    row("orientation", report.signedVolume >= 0 ? "outward (volume > 0)" : "inward (volume < 0)");
  if (report.problems.empty()) {
    out << "  no problems\n";
    return;
  }
  out << "  problems:\n";
  for (const auto& p : report.problems) {
    out << "    [" << toString(p.severity) << "] " << describeProblem(p) << ": " << p.count;
    if (p.firstIndex >= 0) out << " (first at " << p.element << " " << p.firstIndex << ")";
    out << "\n";
  }
}

}  // namespace quadcage::cli
