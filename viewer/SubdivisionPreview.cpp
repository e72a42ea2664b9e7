#include "SubdivisionPreview.h"

#include <chrono>
#include <exception>

#include "subdiv/Subdivision.h"

namespace quadcage::viewer {

SubdivisionOutput computeSubdivision(const PolyMesh& cage, const SubdivisionSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  SubdivisionOptions options;
  options.levels = settings.level;
  options.projectToLimit = settings.limit;
  SubdivisionResult result = subdivide(cage, options);
  SubdivisionOutput output;
  output.settings = settings;
  output.faces = result.mesh.n_faces();
  output.vertices = result.mesh.n_vertices();
  const bool haveNormals = settings.limit && result.limitNormals.size() == result.mesh.n_vertices();
  output.render = makeRenderData(result.mesh, haveNormals ? &result.limitNormals : nullptr);
  output.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return output;
}

SubdivisionPreview::SubdivisionPreview(std::shared_ptr<const PolyMesh> cage) : cage_(std::move(cage)) {}

SubdivisionPreview::~SubdivisionPreview() {
  if (job_.valid()) job_.wait();
}

void SubdivisionPreview::request(const SubdivisionSettings& settings) {
  // Once wanted, a setting is computed exactly once: now, or after the running job.
  if (settings == wanted_) return;
  wanted_ = settings;
  if (settings.isIdentity()) {
    result_.reset();
    error_.clear();
    return;
  }
  if (!busy()) start(settings);
}

void SubdivisionPreview::start(const SubdivisionSettings& settings) {
  running_ = settings;
  std::shared_ptr<const PolyMesh> cage = cage_;
  job_ = std::async(std::launch::async, [cage, settings] { return computeSubdivision(*cage, settings); });
}

bool SubdivisionPreview::poll() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  bool changed = false;
  try {
    SubdivisionOutput output = job_.get();
    if (output.settings == wanted_) {
      result_ = std::move(output);
      error_.clear();
      changed = true;
    }
  } catch (const std::exception& e) {
    if (running_ == wanted_) {
      result_.reset();
      error_ = e.what();
      changed = true;
    }
  }
  // The user moved on while this job ran: compute what is wanted now.
  if (running_ != wanted_ && !wanted_.isIdentity()) start(wanted_);
  return changed;
}

}  // namespace quadcage::viewer
