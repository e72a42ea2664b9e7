#pragma once
// Core's cross field, singularities and cut graph of the loaded triangle mesh, computed
// on a worker thread (like SubdivisionPreview) so the window stays responsive.
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "FieldData.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

class FieldPreview {
 public:
  explicit FieldPreview(std::shared_ptr<const TriMesh> mesh);
  ~FieldPreview();  // waits for a running job

  // Computes with these settings: now, or after the running job (the latest request
  // wins; requests in between are dropped).
  void request(const FieldSettings& settings);
  // Call once a frame: true when a new result (or a new error) has arrived.
  bool poll();

  bool busy() const { return job_.valid(); }
  const FieldSettings& running() const { return running_; }
  bool queued() const { return pending_.has_value(); }
  const std::optional<FieldOutput>& result() const { return result_; }
  const std::string& error() const { return error_; }  // of the last finished job

 private:
  void start(const FieldSettings& settings);

  std::shared_ptr<const TriMesh> mesh_;
  FieldSettings running_;
  std::optional<FieldSettings> pending_;
  std::future<FieldOutput> job_;
  std::optional<FieldOutput> result_;
  std::string error_;
};

}  // namespace quadcage::viewer
