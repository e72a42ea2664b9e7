#include "SessionOutcome.h"

#include <chrono>

#include "mesh/MeshIO.h"
#include "session/SessionFile.h"

namespace quadcage::cli {

double writeSessionOutcome(const Session& session, const LocalRemeshResult& remesh, const SessionOutcomePaths& paths) {
  if (!remesh.success) return 0;
  const auto start = std::chrono::steady_clock::now();
  saveSession(session, paths.written());
  if (!paths.exportPath.empty()) writeMesh(session.quads, paths.exportPath);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json sessionOutcomeJson(const Session& session, const LocalRemeshResult& m, const SessionOutcomePaths& paths,
                                  double secondsLoad, double secondsSave) {
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : m.failures) failures.push_back(f);
  const bool exported = m.success && !paths.exportPath.empty();
  return {{"session", paths.session},
          {"output", m.success ? nlohmann::json(paths.written()) : nlohmann::json(nullptr)},
          {"export", exported ? nlohmann::json(paths.exportPath) : nlohmann::json(nullptr)},
          {"region_faces", m.regionFaces},
          {"grown", m.grown},
          {"attempts", m.attempts.size()},
          {"rolled_back", m.rolledBack},
          {"success", m.success},
          {"message", m.message},
          {"failures", failures},
          {"singularities", session.state.singularVertices.size()},
          {"quads", {{"faces", session.quads.n_faces()}, {"non_quads", session.state.nonQuadFaces}}},
          {"seconds",
           {{"load", secondsLoad},
            {"region", m.seconds.region},
            {"field", m.seconds.field},
            {"cut", m.seconds.cut},
            {"param", m.seconds.param},
            {"extraction", m.seconds.extraction},
            {"validation", m.seconds.validation},
            {"remesh", m.seconds.total},
            {"save", secondsSave}}}};
}

}  // namespace quadcage::cli
