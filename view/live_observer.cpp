#include "view/live_observer.hpp"

#include "controller/controller.hpp"
#include "engine/run_folder_contents.hpp"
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
    if (decimals >= 0) append_fixed_json(out, get(i), decimals);
    else append_short_json(out, get(i));
  }
  out += ']';
}

}  // namespace

std::string live_scene_json(const worlds::Scenario& scenario, const std::string& dir) {
  engine::RunFolderContents log;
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

LiveSample live_sample(const engine::RunSample& s) {
  LiveSample out;
  out.t_s = s.t_s;
  out.V = s.V;
  out.positions.assign(s.positions.begin(), s.positions.end());
  out.headings.assign(s.headings.begin(), s.headings.end());
  const std::size_t n = s.headings.size();
  if (const engine::RunTick* tick = s.tick) {
    if (tick->axles.size() == 2 * n) out.axles.assign(tick->axles.begin(), tick->axles.end());
    if (tick->command && tick->command->unicycle.size() == n) {
      for (const auto& u : tick->command->unicycle) {
        out.v_mps.push_back(u.v_mps);
        out.omega_radps.push_back(u.omega_radps);
      }
    }
    if (tick->state) out.k = tick->state->k;
  }
  return out;
}

void append_live_sample_json(std::string& out, const LiveSample& s) {
  const std::size_t n = s.headings.size();
  out += "{\"t\":";
  append_short_json(out, s.t_s);
  append(out, "x", n, [&](std::size_t i) { return s.positions[2 * i]; }, kPositionDecimals);
  append(out, "y", n, [&](std::size_t i) { return s.positions[2 * i + 1]; }, kPositionDecimals);
  append(out, "th", n, [&](std::size_t i) { return s.headings[i]; }, kPositionDecimals);
  if (s.axles.size() == 2 * n) {
    append(out, "ax", n, [&](std::size_t i) { return s.axles[2 * i]; }, kPositionDecimals);
    append(out, "ay", n, [&](std::size_t i) { return s.axles[2 * i + 1]; }, kPositionDecimals);
  }
  if (s.v_mps.size() == n) {
    append(out, "v", n, [&](std::size_t i) { return s.v_mps[i]; }, -1);
    append(out, "w", n, [&](std::size_t i) { return s.omega_radps[i]; }, -1);
  }
  double least_sq = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = s.positions[2 * i] - s.positions[2 * j], dy = s.positions[2 * i + 1] - s.positions[2 * j + 1];
      least_sq = std::min(least_sq, dx * dx + dy * dy);
    }
  }
  out += ",\"series\":{\"V\":";
  append_short_json(out, s.V);
  out += ",\"min_pair_distance_m\":";
  append_short_json(out, std::sqrt(least_sq));
  if (s.k.size() >= 2) {
    out += ",\"gamma1\":";
    append_short_json(out, s.k[0]);
    out += ",\"gamma2\":";
    append_short_json(out, s.k[1]);
    for (std::size_t j = 2; j < s.k.size(); ++j) {
      out += ",\"chi_" + std::to_string(j - 1) + "\":";
      append_short_json(out, s.k[j]);
    }
  }
  out += "}}";
}

void LiveObserver::on_sample(const engine::RunSample& sample) { feed_->publish(live_sample(sample)); }

}  // namespace hybridnav::view
