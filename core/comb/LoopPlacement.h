#pragma once
// The ways a hard loop's cones can be placed in its interior (comb/FeatureLoop.h), as
// a user names them (quadcage edit --loop-placements, FeatureLineOptions).
#include <string>
#include <vector>

namespace quadcage {

enum class LoopPlacement { Circle, Spread, Merged, Inset };
const char* toString(LoopPlacement placement);
// "circle", "spread", "merged", "inset" (toString's names); false for anything else.
bool parseLoopPlacement(const std::string& name, LoopPlacement& out);
// What a hard loop tries unless told otherwise (FeatureLineOptions::loopPlacements):
// Circle, Spread, Inset. Merged puts valence-2 or valence-6 vertices in the cage, which
// an artist rarely wants around an eye: it is opt-in.
std::vector<LoopPlacement> defaultLoopPlacements();

// A comma-separated list of names, in order (e.g. "circle,spread"); false, with `why`,
// for an unknown name, a repeated one or an empty list.
bool parseLoopPlacements(const std::string& list, std::vector<LoopPlacement>& out, std::string& why);

}  // namespace quadcage
