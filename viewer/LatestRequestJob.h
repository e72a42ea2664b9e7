#pragma once
// One computation at a time on a worker thread, for the viewer's previews: a request
// made while a job runs waits for it, and only the latest such request runs (requests
// in between are dropped), so the window stays responsive while core's solvers run.
#include <chrono>
#include <exception>
#include <functional>
#include <future>
#include <optional>
#include <string>
#include <utility>

namespace quadcage::viewer {

template <class Request, class Output>
class LatestRequestJob {
 public:
  using Compute = std::function<Output(const Request&)>;

  explicit LatestRequestJob(Compute compute) : compute_(std::move(compute)) {}
  ~LatestRequestJob() {
    if (job_.valid()) job_.wait();  // core's solvers cannot be interrupted
  }
  LatestRequestJob(const LatestRequestJob&) = delete;
  LatestRequestJob& operator=(const LatestRequestJob&) = delete;

  // Computes with this request: now, or after the running job.
  void request(const Request& request) {
    if (busy()) {
      pending_ = request;
      return;
    }
    start(request);
  }

  // Call once a frame: true when a new result (or a new error) has arrived.
  bool poll() {
    if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    try {
      result_ = job_.get();
      error_.clear();
    } catch (const std::exception& e) {
      result_.reset();
      error_ = e.what();
    } catch (...) {
      result_.reset();
      error_ = "unknown error";
    }
    if (pending_) {
      const Request next = std::move(*pending_);
      pending_.reset();
      start(next);
    }
    return true;
  }

  bool busy() const { return job_.valid(); }
  const Request& running() const { return running_; }
  bool queued() const { return pending_.has_value(); }
  const std::optional<Output>& result() const { return result_; }
  const std::string& error() const { return error_; }  // of the last finished job

 private:
  void start(const Request& request) {
    running_ = request;
    // The compute function is copied into the job: it outlives nothing it captures by
    // value (the previews capture a shared_ptr to the mesh).
    job_ = std::async(std::launch::async, [compute = compute_, request] { return compute(request); });
  }

  Compute compute_;
  Request running_{};
  std::optional<Request> pending_;
  std::future<Output> job_;
  std::optional<Output> result_;
  std::string error_;
};

}  // namespace quadcage::viewer
