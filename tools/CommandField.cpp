// quadcage field MESH: cross field, singularities and cut graph, with per-stage time.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "Commands.h"
#include "cut/CutGraph.h"
#include "field/CrossFieldSolver.h"
#include "io/AtomicFile.h"
#include "mesh/MeshIO.h"
#include <nlohmann/json.hpp>

namespace quadcage::cli {

namespace {
struct FieldCommandOptions {
  std::string input;
  std::string output;
  std::string solver = "miq";
  double featureAngle = 50.0;
  double curvatureThreshold = 0.5;
  bool noCurvature = false;
  bool noFeatures = false;
  bool warmStart = false;
  bool json = false;
  std::string rounding = "multiple";
};

class StageClock {
 public:
  void stage(const std::string& name) {
    auto now = std::chrono::steady_clock::now();
    if (!current_.empty()) seconds_[current_] = std::chrono::duration<double>(now - start_).count();
    current_ = name;
    start_ = now;
  }
  nlohmann::json finish() {
    stage("");
    nlohmann::json j;
    for (const auto& [k, v] : seconds_) j[k] = v;
    return j;
  }

 private:
  std::string current_;
  std::chrono::steady_clock::time_point start_;
  std::map<std::string, double> seconds_;
};

int runField(const FieldCommandOptions& o) {
  if (o.solver != "miq" && o.solver != "complex") throw std::invalid_argument("--field-solver must be miq or complex");
  StageClock clock;
  clock.stage("load");
  TriMeshLoad load = loadTriMesh(o.input);
  for (const auto& r : load.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  const TriMesh& mesh = load.mesh;
  clock.stage("geometry");
  SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  clock.stage("constraints");
  FieldConstraintOptions constraintOptions;
  constraintOptions.featureAngleDegrees = o.featureAngle;
  constraintOptions.curvatureThreshold = o.curvatureThreshold;
  constraintOptions.useCurvature = !o.noCurvature;
  constraintOptions.alignToFeatures = !o.noFeatures;
  FieldConstraints constraints = collectFieldConstraints(mesh, geometry, constraintOptions);
  clock.stage("field");
  CrossFieldOptions fieldOptions;
  fieldOptions.solver = o.solver == "miq" ? FieldSolverKind::Miq : FieldSolverKind::Complex;
  fieldOptions.warmStart = o.warmStart;
  fieldOptions.mixedInteger.rounding = o.rounding == "single"   ? RoundingStrategy::GreedySingle
                                       : o.rounding == "direct" ? RoundingStrategy::Direct
                                                                : RoundingStrategy::GreedyMultiple;
  CrossFieldResult field = computeCrossField(mesh, geometry, constraints, fieldOptions);
  clock.stage("cut");
  std::vector<int> singular;
  for (const auto& s : field.indices.singularities) singular.push_back(s.vertex);
  CutGraph cut = computeCutGraph(mesh, geometry, singular);
  nlohmann::json seconds = clock.finish();

  std::map<int, int> byValence;
  nlohmann::json singularities = nlohmann::json::array();
  for (const auto& s : field.indices.singularities) {
    singularities.push_back({{"vertex", s.vertex}, {"index", s.index4 / 4.0}, {"boundary", s.boundary}});
    if (!s.boundary) ++byValence[valenceOfIndex4(s.index4)];
  }
  nlohmann::json valence;
  for (const auto& [k, v] : byValence) valence[std::to_string(k)] = v;
  nlohmann::json summary = {
      {"file", o.input},
      {"faces", mesh.n_faces()},
      {"euler_characteristic", load.report.eulerCharacteristic},
      {"index_sum", field.indices.indexSum},
      {"solver", toString(fieldOptions.solver)},
      {"energy", field.energy},
      {"singularities", singularities},
      {"interior_singularities_by_valence", valence},
      {"constraints",
       {{"boundary", constraints.count(ConstraintSource::Boundary)},
        {"feature", constraints.count(ConstraintSource::Feature)},
        {"curvature", constraints.count(ConstraintSource::Curvature)},
        {"user", constraints.count(ConstraintSource::User)}}},
      {"integer_variables", field.integerVariables},
      {"rounding_steps", field.solver.roundingSteps},
      {"cut", {{"disk_edges", cut.diskCutEdges}, {"singularity_edges", cut.singularityCutEdges}}},
      {"seconds", seconds}};
  if (!o.output.empty()) {
    nlohmann::json out = summary;
    out["theta"] = field.field.theta;
    out["period_jump"] = field.field.periodJump;
    std::vector<int> kinds;
    for (auto k : cut.edgeKind) kinds.push_back(static_cast<int>(k));
    out["cut_edge_kind"] = kinds;
    writeTextFileAtomically(o.output, out.dump() + "\n");
  }
  if (o.json) {
    std::cout << summary.dump(2) << "\n";
    return kOk;
  }
  std::cout << o.input << ": " << mesh.n_faces() << " faces, euler characteristic "
            << load.report.eulerCharacteristic << "\n";
  std::cout << "  field (" << toString(fieldOptions.solver) << "): energy " << field.energy << ", "
            << field.indices.singularities.size() << " singularities, index sum " << field.indices.indexSum << "\n";
  for (const auto& [k, v] : byValence) std::cout << "    valence " << k << ": " << v << "\n";
  std::cout << "  constraints: boundary " << constraints.count(ConstraintSource::Boundary) << ", feature "
            << constraints.count(ConstraintSource::Feature) << ", curvature "
            << constraints.count(ConstraintSource::Curvature) << "\n";
  std::cout << "  cut graph: " << cut.diskCutEdges << " disk edges, " << cut.singularityCutEdges
            << " singularity edges\n";
  std::cout << "  seconds:";
  for (const auto& [k, v] : seconds.items()) std::cout << " " << k << " " << std::setprecision(3) << v.get<double>();
  std::cout << "\n";
  return kOk;
}
}  // namespace

void addFieldCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<FieldCommandOptions>();
  CLI::App* cmd = app.add_subcommand("field", "Smooth cross field, singularities and cut graph");
  cmd->add_option("mesh", o->input, "Triangle mesh")->required();
  cmd->add_option("--field-solver", o->solver, "miq (mixed-integer, default) or complex (Knoppel et al. 2013)")
      ->check(CLI::IsMember({"miq", "complex"}));
  cmd->add_option("--feature-angle", o->featureAngle, "Dihedral angle (degrees) of sharp feature edges")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--curvature-threshold", o->curvatureThreshold, "Anisotropy needed for a curvature constraint")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-curvature", o->noCurvature, "No principal-curvature constraints");
  cmd->add_flag("--no-features", o->noFeatures, "No sharp-feature constraints");
  cmd->add_flag("--warm-start", o->warmStart, "MIQ: keep the complex field's unambiguous period jumps");
  cmd->add_option("--rounding", o->rounding, "MIQ rounding: single, multiple (default) or direct")
      ->check(CLI::IsMember({"single", "multiple", "direct"}));
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->add_option("-o,--output", o->output, "Write the field (angles, period jumps, cut) as JSON");
  cmd->callback([o, &run] { run = [o] { return runField(*o); }; });
}

}  // namespace quadcage::cli
