// quadcage subdiv CAGE -o OUT [--levels N] [--limit]: Catmull-Clark refinement.
#include <iostream>
#include <memory>

#include "Commands.h"
#include "mesh/MeshIO.h"
#include "subdiv/Subdivision.h"

namespace quadcage::cli {

namespace {
struct SubdivOptions {
  std::string input;
  std::string output;
  int levels = 2;
  bool limit = false;
};

int runSubdiv(const SubdivOptions& options) {
  if (!isSupportedMeshExtension(options.output)) {
    std::cerr << "error: " << options.output << ": unknown output format (use .obj, .off, .ply or .stl)\n";
    return kUsage;
  }
  PolyMeshLoad cage = loadPolyMesh(options.input);
  for (const auto& repair : cage.repairs) std::cerr << "note: " << options.input << ": " << repair << "\n";
  SubdivisionOptions subdivisionOptions;
  subdivisionOptions.levels = options.levels;
  subdivisionOptions.projectToLimit = options.limit;
  SubdivisionResult refined = subdivide(cage.mesh, subdivisionOptions);
  writeMesh(refined.mesh, options.output);
  std::cerr << "wrote " << options.output << ": " << refined.mesh.n_vertices() << " vertices, "
            << refined.mesh.n_faces() << " faces (level " << options.levels << (options.limit ? ", limit" : "")
            << ")\n";
  return kOk;
}
}  // namespace

void addSubdivCommand(CLI::App& app, RunFunction& run) {
  auto options = std::make_shared<SubdivOptions>();
  CLI::App* cmd = app.add_subcommand("subdiv", "Catmull-Clark subdivision of a quad (or mixed) cage with OpenSubdiv");
  cmd->add_option("cage", options->input, "Cage mesh file (.obj .off .ply .stl)")->required();
  cmd->add_option("-o,--output", options->output, "Output mesh file")->required();
  cmd->add_option("--levels", options->levels, "Uniform refinement levels")->check(CLI::Range(0, 6));
  cmd->add_flag("--limit", options->limit, "Project the refined vertices onto the limit surface");
  cmd->callback([options, &run] { run = [options] { return runSubdiv(*options); }; });
}

}  // namespace quadcage::cli
