#pragma once
// What a live run sends to the page: a scene, then every output sample, then the end. The run's
// thread publishes the sample's numbers (a copy under a mutex: it never waits for a reader and
// formats nothing); the server's threads read from any position and turn them into JSON.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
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
  std::vector<double> v_mps;      ///< commanded unicycle speeds, when the sample has a command
  std::vector<double> omega_radps;
  std::vector<double> k;  ///< hybrid: (gamma1, gamma2, chi_1, ...)
};

class LiveFeed {
 public:
  /// The first event: {label, scenario, controller, scene} (view_data.hpp's scene_json).
  void set_scene(std::string scene_json);
  /// The run starts again at t = 0 (a Python Simulation's reset()): the samples so far are dropped
  /// and the pages start over from this scene.
  void restart(std::string scene_json);
  /// One output sample.
  void publish(LiveSample sample);
  /// The run is over. data_follows: the page then loads data.json (the finished run folder);
  /// false: it keeps what it was sent (a Python Simulation has no folder).
  void finish(bool data_follows = true);

  /// What a reader at position `from` of generation `generation` gets: the scene, the samples from
  /// `from` on (waits up to timeout for one when there is none yet), whether the feed has finished.
  /// A reader of an older generation gets the new one from 0 (restarted: true).
  struct Batch {
    std::string scene;
    std::vector<LiveSample> samples;
    bool finished{false};
    bool data_follows{true};
    std::uint64_t generation{0};
    bool restarted{false};
  };
  Batch read(std::size_t from, std::uint64_t generation, std::chrono::milliseconds timeout);
  std::size_t size() const;

  /// A page opened the feed (stream_opened) or its stream ended (stream_closed: the end was sent
  /// or the page went away).
  void stream_opened();
  void stream_closed();
  /// Waits until a page has opened the feed or timeout passes; true when one has.
  bool wait_for_viewer(std::chrono::milliseconds timeout);
  /// Waits until no stream is open (every page took the end) or timeout passes; true when none is.
  bool wait_for_streams_closed(std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string scene_;
  std::vector<LiveSample> samples_;
  bool finished_{false};
  bool data_follows_{true};
  std::uint64_t generation_{0};
  bool viewer_{false};
  int open_streams_{0};
};

}  // namespace hybridnav::view
