#pragma once
// Live re-solving while a brush stroke is drawn (issue 7 item 8): the stroke so far is
// brushed against the session as it was at the stroke's start on a worker thread
// (session/BrushPreview.h), one preview at a time, the next as soon as the previous is
// done and the stroke has grown. A running preview whose stroke has since grown by
// half (and a few samples) is cancelled (a cooperative flag core checks between the
// stages), so the next one, on the longer stroke, starts sooner; a cancelled preview
// gives nothing. Nothing goes on the undo stack; on release the last preview is
// committed when it ran on exactly the final samples and options (the same operation a
// non-live stroke runs), else the stroke is brushed as usual.
//
// The session is only read by the worker: the caller must not change it while busy().
#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "CageData.h"
#include "FieldData.h"
#include "session/BrushPreview.h"

namespace quadcage::viewer {

struct LivePreview {
  BrushPreview preview;
  std::optional<CageDrawData> draw;   // the previewed cage (a successful preview)
  std::optional<FieldDrawData> field; // the previewed field overlay (a successful preview)
  std::string error;                  // the brush threw (e.g. a comb stroke with no direction yet)
  double seconds = 0;                 // wall time of the preview job
  bool cancelled = false;
};

struct LiveBrushOptions {
  // Cancel a running preview once the stroke has this many times its samples more...
  double cancelGrowth = 0.5;
  size_t cancelMinSamples = 4;  // ... and at least this many more
  bool field = true;            // also make the field overlay of each preview
};

class LiveBrush {
 public:
  explicit LiveBrush(LiveBrushOptions options = {}) : options_(options) {}
  ~LiveBrush();

  // Starts a preview of `samples` when none runs and the stroke has more samples than
  // the last preview started on; when one runs on a stroke that has since grown enough
  // (LiveBrushOptions), cancels it instead. True when one started.
  bool maybeStart(const Session& session, const std::vector<SurfaceSample>& samples, const BrushOptions& options);
  // The preview that just finished (once), or nullptr; it stays the last preview. A
  // cancelled one is dropped (nullptr, counted by cancelledPreviews()).
  const LivePreview* poll();
  bool busy() const { return job_.valid(); }
  void wait();
  // Asks the running preview to stop (it then gives nothing).
  void cancel();
  // The samples the running preview started on (0 when none runs).
  size_t runningSamples() const { return busy() ? startedSamples_ : 0; }
  // A new stroke: cancels a running preview, waits for it and forgets the last one.
  void reset();
  // The last finished preview when it ran on exactly these samples and options (taken
  // out), else nullopt.
  std::optional<BrushPreview> takeMatching(const std::vector<SurfaceSample>& samples, const BrushOptions& options);

  int strokePreviews() const { return strokePreviews_; }  // finished since reset()
  int totalPreviews() const { return totalPreviews_; }    // finished since start
  int cancelledPreviews() const { return cancelledPreviews_; }  // since start
  const LivePreview* last() const { return last_ ? &*last_ : nullptr; }

 private:
  LiveBrushOptions options_;
  std::future<LivePreview> job_;
  std::shared_ptr<std::atomic<bool>> cancel_;  // of the running job
  std::optional<LivePreview> last_;
  size_t startedSamples_ = 0;
  int strokePreviews_ = 0, totalPreviews_ = 0, cancelledPreviews_ = 0;
};

}  // namespace quadcage::viewer
