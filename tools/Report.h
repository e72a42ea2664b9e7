#pragma once
// Printing validation reports: a human table or JSON for scripts.
#include <nlohmann/json.hpp>
#include <ostream>

#include "mesh/Validation.h"

namespace quadcage::cli {

nlohmann::json toJson(const ValidationReport& report);
void printReport(std::ostream& out, const ValidationReport& report);

}  // namespace quadcage::cli
