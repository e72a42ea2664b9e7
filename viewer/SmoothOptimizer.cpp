#include "SmoothOptimizer.h"

#include <exception>

#include "session/SmoothMapStage.h"

namespace quadcage::viewer {

SmoothOptimizer::SmoothOptimizer(std::shared_ptr<const TriMesh> mesh) : mesh_(std::move(mesh)) {
  worker_ = std::thread([this] { loop(); });
}

SmoothOptimizer::~SmoothOptimizer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void SmoothOptimizer::restart(const SmoothOptimizerSettings& settings) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    settings_ = settings;
    rebuild_ = settings;
    running_ = false;
    steps_ = 0;
    weights_.reset();
  }
  wake_.notify_all();
}

void SmoothOptimizer::run() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = true;
  }
  wake_.notify_all();
}

void SmoothOptimizer::pause() {
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = false;
  steps_ = 0;
}

void SmoothOptimizer::step() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++steps_;
  }
  wake_.notify_all();
}

void SmoothOptimizer::setWeights(const SmoothWeights& weights) {
  std::lock_guard<std::mutex> lock(mutex_);
  weights_ = weights;
}

void SmoothOptimizer::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finishRequested_ = true;
  }
  wake_.notify_all();
}

bool SmoothOptimizer::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fresh_) return false;
  fresh_ = false;
  if (latest_) shown_ = std::move(latest_);
  latest_.reset();
  return true;
}

bool SmoothOptimizer::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_;
}

bool SmoothOptimizer::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_ || running_ || steps_ > 0 || rebuild_.has_value() || finishRequested_;
}

std::string SmoothOptimizer::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void SmoothOptimizer::loop() {
  // The parametrizer lives on this thread only; the main thread talks through the
  // flags above.
  std::unique_ptr<SmoothParametrizer> p;
  std::vector<SmoothStage> stages = smoothPanelOptions(1).stages;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] {
      return quit_ || rebuild_ || (p && (finishRequested_ || ((running_ || steps_ > 0) && !p->finished())));
    });
    if (quit_) return;
    working_ = true;
    if (rebuild_) {
      const SmoothOptimizerSettings s = *rebuild_;
      rebuild_.reset();
      lock.unlock();
      std::optional<SmoothSnapshot> snapshot;
      std::string error;
      try {
        p = std::make_unique<SmoothParametrizer>(*mesh_, smoothPanelOptions(s.targetFaces, s.edgeLength));
        snapshot = makeSmoothSnapshot(*mesh_, *p, stages);
      } catch (const std::exception& e) {
        p.reset();
        error = e.what();
      }
      lock.lock();
      latest_ = std::move(snapshot);
      error_ = error;
      fresh_ = true;
      working_ = false;
      continue;
    }
    if (finishRequested_) {
      finishRequested_ = false;
      lock.unlock();
      std::optional<SmoothSnapshot> snapshot = makeSmoothSnapshot(*mesh_, *p, stages);
      std::string error;
      SmoothFinishResult f = finishSmoothParametrizer(*mesh_, *p);
      if (f.success) {
        showExactFinish(*mesh_, f, *snapshot);
      } else {
        error = f.message;
      }
      lock.lock();
      latest_ = std::move(snapshot);
      error_ = error;
      fresh_ = true;
      working_ = false;
      continue;
    }
    std::optional<SmoothWeights> w = weights_;
    weights_.reset();
    if (steps_ > 0) --steps_;
    lock.unlock();
    if (w) p->setWeights(*w);
    const bool stepped = p->step();
    std::optional<SmoothSnapshot> snapshot = makeSmoothSnapshot(*mesh_, *p, stages);
    lock.lock();
    if (!stepped || p->finished()) running_ = false;
    latest_ = std::move(snapshot);
    error_.clear();
    fresh_ = true;
    working_ = false;
  }
}

}  // namespace quadcage::viewer
