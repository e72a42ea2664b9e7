#pragma once
// The session file: one binary file, written atomically (io/AtomicFile.h). Binary and
// not JSON because the state must come back bit for bit (doubles as their 8 bytes, no
// decimal round trip, -0.0 stays -0.0) and a session of a 350k-triangle mesh holds
// millions of numbers. Layout (little endian):
//   8 bytes magic "\x89QCSESS\n" (the high byte and the newline catch text-mode damage)
//   u32 format version, u64 payload size, u64 FNV-1a hash of the payload, payload.
// The payload: settings, mesh lists, LocalState, quad mesh (the undo stack is not
// saved: a loaded session starts without history). Every count is checked against the
// bytes left and against the mesh, so a damaged file is an error, never a crash.
#include <string>

#include "session/Session.h"

namespace quadcage {

// Version 2: the constraints hold the index targets (issue 9) and, after them, the hard
// feature line edges (FieldConstraints::lineEdge). Version 3 appends, after the quad
// mesh, the pair cancellation: settings.cancelPairs (f64) and cancellationTargets (u64
// count, i32 vertex each; their index is 0). Version 2 files still load with the
// cancellation off (cancelPairs 0, what their build used, not SessionSettings' default)
// and are saved as version 3; other versions are refused.
constexpr unsigned kSessionFormatVersion = 3;
constexpr unsigned kOldestSessionFormatVersion = 2;

// Throws std::runtime_error when the file cannot be written (nothing is left behind).
void saveSession(const Session& session, const std::string& path);

// Throws InputFileError (io/InputFileError.h) naming the file: missing, not a session,
// another format version, truncated, checksum mismatch, inconsistent content.
Session loadSession(const std::string& path);

// The bytes saveSession writes (for tests: save -> load -> save is byte-identical).
std::string serializeSession(const Session& session);
Session deserializeSession(const std::string& bytes, const std::string& name);

}  // namespace quadcage
