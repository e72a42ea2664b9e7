#include "mesh/MeshError.h"

#include <utility>

namespace quadcage {

const char* toString(MeshErrorKind kind) {
  switch (kind) {
    case MeshErrorKind::FileNotFound: return "file not found";
    case MeshErrorKind::UnknownFormat: return "unknown format";
    case MeshErrorKind::Unreadable: return "unreadable";
    case MeshErrorKind::Empty: return "empty mesh";
    case MeshErrorKind::NonFiniteCoordinate: return "non-finite coordinate";
    case MeshErrorKind::IndexOutOfRange: return "index out of range";
    case MeshErrorKind::DegenerateFace: return "degenerate face";
    case MeshErrorKind::DuplicateFace: return "duplicate face";
    case MeshErrorKind::NonManifoldEdge: return "non-manifold edge";
    case MeshErrorKind::NonManifoldVertex: return "non-manifold vertex";
    case MeshErrorKind::NonOrientable: return "non-orientable";
    case MeshErrorKind::NotTriangulable: return "not triangulable";
    case MeshErrorKind::WriteFailed: return "write failed";
  }
  return "mesh error";
}

static std::string composeMessage(const std::string& file, const std::string& message,
                                  const std::string& element, int64_t index) {
  std::string text = file.empty() ? message : file + ": " + message;
  if (index >= 0 && !element.empty()) text += " (first at " + element + " " + std::to_string(index) + ")";
  return text;
}

MeshError::MeshError(MeshErrorKind kind, std::string file, std::string message, std::string element,
                     int64_t index)
    : std::runtime_error(composeMessage(file, message, element, index)),
      kind_(kind),
      file_(std::move(file)),
      index_(index) {}

}  // namespace quadcage
