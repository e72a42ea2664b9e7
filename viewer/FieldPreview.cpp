#include "FieldPreview.h"

#include <chrono>
#include <exception>

namespace quadcage::viewer {

FieldPreview::FieldPreview(std::shared_ptr<const TriMesh> mesh) : mesh_(std::move(mesh)) {}

FieldPreview::~FieldPreview() {
  if (job_.valid()) job_.wait();
}

void FieldPreview::request(const FieldSettings& settings) {
  if (busy()) {
    pending_ = settings;
    return;
  }
  start(settings);
}

void FieldPreview::start(const FieldSettings& settings) {
  running_ = settings;
  std::shared_ptr<const TriMesh> mesh = mesh_;
  job_ = std::async(std::launch::async, [mesh, settings] { return computeFieldView(*mesh, settings); });
}

bool FieldPreview::poll() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  try {
    result_ = job_.get();
    error_.clear();
  } catch (const std::exception& e) {
    result_.reset();
    error_ = e.what();
  }
  if (pending_) {
    const FieldSettings next = *pending_;
    pending_.reset();
    start(next);
  }
  return true;
}

}  // namespace quadcage::viewer
