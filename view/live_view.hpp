#pragma once
// A live page of a run stepped by someone else: the view's server (view/view_server.hpp) with a
// live feed, and the observer that fills it. The Python Simulation(live=True) owns one
// (session.add_observer(observer())); `hybridnav run --live` (view/live_run.hpp) builds on it.
// It handles no signal: Ctrl-C stays the program's (Python's KeyboardInterrupt).

#include "engine/run_observer.hpp"
#include "view/live_observer.hpp"
#include "view/view_server.hpp"
#include "worlds/scenario.hpp"

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

namespace hybridnav::view {

class LiveView {
 public:
  /// Starts the server (throws ViewServerError when it cannot listen) with the scenario's scene
  /// (the robots at their start poses) as the page's first event. content.live is set here; dir is
  /// the run folder the page names (may be empty).
  LiveView(const worlds::Scenario& scenario, const std::string& dir, ViewContent content, ViewServerSettings options);
  /// close(), with no wait for the pages.
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// "http://127.0.0.1:PORT/" (also after close()).
  const std::string& url() const { return url_; }
  /// Add to the run's observers (RunSettings::observers, RunSession::add_observer).
  engine::RunObserver* observer() { return &observer_; }
  const std::shared_ptr<LiveFeed>& feed() const { return feed_; }
  /// The run starts again at t = 0: the pages drop what they have and start over.
  void restart();
  /// Ends the feed (the pages keep what they were sent; data_follows: they load data.json), waits
  /// up to grace for the open pages to take the end, then stops the server. Idempotent, and safe
  /// from several threads (Simulation.close() and the interpreter's exit).
  void close(bool data_follows, std::chrono::milliseconds grace);

 private:
  std::string scene_;
  std::string url_;
  std::shared_ptr<LiveFeed> feed_;
  LiveObserver observer_;
  std::mutex close_mutex_;
  std::unique_ptr<ViewServer> server_;
};

}  // namespace hybridnav::view
