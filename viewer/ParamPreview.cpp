#include "ParamPreview.h"

#include <chrono>
#include <exception>

namespace quadcage::viewer {

ParamPreview::ParamPreview(std::shared_ptr<const TriMesh> mesh) : mesh_(std::move(mesh)) {}

ParamPreview::~ParamPreview() {
  if (job_.valid()) job_.wait();
}

void ParamPreview::request(const ParamRequest& request) {
  if (busy()) {
    pending_ = request;
    return;
  }
  start(request);
}

void ParamPreview::start(const ParamRequest& request) {
  running_ = request;
  std::shared_ptr<const TriMesh> mesh = mesh_;
  job_ = std::async(std::launch::async, [mesh, request] { return computeParamView(*mesh, request.field, request.param); });
}

bool ParamPreview::poll() {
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
    const ParamRequest next = *pending_;
    pending_.reset();
    start(next);
  }
  return true;
}

}  // namespace quadcage::viewer
