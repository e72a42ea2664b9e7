#pragma once
// Typed error for everything that can be wrong with an input mesh file.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace quadcage {

enum class MeshErrorKind {
  FileNotFound,
  UnknownFormat,
  Unreadable,        // parser failure, truncated file
  Empty,             // no faces
  NonFiniteCoordinate,
  IndexOutOfRange,
  DegenerateFace,    // a face repeats a vertex index
  DuplicateFace,
  NonManifoldEdge,
  NonManifoldVertex,
  NonOrientable,
  NotTriangulable,
  WriteFailed,
};

const char* toString(MeshErrorKind kind);

class MeshError : public std::runtime_error {
 public:
  // element: "face", "vertex" or "edge" when index >= 0.
  MeshError(MeshErrorKind kind, std::string file, std::string message, std::string element = {},
            int64_t index = -1);
  MeshErrorKind kind() const { return kind_; }
  const std::string& file() const { return file_; }
  int64_t index() const { return index_; }

 private:
  MeshErrorKind kind_;
  std::string file_;
  int64_t index_;
};

}  // namespace quadcage
