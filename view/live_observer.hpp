#pragma once
// A live run's observer (engine/run_observer.hpp): every output sample becomes one JSON text on a
// LiveFeed, for the page's server-sent events. It only reads the sample: the run's results are
// the same bytes with and without it.

#include "engine/run_observer.hpp"
#include "view/live_feed.hpp"
#include "worlds/scenario.hpp"

#include <memory>
#include <string>
#include <vector>

namespace hybridnav::view {

/// The live page's first event: {label, scenario, controller, dir, scene} of a scenario about to
/// run into dir (the robots at their start poses).
std::string live_scene_json(const worlds::Scenario& scenario, const std::string& dir);

/// The numbers of one output sample (what the observer copies on the run's thread).
LiveSample live_sample(const engine::RunSample& sample);

/// Output samples as the page reads them, one JSON object for the lot (a "samples" event):
/// {n, robots, t, x, y, th, [v, w], series: {V, min_pair_distance_m, [gamma1, gamma2, chi_1...]}},
/// each array sample-major ([k * robots + i]) as {"f64"|"f32": BASE64} (view_data.hpp's
/// float_array_json: times and the series in double, poses and speeds in single precision); a
/// part some samples lack is NaN there. No axles: the page draws a robot's body at P - L (cos,
/// sin) theta (the rigid body; the finished run's data.json then has the logged axles), which
/// keeps the stream 2/7 smaller. Appended to out.
void append_live_batch_json(std::string& out, const std::vector<LiveSample>& samples);

/// Publishes every output sample of a run to feed (numbers only: the server formats them).
class LiveObserver : public engine::RunObserver {
 public:
  explicit LiveObserver(std::shared_ptr<LiveFeed> feed) : feed_(std::move(feed)) {}
  void on_sample(const engine::RunSample& sample) override;

 private:
  std::shared_ptr<LiveFeed> feed_;
};

}  // namespace hybridnav::view
