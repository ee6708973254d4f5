#pragma once
// A live run's observer (engine/run_observer.hpp): every output sample becomes one JSON text on a
// LiveFeed, for the page's server-sent events. It only reads the sample: the run's results are
// the same bytes with and without it.

#include "engine/run_observer.hpp"
#include "view/live_feed.hpp"
#include "worlds/scenario.hpp"

#include <memory>
#include <string>

namespace hybridnav::view {

/// The live page's first event: {label, scenario, controller, dir, scene} of a scenario about to
/// run into dir (the robots at their start poses).
std::string live_scene_json(const worlds::Scenario& scenario, const std::string& dir);

/// The numbers of one output sample (what the observer copies on the run's thread).
LiveSample live_sample(const engine::RunSample& sample);

/// One output sample as the page reads it: {t, x, y, th, [ax, ay], [v, w], series: {V,
/// min_pair_distance_m, [gamma1, gamma2, chi_1...]}} (positions to 1e-5 m). Appended to out.
void append_live_sample_json(std::string& out, const LiveSample& sample);

/// Publishes every output sample of a run to feed (numbers only: the server formats them).
class LiveObserver : public engine::RunObserver {
 public:
  explicit LiveObserver(std::shared_ptr<LiveFeed> feed) : feed_(std::move(feed)) {}
  void on_sample(const engine::RunSample& sample) override;

 private:
  std::shared_ptr<LiveFeed> feed_;
};

}  // namespace hybridnav::view
