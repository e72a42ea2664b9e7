#pragma once
// Live re-solving while a brush stroke is drawn (issue 7 item 8): the stroke so far is
// brushed against the session as it was at the stroke's start on a worker thread
// (session/BrushPreview.h), one preview at a time, the next as soon as the previous is
// done and the stroke has grown. Nothing goes on the undo stack; on release the last
// preview is committed when it ran on exactly the final samples and options (the same
// operation a non-live stroke runs), else the stroke is brushed as usual.
//
// The session is only read by the worker: the caller must not change it while busy().
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "CageData.h"
#include "session/BrushPreview.h"

namespace quadcage::viewer {

struct LivePreview {
  BrushPreview preview;
  std::optional<CageDrawData> draw;  // the previewed cage (a successful preview)
  std::string error;                 // the brush threw (e.g. a comb stroke with no direction yet)
  double seconds = 0;                // wall time of the preview job
};

class LiveBrush {
 public:
  ~LiveBrush();

  // Starts a preview of `samples` when none runs and the stroke has more samples than
  // the last preview started on. True when one started.
  bool maybeStart(const Session& session, const std::vector<SurfaceSample>& samples, const BrushOptions& options);
  // The preview that just finished (once), or nullptr; it stays the last preview.
  const LivePreview* poll();
  bool busy() const { return job_.valid(); }
  void wait();
  // A new stroke: waits for a running preview and forgets the last one.
  void reset();
  // The last finished preview when it ran on exactly these samples and options (taken
  // out), else nullopt.
  std::optional<BrushPreview> takeMatching(const std::vector<SurfaceSample>& samples, const BrushOptions& options);

  int strokePreviews() const { return strokePreviews_; }  // finished since reset()
  int totalPreviews() const { return totalPreviews_; }    // finished since start
  const LivePreview* last() const { return last_ ? &*last_ : nullptr; }

 private:
  std::future<LivePreview> job_;
  std::optional<LivePreview> last_;
  size_t startedSamples_ = 0;
  int strokePreviews_ = 0, totalPreviews_ = 0;
};

}  // namespace quadcage::viewer
