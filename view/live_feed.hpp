#pragma once
// What a live run sends to the page: a scene, then one JSON text per output sample, then the end.
// The run's thread publishes (a copy of the text under a mutex: it never waits for a reader); the
// server's threads read from any position and wait for more.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace hybridnav::view {

class LiveFeed {
 public:
  /// The first event: {label, scenario, controller, scene} (view_data.hpp's scene_json).
  void set_scene(std::string scene_json);
  /// One output sample (live_sample.hpp).
  void publish(std::string sample_json);
  /// The run is over; the page then loads data.json (the finished run).
  void finish();

  /// What a reader at position `from` gets: the scene, the samples from `from` on (waits up to
  /// timeout for one when there is none yet) and whether the feed has finished.
  struct Batch {
    std::string scene;
    std::vector<std::string> samples;
    bool finished{false};
  };
  Batch read(std::size_t from, std::chrono::milliseconds timeout);
  std::size_t size() const;

  /// A page opened the feed.
  void viewer_connected();
  /// Waits until a page has opened the feed or timeout passes; true when one has.
  bool wait_for_viewer(std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string scene_;
  std::vector<std::string> samples_;
  bool finished_{false};
  bool viewer_{false};
};

}  // namespace hybridnav::view
