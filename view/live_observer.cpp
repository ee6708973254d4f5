#include "view/live_observer.hpp"

#include "controller/controller.hpp"
#include "engine/run_log.hpp"
#include "view/view_data.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace hybridnav::view {

namespace {

template <class Get>
void append(std::string& out, const char* key, std::size_t n, Get get, int decimals) {
  out += ",\"";
  out += key;
  out += "\":[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    out += decimals >= 0 ? fixed_json(get(i), decimals) : short_json(get(i));
  }
  out += ']';
}

}  // namespace

std::string live_scene_json(const worlds::Scenario& scenario, const std::string& dir) {
  engine::RunLog log;
  log.scenario = scenario;
  const std::string controller = engine::controller_label(log);
  nlohmann::json j;
  j["label"] = controller;
  j["scenario"] = scenario.name;
  j["controller"] = controller;
  j["dir"] = dir;
  j["scene"] = scenario_scene_json(scenario);
  return j.dump();
}

std::string live_sample_json(const engine::RunSample& s) {
  const std::size_t n = s.headings.size();
  std::string out = "{\"t\":" + short_json(s.t_s);
  append(out, "x", n, [&](std::size_t i) { return s.positions[2 * i]; }, kPositionDecimals);
  append(out, "y", n, [&](std::size_t i) { return s.positions[2 * i + 1]; }, kPositionDecimals);
  append(out, "th", n, [&](std::size_t i) { return s.headings[i]; }, kPositionDecimals);
  const engine::RunTick* tick = s.tick;
  if (tick && tick->axles.size() == 2 * n) {
    append(out, "ax", n, [&](std::size_t i) { return tick->axles[2 * i]; }, kPositionDecimals);
    append(out, "ay", n, [&](std::size_t i) { return tick->axles[2 * i + 1]; }, kPositionDecimals);
  }
  if (tick && tick->command && tick->command->unicycle.size() == n) {
    append(out, "v", n, [&](std::size_t i) { return tick->command->unicycle[i].v_mps; }, -1);
    append(out, "w", n, [&](std::size_t i) { return tick->command->unicycle[i].omega_radps; }, -1);
  }
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      least = std::min(least, std::hypot(s.positions[2 * i] - s.positions[2 * j], s.positions[2 * i + 1] - s.positions[2 * j + 1]));
    }
  }
  out += ",\"series\":{\"V\":" + short_json(s.V) + ",\"min_pair_distance_m\":" + short_json(least);
  if (tick && tick->state && tick->state->k.size() >= 2) {
    const auto& k = tick->state->k;
    out += ",\"gamma1\":" + short_json(k[0]) + ",\"gamma2\":" + short_json(k[1]);
    for (std::size_t j = 2; j < k.size(); ++j) out += ",\"chi_" + std::to_string(j - 1) + "\":" + short_json(k[j]);
  }
  out += "}}";
  return out;
}

void LiveObserver::on_sample(const engine::RunSample& sample) { feed_->publish(live_sample_json(sample)); }

}  // namespace hybridnav::view
