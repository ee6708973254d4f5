#pragma once
// `hybridnav run --live`: the view's server started before the run (the page follows every output
// sample through /live), the run's observer, and after the run the finished folder served as
// `hybridnav view` serves it. Ctrl-C during the run stops the run (it fails, as with a time
// limit); after it, Ctrl-C stops the server.

#include "engine/run_observer.hpp"
#include "view/live_observer.hpp"
#include "view/view_server.hpp"
#include "worlds/scenario.hpp"

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace hybridnav::view {

class LiveRun {
 public:
  /// Blocks SIGINT and SIGTERM (taken by a thread of its own from now on) and starts the server;
  /// throws ViewServerError when it cannot listen.
  LiveRun(const worlds::Scenario& scenario, const std::filesystem::path& out_dir, ViewServerSettings options);
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  std::string url() const { return server_->url(); }
  /// Add to RunSettings::observers.
  engine::RunObserver* observer() { return &observer_; }
  /// Set by Ctrl-C: use as RunSettings::cancel.
  const std::atomic<bool>* cancel() const { return &interrupted_; }
  /// Waits until a page has opened the live feed, at most timeout_s (s); true when one has.
  bool wait_for_viewer(double timeout_s) {
    return feed_->wait_for_viewer(std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0)));
  }
  /// The run is over: the page loads the folder's data (when the folder holds a readable run).
  void finished();
  /// Whether Ctrl-C (or SIGTERM) came already.
  bool interrupted() const { return interrupted_; }
  /// Blocks until Ctrl-C (or SIGTERM).
  void wait_for_interrupt();

 private:
  std::filesystem::path out_;
  std::shared_ptr<LiveFeed> feed_;
  LiveObserver observer_;
  std::unique_ptr<ViewServer> server_;
  struct Data {
    std::mutex mutex;
    std::string json;
  };
  std::shared_ptr<Data> data_;
  std::atomic<bool> interrupted_{false};
  std::mutex mutex_;
  std::condition_variable signalled_;
  std::thread signals_;
};

}  // namespace hybridnav::view
