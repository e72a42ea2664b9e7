#pragma once
// Core's MIQ integer-grid map of the loaded triangle mesh (field stage + MIQ + map
// quality, ParamData.h), computed on a worker thread (LatestRequestJob) so the window
// stays responsive while the solver runs.
#include <memory>

#include "LatestRequestJob.h"
#include "ParamData.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

struct ParamRequest {
  FieldSettings field;
  ParamSettings param;
};

class ParamPreview : public LatestRequestJob<ParamRequest, ParamOutput> {
 public:
  explicit ParamPreview(std::shared_ptr<const TriMesh> mesh)
      : LatestRequestJob([mesh](const ParamRequest& r) { return computeParamView(*mesh, r.field, r.param); }) {}
};

}  // namespace quadcage::viewer
