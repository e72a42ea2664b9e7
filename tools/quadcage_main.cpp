// The quadcage command-line program. Every error reaches the user as one line on
// stderr and an exit code: 0 ok, 1 bad input, 2 usage, 3 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "Commands.h"
#include "io/InputFileError.h"
#include "mesh/MeshError.h"
#include "solve/MemoryPolicy.h"

int main(int argc, char** argv) {
  using namespace quadcage::cli;
  quadcage::restartWithHugePageMalloc(argv);  // solve/MemoryPolicy.h: same results, fewer page faults
  CLI::App app{"quadcage: triangle meshes to animation-ready quad cages"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "quadcage 0.1.0");
  RunFunction run;
  addInfoCommand(app, run);
  addSubdivCommand(app, run);
  addFieldCommand(app, run);
  addParamCommand(app, run);
  addStatsCommand(app, run);
  addRemeshCommand(app, run);
  addBakeCommand(app, run);
  addReportCommand(app, run);
  addCombCommand(app, run);
  addEditCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "usage error: " << e.what() << " (see quadcage --help)\n";
    return kUsage;
  }
  try {
    return run ? run() : kUsage;
  } catch (const quadcage::MeshError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const quadcage::InputFileError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "usage error: " << e.what() << "\n";
    return kUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "internal error: out of memory\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kInternal;
  }
}
