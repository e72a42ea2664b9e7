#include "LiveBrush.h"

#include <chrono>
#include <exception>
#include <utility>

namespace quadcage::viewer {
namespace {

bool sameSamples(const std::vector<SurfaceSample>& a, const std::vector<SurfaceSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].face != b[i].face || a[i].bary != b[i].bary) return false;
  return true;
}

// What the viewer sets of BrushOptions (the rest is filled in from the session).
bool sameBrush(const BrushOptions& a, const BrushOptions& b) {
  return a.kind == b.kind && a.radius == b.radius && a.keepConstraints == b.keepConstraints && a.k == b.k &&
         a.clearLines == b.clearLines;
}

}  // namespace

LiveBrush::~LiveBrush() {
  cancel();
  wait();
}

bool LiveBrush::maybeStart(const Session& session, const std::vector<SurfaceSample>& samples,
                           const BrushOptions& options) {
  if (busy()) {
    const size_t grown = samples.size() > startedSamples_ ? samples.size() - startedSamples_ : 0;
    if (grown >= options_.cancelMinSamples && grown >= options_.cancelGrowth * static_cast<double>(startedSamples_))
      cancel();
    return false;
  }
  if (samples.size() <= startedSamples_) return false;
  startedSamples_ = samples.size();
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  job_ = std::async(std::launch::async, [&session, samples, options, flag = cancel_, field = options_.field]() {
    LivePreview live;
    const auto start = std::chrono::steady_clock::now();
    auto stop = [&flag] { return flag->load(std::memory_order_relaxed); };
    try {
      live.preview = previewBrush(session, samples, options, stop);
      live.cancelled = live.preview.cancelled;
      if (!live.cancelled && !stop())
        if (std::optional<PolyMesh> quads = previewQuads(session, live.preview)) {
          live.draw = makeCageDrawData(*quads);
          if (field && !stop()) live.field = makeSessionFieldDraw(session.mesh, session.geometry, live.preview.state);
        }
      live.cancelled = live.cancelled || stop();
    } catch (const std::exception& e) {
      live.preview.samples = samples;
      live.preview.options = options;
      live.error = e.what();
    }
    live.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return live;
  });
  return true;
}

const LivePreview* LiveBrush::poll() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return nullptr;
  LivePreview done = job_.get();
  cancel_.reset();
  if (done.cancelled) {
    ++cancelledPreviews_;
    startedSamples_ = 0;  // the next preview may start on any stroke
    return nullptr;
  }
  last_ = std::move(done);
  ++strokePreviews_;
  ++totalPreviews_;
  return &*last_;
}

void LiveBrush::wait() {
  if (job_.valid()) job_.wait();
}

void LiveBrush::cancel() {
  if (cancel_) cancel_->store(true, std::memory_order_relaxed);
}

void LiveBrush::reset() {
  cancel();
  if (job_.valid()) {
    if (job_.get().cancelled) ++cancelledPreviews_;
  }
  cancel_.reset();
  last_.reset();
  startedSamples_ = 0;
  strokePreviews_ = 0;
}

std::optional<BrushPreview> LiveBrush::takeMatching(const std::vector<SurfaceSample>& samples,
                                                    const BrushOptions& options) {
  if (busy() || !last_ || !last_->error.empty() || !sameSamples(last_->preview.samples, samples) ||
      !sameBrush(last_->preview.options, options))
    return std::nullopt;
  std::optional<BrushPreview> taken = std::move(last_->preview);
  last_.reset();
  return taken;
}

}  // namespace quadcage::viewer
