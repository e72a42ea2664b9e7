#include "RemeshPreview.h"

#include <chrono>
#include <exception>

namespace quadcage::viewer {

RemeshPreview::RemeshPreview(std::shared_ptr<const TriMesh> mesh) : mesh_(std::move(mesh)) {}

RemeshPreview::~RemeshPreview() {
  if (job_.valid()) job_.wait();
}

void RemeshPreview::request(const RemeshRequest& request) {
  if (busy()) {
    pending_ = request;
    return;
  }
  start(request);
}

void RemeshPreview::start(const RemeshRequest& request) {
  running_ = request;
  std::shared_ptr<const TriMesh> mesh = mesh_;
  job_ = std::async(std::launch::async,
                    [mesh, request] { return computeRemeshView(*mesh, request.field, request.param); });
}

bool RemeshPreview::poll() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  try {
    result_ = job_.get();
    error_.clear();
  } catch (const std::exception& e) {
    result_.reset();
    error_ = e.what();
  } catch (...) {
    result_.reset();
    error_ = "unknown error";
  }
  if (pending_) {
    const RemeshRequest next = *pending_;
    pending_.reset();
    start(next);
  }
  return true;
}

}  // namespace quadcage::viewer
