#include "comb/LoopPlacement.h"

#include <algorithm>
#include <sstream>

namespace quadcage {

const char* toString(LoopPlacement placement) {
  switch (placement) {
    case LoopPlacement::Circle: return "circle";
    case LoopPlacement::Spread: return "spread";
    case LoopPlacement::Merged: return "merged";
    case LoopPlacement::Inset: return "inset";
  }
  return "?";
}

bool parseLoopPlacement(const std::string& name, LoopPlacement& out) {
  for (LoopPlacement p : {LoopPlacement::Circle, LoopPlacement::Spread, LoopPlacement::Merged, LoopPlacement::Inset})
    if (name == toString(p)) {
      out = p;
      return true;
    }
  return false;
}

std::vector<LoopPlacement> defaultLoopPlacements() {
  return {LoopPlacement::Circle, LoopPlacement::Spread, LoopPlacement::Inset};
}

bool parseLoopPlacements(const std::string& list, std::vector<LoopPlacement>& out, std::string& why) {
  std::vector<LoopPlacement> result;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    LoopPlacement p;
    if (!parseLoopPlacement(item, p)) {
      why = "unknown loop placement '" + item + "' (circle, spread, merged, inset)";
      return false;
    }
    if (std::find(result.begin(), result.end(), p) != result.end()) {
      why = "loop placement '" + item + "' given twice";
      return false;
    }
    result.push_back(p);
  }
  if (result.empty()) {
    why = "no loop placement given (circle, spread, merged, inset)";
    return false;
  }
  out = std::move(result);
  return true;
}

}  // namespace quadcage
