#pragma once
// Core's cross field, singularities and cut graph of the loaded triangle mesh, computed
// on a worker thread (LatestRequestJob) so the window stays responsive.
#include <memory>

#include "FieldData.h"
#include "LatestRequestJob.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

class FieldPreview : public LatestRequestJob<FieldSettings, FieldOutput> {
 public:
  explicit FieldPreview(std::shared_ptr<const TriMesh> mesh)
      : LatestRequestJob([mesh](const FieldSettings& settings) { return computeFieldView(*mesh, settings); }) {}
};

}  // namespace quadcage::viewer
