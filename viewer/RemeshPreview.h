#pragma once
// Core's quad cage of the loaded triangle mesh (field stage + MIQ map + quad extraction
// + quad-mesh quality, CageData.h), computed on a worker thread like ParamPreview so
// the window stays responsive while the solver runs.
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "CageData.h"
#include "ParamPreview.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

// The field under the map and the map's scale: the Cross field and Parametrization
// sections' settings.
using RemeshRequest = ParamRequest;

class RemeshPreview {
 public:
  explicit RemeshPreview(std::shared_ptr<const TriMesh> mesh);
  ~RemeshPreview();  // waits for a running job (core's solver cannot be interrupted)

  // Computes with these settings: now, or after the running job (the latest request
  // wins; requests in between are dropped).
  void request(const RemeshRequest& request);
  // Call once a frame: true when a new result (or a new error) has arrived.
  bool poll();

  bool busy() const { return job_.valid(); }
  const RemeshRequest& running() const { return running_; }
  bool queued() const { return pending_.has_value(); }
  const std::optional<RemeshOutput>& result() const { return result_; }
  const std::string& error() const { return error_; }  // of the last finished job

 private:
  void start(const RemeshRequest& request);

  std::shared_ptr<const TriMesh> mesh_;
  RemeshRequest running_;
  std::optional<RemeshRequest> pending_;
  std::future<RemeshOutput> job_;
  std::optional<RemeshOutput> result_;
  std::string error_;
};

}  // namespace quadcage::viewer
