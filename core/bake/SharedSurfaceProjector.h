#pragma once
// A SurfaceProjector built when first asked for and shared by copies of its holder. The
// session holds one for its mesh (which never changes), so that the cage relaxation
// after each local operation does not build the AABB tree again (42 ms on armadillo's
// 86k faces, against a 50 ms aim for a whole local operation).
#include <atomic>
#include <memory>
#include <mutex>

#include "bake/SurfaceProjector.h"

namespace quadcage {

class SharedSurfaceProjector {
 public:
  // The projector of `mesh`, built on the first call; every call must pass the mesh of
  // the first one. Thread-safe (a preview in the background and the viewer may ask).
  const SurfaceProjector& of(const TriMesh& mesh) const {
    std::call_once(state_->once, [&] {
      state_->projector = std::make_unique<SurfaceProjector>(mesh);
      state_->built = true;
    });
    return *state_->projector;
  }
  bool built() const { return state_->built; }

 private:
  struct State {
    std::once_flag once;
    std::unique_ptr<SurfaceProjector> projector;
    std::atomic<bool> built{false};
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

}  // namespace quadcage
