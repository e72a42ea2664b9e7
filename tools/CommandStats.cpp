// quadcage stats QUADS [--reference TRI] [--json]: quality of a quad mesh, and its
// distance to the triangle mesh it stands for.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Commands.h"
#include "mesh/MeshIO.h"
#include "quality/QuadMeshQuality.h"

namespace quadcage::cli {

namespace {
struct StatsOptions {
  std::string input, reference;
  int samples = QuadMeshQualityOptions{}.samplesPerSurface;
  bool json = false;
};

// JSON object keys are strings: {"4": 120, "3": 2}.
nlohmann::json histogramJson(const std::map<int, int>& histogram) {
  nlohmann::json j = nlohmann::json::object();
  for (auto [key, count] : histogram) j[std::to_string(key)] = count;
  return j;
}

std::string histogramText(const std::map<int, int>& histogram) {
  if (histogram.empty()) return "-";
  std::ostringstream s;
  for (auto it = histogram.begin(); it != histogram.end(); ++it)
    s << (it == histogram.begin() ? "" : ", ") << it->first << ": " << it->second;
  return s.str();
}

std::string genusText(int genus) { return genus < 0 ? "undefined (non-manifold)" : std::to_string(genus); }

int runStats(const StatsOptions& o) {
  auto start = std::chrono::steady_clock::now();
  PolyMeshLoad quads = loadPolyMesh(o.input);  // throws MeshError naming the file
  for (const auto& r : quads.repairs) std::cerr << "note: " << o.input << ": " << r << "\n";
  std::unique_ptr<TriMeshLoad> reference;
  if (!o.reference.empty()) {
    reference = std::make_unique<TriMeshLoad>(loadTriMesh(o.reference));
    for (const auto& r : reference->repairs) std::cerr << "note: " << o.reference << ": " << r << "\n";
  }
  double secondsLoad = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  QuadMeshQualityOptions options;
  options.samplesPerSurface = o.samples;
  auto measureStart = std::chrono::steady_clock::now();
  QuadMeshQuality q = measureQuadMeshQuality(quads.mesh, reference ? &reference->mesh : nullptr, options);
  double secondsMeasure = std::chrono::duration<double>(std::chrono::steady_clock::now() - measureStart).count();
  const MeshTopology& t = q.topology;

  nlohmann::json j = {
      {"file", o.input},
      {"faces", t.faces},
      {"vertices", t.vertices},
      {"edges", t.edges},
      {"non_quads", q.nonQuads},
      {"face_size_histogram", histogramJson(q.faceSizeHistogram)},
      {"manifold", t.manifold},
      {"genus", t.genus},
      {"euler_characteristic", t.eulerCharacteristic},
      {"boundary_loops", t.boundaryLoops},
      {"components", t.components},
      {"valence_histogram",
       {{"interior", histogramJson(q.valenceHistogramInterior)}, {"boundary", histogramJson(q.valenceHistogramBoundary)}}},
      {"irregular_vertices", q.irregularVertices},
      {"irregular_boundary_vertices", q.irregularBoundaryVertices},
      {"angle_deviation", {{"mean", q.angleDeviationMean}, {"p95", q.angleDeviationP95}, {"max", q.angleDeviationMax}}},
      {"near_degenerate_quads", q.nearDegenerateQuads},
      {"scaled_jacobian", {{"min", q.scaledJacobianMin}, {"mean", q.scaledJacobianMean}}},
      {"edge_length",
       {{"relative_std", q.edgeLengthRelativeStd},
        {"min_ratio", q.edgeLengthMinRatio},
        {"max_ratio", q.edgeLengthMaxRatio}}}};
  if (reference) {
    j["reference"] = o.reference;
    j["genus_reference"] = q.referenceTopology.genus;
    j["boundary_loops_reference"] = q.referenceTopology.boundaryLoops;
    if (q.hasDistance) {
      j["hausdorff"] = q.hausdorff;
      j["rms"] = q.rms;
      j["hausdorff_quads_to_reference"] = q.hausdorffQuadsToReference;
      j["hausdorff_reference_to_quads"] = q.hausdorffReferenceToQuads;
      j["rms_quads_to_reference"] = q.rmsQuadsToReference;
      j["rms_reference_to_quads"] = q.rmsReferenceToQuads;
      j["reference_bbox_diagonal"] = q.referenceBboxDiagonal;
    }
  }
  j["seconds"] = {{"load", secondsLoad}, {"measure", secondsMeasure}};

  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  auto row = [&](const char* name, const auto& value) {
    std::cout << "  " << std::left << std::setw(26) << name << value << "\n";
  };
  std::cout << o.input << "\n";
  row("faces", t.faces);
  row("non-quads", q.nonQuads);
  row("face sizes", histogramText(q.faceSizeHistogram));
  row("vertices", t.vertices);
  row("edges", t.edges);
  row("components", t.components);
  row("boundary loops", t.boundaryLoops);
  row("euler characteristic", t.eulerCharacteristic);
  row("genus", genusText(t.genus));
  row("manifold", t.manifold ? "yes" : "no");
  row("valence (interior)", histogramText(q.valenceHistogramInterior));
  row("valence (boundary)", histogramText(q.valenceHistogramBoundary));
  row("irregular vertices", std::to_string(q.irregularVertices) + " interior (!= 4), " +
                                std::to_string(q.irregularBoundaryVertices) + " boundary (!= 3)");
  std::ostringstream s;
  s << std::setprecision(4) << q.angleDeviationMean << " / " << q.angleDeviationP95 << " / " << q.angleDeviationMax;
  row("angle dev. mean/p95/max", s.str() + " deg");
  row("near-degenerate quads", q.nearDegenerateQuads);
  s.str("");
  s << q.scaledJacobianMin << " / " << q.scaledJacobianMean;
  row("scaled Jacobian min/mean", s.str());
  s.str("");
  s << q.edgeLengthRelativeStd << " (min " << q.edgeLengthMinRatio << ", max " << q.edgeLengthMaxRatio << " x mean)";
  row("edge length rel. std", s.str());
  if (reference) {
    row("reference", o.reference);
    row("genus / loops (ref.)", genusText(q.referenceTopology.genus) + " / " +
                                    std::to_string(q.referenceTopology.boundaryLoops));
    if (q.hasDistance) {
      s.str("");
      s << q.hausdorff << " (quads->ref " << q.hausdorffQuadsToReference << ", ref->quads "
        << q.hausdorffReferenceToQuads << ")";
      row("Hausdorff / diagonal", s.str());
      s.str("");
      s << q.rms << " (quads->ref " << q.rmsQuadsToReference << ", ref->quads " << q.rmsReferenceToQuads << ")";
      row("RMS / diagonal", s.str());
    } else {
      row("distance", "not measured (a surface without area)");
    }
  }
  row("seconds", j["seconds"].dump());
  return kOk;
}
}  // namespace

void addStatsCommand(CLI::App& app, RunFunction& run) {
  auto o = std::make_shared<StatsOptions>();
  CLI::App* cmd = app.add_subcommand("stats", "Quality of a quad mesh (and its distance to a reference triangle mesh)");
  cmd->add_option("quads", o->input, "Quad (or mixed polygon) mesh file")->required();
  cmd->add_option("--reference", o->reference, "Triangle mesh to measure the distance to");
  cmd->add_option("--samples", o->samples, "Random points per surface for the distances (default 100000)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &run] { run = [o] { return runStats(*o); }; });
}

}  // namespace quadcage::cli
