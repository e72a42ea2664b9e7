// quadcage param MESH: the MIQ integer-grid map, its quality and per-stage time.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CagePipeline.h"
#include "MapSizeReport.h"
#include "Commands.h"
#include "mesh/MeshIO.h"
#include "param/MapIO.h"
#include "quality/ConeTurning.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"

namespace quadcage::cli {

namespace {
struct ParamOptions {
  std::string input, output;
  CageScale scale;
  bool json = false;
};

int runParam(const ParamOptions& o) {
  if (!o.output.empty() && std::filesystem::path(o.output).extension() != ".obj")
    throw std::invalid_argument("-o: the map is written as OBJ (texture coordinates per corner): use .obj");
  if (o.scale.faces <= 0 && o.scale.edgeLength <= 0) throw std::invalid_argument("--faces or --edge-length must be positive");
  auto start = std::chrono::steady_clock::now();
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  double secondsLoad = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const MiqCage cage = runMiqMap(load.mesh, o.scale, [](const std::string&, double) {});
  const FieldStage& stage = cage.field;
  const MiqResult& map = cage.map.miq;
  const MapQuality& quality = cage.mapQuality;
  double mapArea = 0;
  for (auto f : load.mesh.faces()) mapArea += std::fabs(uvSignedArea(load.mesh, map.map, f));
  if (!o.output.empty()) writeMapObj(load.mesh, map.map, o.output);
  nlohmann::json j = {
      {"file", o.input},
      {"faces", load.mesh.n_faces()},
      {"edge_length", map.edgeLength},
      {"map_area", mapArea},
      {"singularities", stage.singularVertices.size()},
      {"cancelled_pairs", stage.cancellation.plan.pairs.size()},
      {"singularities_before_cancellation", stage.cancellation.singularitiesBefore},
      {"flipped", quality.flipped},
      {"adaptive", {{"max_ratio", o.scale.adaptive},
                    {"smallest_edge_factor", cage.sizing.smallestEdgeFactor},
                    {"largest_edge_factor", cage.sizing.largestEdgeFactor}}},
      {"flipped_before_stiffening", map.flippedBeforeStiffening},
      {"separated_singular_pairs", map.separatedSingularPairs},
      {"wrong_turning_cones", measureConeTurning(load.mesh, map.map, stage.singularVertices, stage.field.indices.index4).wrongTurning.size()},
      {"cone_turning_repair", {{"wrong_before", map.coneTurning.wrongBefore}, {"repaired", map.coneTurning.repaired}, {"refused", map.coneTurning.refused}, {"solves", map.coneTurning.solves}, {"seconds", map.coneTurning.seconds}}},
      {"size", toJson(cage.map.size)},
      {"degenerate", quality.degenerate},
      {"stiffening_rounds", map.stiffeningRoundsUsed},
      {"seamless_residual", quality.seamlessResidual},
      {"integer_residual", quality.integerResidual},
      {"energy", map.energy},
      {"instances", map.instances},
      {"integer_variables", map.integerVariables},
      {"dropped_constraints", map.droppedConstraints},
      {"distortion",
       {{"conformal", {{"mean", quality.conformal.mean}, {"p95", quality.conformal.p95}, {"max", quality.conformal.max}}},
        {"area", {{"mean", quality.area.mean}, {"p95", quality.area.p95}, {"max", quality.area.max}}}}},
      {"seconds",
       {{"load", secondsLoad},
        {"geometry", stage.secondsGeometry},
        {"constraints", stage.secondsConstraints},
        {"field", stage.secondsField},
        {"cancel_pairs", stage.cancellation.seconds},
        {"cut", stage.secondsCut},
        {"sizing", cage.sizing.seconds},
        {"combing", map.seconds.combing},
        {"assembly", map.seconds.assembly},
        {"solve", map.seconds.solve},
        {"stiffening", map.seconds.stiffening}}}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.input << ": map with edge length " << map.edgeLength << " (" << mapArea << " grid cells)\n"
              << "  flipped " << quality.flipped << " (before stiffening " << map.flippedBeforeStiffening << ", "
              << map.stiffeningRoundsUsed << " rounds), degenerate " << quality.degenerate << "\n"
              << "  seamless residual " << quality.seamlessResidual << ", integer residual " << quality.integerResidual
              << "\n  distortion: conformal mean " << quality.conformal.mean << " p95 " << quality.conformal.p95
              << ", area mean " << quality.area.mean << " p95 " << quality.area.p95 << "\n"
              << "  seconds: " << j["seconds"].dump() << "\n";
  }
  return kOk;
}
}  // namespace

void addParamCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<ParamOptions>();
  CLI::App* cmd = app.add_subcommand("param", "MIQ integer-grid map (seamless, singularities on integers)");
  cmd->add_option("mesh", o->input, "Triangle mesh")->required();
  addCageScaleOptions(*cmd, o->scale, "Sharp feature edges on iso-lines too");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->add_option("-o,--output", o->output, "Write the mesh with the map as per-corner texture coordinates (.obj)");
  cmd->callback([o, &run] { run = [o] { return runParam(*o); }; });
}

}  // namespace quadcage::cli
