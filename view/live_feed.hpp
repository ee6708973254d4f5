#pragma once
// What a live run sends to the page: a scene, then every output sample, then the end. The run's
// thread publishes the sample's numbers (a copy under a mutex: it never waits for a reader and
// formats nothing); the server's threads read from any position and turn them into JSON.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace hybridnav::view {

/// One output sample's numbers, as the run's observer copies them (world frame, m, rad).
struct LiveSample {
  double t_s{0.0};
  double V{0.0};
  std::vector<double> positions;  ///< P (x1, y1, ...)
  std::vector<double> headings;   ///< theta
  std::vector<double> axles;      ///< axle midpoints (x1, y1, ...), when the run has them
  std::vector<double> v_mps;      ///< commanded unicycle speeds, when the sample has a command
  std::vector<double> omega_radps;
  std::vector<double> k;          ///< hybrid: (gamma1, gamma2, chi_1, ...)
};

class LiveFeed {
 public:
  /// The first event: {label, scenario, controller, scene} (view_data.hpp's scene_json).
  void set_scene(std::string scene_json);
  /// One output sample.
  void publish(LiveSample sample);
  /// The run is over; the page then loads data.json (the finished run).
  void finish();

  /// What a reader at position `from` gets: the scene, the samples from `from` on (waits up to
  /// timeout for one when there is none yet) and whether the feed has finished.
  struct Batch {
    std::string scene;
    std::vector<LiveSample> samples;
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
  std::vector<LiveSample> samples_;
  bool finished_{false};
  bool viewer_{false};
};

}  // namespace hybridnav::view
