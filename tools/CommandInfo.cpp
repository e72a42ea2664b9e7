// quadcage info MESH [--json]: the validation report of a mesh file.
#include <iostream>
#include <memory>

#include "Commands.h"
#include "Report.h"
#include "mesh/MeshIO.h"

namespace quadcage::cli {

namespace {
struct InfoOptions {
  std::string input;
  bool json = false;
};

int runInfo(const InfoOptions& options) {
  PolygonSoup soup = readPolygonSoup(options.input);  // throws MeshError on unreadable files
  ValidationReport report = validateSoup(soup);
  if (options.json) {
    std::cout << toJson(report).dump(2) << "\n";
  } else {
    printReport(std::cout, report);
  }
  if (report.hasErrors()) {
    std::cerr << "error: " << report.firstErrorMessage() << "\n";
    return kBadInput;
  }
  if (report.faces == 0) {
    std::cerr << "error: " << options.input << ": no faces\n";
    return kBadInput;
  }
  return kOk;
}
}  // namespace

void addInfoCommand(CLI::App& app, RunFunction& run) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print the validation report of a mesh (exit 1 if it cannot be used)");
  cmd->add_option("mesh", options->input, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_flag("--json", options->json, "Print one JSON object instead of a table");
  cmd->callback([options, &run] { run = [options] { return runInfo(*options); }; });
}

}  // namespace quadcage::cli
