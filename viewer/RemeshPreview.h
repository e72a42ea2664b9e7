#pragma once
// Core's quad cage of the loaded triangle mesh (field stage + MIQ map + quad extraction
// + quad-mesh quality, CageData.h), computed on a worker thread (LatestRequestJob) so
// the window stays responsive while the solver runs.
#include <memory>

#include "CageData.h"
#include "LatestRequestJob.h"
#include "ParamPreview.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

// The field under the map and the map's scale: the Cross field and Parametrization
// sections' settings.
using RemeshRequest = ParamRequest;

class RemeshPreview : public LatestRequestJob<RemeshRequest, RemeshOutput> {
 public:
  explicit RemeshPreview(std::shared_ptr<const TriMesh> mesh)
      : LatestRequestJob([mesh](const RemeshRequest& r) { return computeRemeshView(*mesh, r.field, r.param); }) {}
};

}  // namespace quadcage::viewer
