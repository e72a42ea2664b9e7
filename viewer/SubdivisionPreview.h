#pragma once
// Catmull-Clark preview of the loaded cage, computed by core's subdivide() on a worker
// thread so the window stays responsive; the viewer only draws what comes back.
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "mesh/MeshTypes.h"
#include "RenderData.h"

namespace quadcage::viewer {

struct SubdivisionSettings {
  int level = 0;           // 0..4 in the viewer
  bool limit = false;      // project onto the limit surface (core's projectToLimit)
  bool operator==(const SubdivisionSettings& o) const { return level == o.level && limit == o.limit; }
  bool operator!=(const SubdivisionSettings& o) const { return !(*this == o); }
  bool isIdentity() const { return level == 0 && !limit; }  // nothing to compute: the cage itself
};

struct SubdivisionOutput {
  SubdivisionSettings settings;
  RenderData render;
  size_t faces = 0;
  size_t vertices = 0;
  double milliseconds = 0;
};

// Synchronous: calls core's subdivide (limit normals used for smooth shading when
// projecting). Throws what core throws (std::invalid_argument, std::runtime_error).
SubdivisionOutput computeSubdivision(const PolyMesh& cage, const SubdivisionSettings& settings);

class SubdivisionPreview {
 public:
  explicit SubdivisionPreview(std::shared_ptr<const PolyMesh> cage);
  ~SubdivisionPreview();  // waits for a running job

  // Asks for these settings; starts a job when needed (one at a time: the latest
  // request runs after the current one).
  void request(const SubdivisionSettings& settings);
  // Call once a frame: true when a new result (or a new error) has arrived.
  bool poll();

  bool busy() const { return job_.valid(); }
  const std::optional<SubdivisionOutput>& result() const { return result_; }
  const std::string& error() const { return error_; }  // of the last finished job
  const SubdivisionSettings& wanted() const { return wanted_; }

 private:
  void start(const SubdivisionSettings& settings);

  std::shared_ptr<const PolyMesh> cage_;
  SubdivisionSettings wanted_;
  SubdivisionSettings running_;
  std::future<SubdivisionOutput> job_;
  std::optional<SubdivisionOutput> result_;
  std::string error_;
};

}  // namespace quadcage::viewer
