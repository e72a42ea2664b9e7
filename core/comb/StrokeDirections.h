#pragma once
// Directions of a comb stroke (thesis 3.5): per sample, a regression line through the
// k previous and k next samples (those that exist at the stroke's ends), fitted in
// the tangent plane of the sample's face (the neighbours are projected onto it), and
// oriented along the drawing order; per face, the directions of its samples summed
// and turned into one angle constraint.
#include <vector>

#include "comb/StrokeSamples.h"
#include "field/FieldConstraints.h"
#include "field/SurfaceGeometry.h"

namespace quadcage {

struct SampleDirection {
  int face = -1;
  double theta = 0;  // angle in the face frame
  bool valid = false;  // false: all neighbours projected onto one point (no line)
};

// k = 5 is the thesis' smoothing.
std::vector<SampleDirection> strokeSampleDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                    const std::vector<SurfaceSample>& samples, int k = 5);

// One User constraint per face with a valid sample: the angle of the sum of its
// samples' unit directions, stored as FieldConstraints does (mod pi/2 in [0, pi/2),
// snapped). Ascending by face.
std::vector<FaceDirection> strokeConstraints(const SurfaceGeometry& geometry,
                                             const std::vector<SampleDirection>& directions);

}  // namespace quadcage
