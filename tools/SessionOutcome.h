#pragma once
// What comb and edit do after one local operation on a session: write the session (in
// place or -o) and the --export cage, atomically and only on success, and report the
// fields every operation shares.
#include <nlohmann/json.hpp>
#include <string>

#include "session/Session.h"

namespace quadcage::cli {

struct SessionOutcomePaths {
  std::string session;     // the input session
  std::string output;      // -o, empty: the input session
  std::string exportPath;  // --export, empty: none
  std::string written() const { return output.empty() ? session : output; }
};

// Saves on success; returns the seconds it took (0 when nothing was written).
double writeSessionOutcome(const Session& session, const LocalRemeshResult& remesh, const SessionOutcomePaths& paths);

// session / output / export (null when not written), region_faces, grown, attempts,
// rolled_back, success, message, failures, singularities, quads and seconds (load, the
// local operation's stages, remesh, save).
nlohmann::json sessionOutcomeJson(const Session& session, const LocalRemeshResult& remesh,
                                  const SessionOutcomePaths& paths, double secondsLoad, double secondsSave);

}  // namespace quadcage::cli
