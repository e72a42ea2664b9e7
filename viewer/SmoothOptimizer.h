#pragma once
// The smooth optimizer on a worker thread (issue 6 item 6): a SmoothParametrizer stepped
// one Newton iteration at a time while "running" (or once per single step), publishing a
// SmoothSnapshot after each iteration so the window shows the map and the energy
// curves live. Weight changes are handed to the worker and applied before its next
// iteration; a new grid resolution rebuilds the parametrizer (paused). "Finish" runs
// the exact integer-grid finish on the current state and shows that map instead.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "SmoothOptimizerData.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

struct SmoothOptimizerSettings {
  int targetFaces = 2000;   // used when edgeLength <= 0
  double edgeLength = 0.0;
  bool operator==(const SmoothOptimizerSettings& o) const {
    return targetFaces == o.targetFaces && edgeLength == o.edgeLength;
  }
};

class SmoothOptimizer {
 public:
  explicit SmoothOptimizer(std::shared_ptr<const TriMesh> mesh);
  ~SmoothOptimizer();  // stops after the running iteration
  SmoothOptimizer(const SmoothOptimizer&) = delete;
  SmoothOptimizer& operator=(const SmoothOptimizer&) = delete;

  void restart(const SmoothOptimizerSettings& settings);  // new parametrizer, paused
  void run();
  void pause();
  void step();                                 // one iteration (when paused)
  void setWeights(const SmoothWeights& weights);  // applied before the next iteration
  void finish();                               // exact finish of the current state

  // Call once a frame: true when a new snapshot (or error) arrived.
  bool poll();
  const std::optional<SmoothSnapshot>& snapshot() const { return shown_; }
  bool running() const;
  bool busy() const;       // an iteration, a rebuild or a finish in progress or queued
  std::string error() const;
  const SmoothOptimizerSettings& settings() const { return settings_; }

 private:
  void loop();

  std::shared_ptr<const TriMesh> mesh_;
  SmoothOptimizerSettings settings_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  // Shared with the worker (under mutex_).
  bool quit_ = false, running_ = false, working_ = false, finishRequested_ = false;
  int steps_ = 0;
  std::optional<SmoothOptimizerSettings> rebuild_;
  std::optional<SmoothWeights> weights_;
  std::optional<SmoothSnapshot> latest_;
  bool fresh_ = false;
  std::string error_;
  // Main thread only.
  std::optional<SmoothSnapshot> shown_;
  std::thread worker_;  // last: started after everything above exists
};

}  // namespace quadcage::viewer
