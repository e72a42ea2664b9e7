#pragma once
// Core's MIQ integer-grid map of the loaded triangle mesh (field stage + MIQ + map
// quality, ParamData.h), computed on a worker thread like FieldPreview so the window
// stays responsive while the solver runs.
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "ParamData.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

struct ParamRequest {
  FieldSettings field;
  ParamSettings param;
};

class ParamPreview {
 public:
  explicit ParamPreview(std::shared_ptr<const TriMesh> mesh);
  ~ParamPreview();  // waits for a running job (core's solver cannot be interrupted)

  // Computes with these settings: now, or after the running job (the latest request
  // wins; requests in between are dropped).
  void request(const ParamRequest& request);
  // Call once a frame: true when a new result (or a new error) has arrived.
  bool poll();

  bool busy() const { return job_.valid(); }
  const ParamRequest& running() const { return running_; }
  bool queued() const { return pending_.has_value(); }
  const std::optional<ParamOutput>& result() const { return result_; }
  const std::string& error() const { return error_; }  // of the last finished job

 private:
  void start(const ParamRequest& request);

  std::shared_ptr<const TriMesh> mesh_;
  ParamRequest running_;
  std::optional<ParamRequest> pending_;
  std::future<ParamOutput> job_;
  std::optional<ParamOutput> result_;
  std::string error_;
};

}  // namespace quadcage::viewer
