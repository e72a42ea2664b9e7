#pragma once
// The map-size check of runMapStage (param/MapSize.h) in the JSON of param and remesh.
#include <nlohmann/json.hpp>

#include "param/MapSize.h"

namespace quadcage::cli {

inline nlohmann::json toJson(const MapSizeCorrection& size) {
  return {{"requested_area", size.requestedArea},       {"relaxed_area", size.relaxedArea},
          {"prescaled", size.prescaled},                {"first_area", size.firstArea},
          {"first_edge_length", size.firstEdgeLength}, {"second_solve", size.solved},
          {"corrected_area", size.correctedArea},       {"corrected_edge_length", size.correctedEdgeLength},
          {"kept", size.kept},                          {"seconds", size.seconds}};
}

}  // namespace quadcage::cli
