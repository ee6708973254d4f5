#include "view/live_observer.hpp"

#include "controller/controller.hpp"
#include "engine/run_folder_contents.hpp"
#include "view/view_data.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridnav::view {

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

void append_live_batch_json(std::string& out, const std::vector<LiveSample>& samples) {
  const std::size_t n = samples.empty() ? 0 : samples.front().headings.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // One column of every sample: per robot (count values each) from part(sample), NaN where a
  // sample lacks it (or has another robot count); none at all when no sample has it.
  const auto column = [&](const char* key, std::size_t count, bool single, auto part, bool always) {
    bool any = always;
    for (const LiveSample& s : samples) any = any || part(s).size() == count;
    if (!any) return;
    std::vector<double> values;
    values.reserve(samples.size() * count);
    for (const LiveSample& s : samples) {
      const std::vector<double>& v = part(s);
      if (v.size() == count)
        values.insert(values.end(), v.begin(), v.end());
      else
        values.insert(values.end(), count, nan);
    }
    out += ",\"";
    out += key;
    out += "\":";
    out += float_array_json(values, single);
  };
  std::vector<double> t, V, least, xs, ys;
  std::size_t k_size = 0;
  for (const LiveSample& s : samples) {
    t.push_back(s.t_s);
    V.push_back(s.V);
    double least_sq = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n && s.positions.size() == 2 * n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double dx = s.positions[2 * i] - s.positions[2 * j], dy = s.positions[2 * i + 1] - s.positions[2 * j + 1];
        least_sq = std::min(least_sq, dx * dx + dy * dy);
      }
    }
    least.push_back(n >= 2 ? std::sqrt(least_sq) : nan);
    k_size = std::max(k_size, s.k.size());
  }
  for (const LiveSample& s : samples) {
    for (std::size_t i = 0; i < n; ++i) {
      const bool whole = s.positions.size() == 2 * n;
      xs.push_back(whole ? s.positions[2 * i] : nan);
      ys.push_back(whole ? s.positions[2 * i + 1] : nan);
    }
  }
  out += "{\"n\":" + std::to_string(samples.size()) + ",\"robots\":" + std::to_string(n) + ",\"t\":";
  out += float_array_json(t, false);
  out += ",\"x\":" + float_array_json(xs, true) + ",\"y\":" + float_array_json(ys, true);
  column(
      "th", n, true, [](const LiveSample& s) -> const std::vector<double>& { return s.headings; }, true);
  column(
      "v", n, true, [](const LiveSample& s) -> const std::vector<double>& { return s.v_mps; }, false);
  column(
      "w", n, true, [](const LiveSample& s) -> const std::vector<double>& { return s.omega_radps; }, false);
  out += ",\"series\":{\"V\":" + float_array_json(V, false);
  out += ",\"min_pair_distance_m\":" + float_array_json(least, false);
  if (k_size >= 2) {
    for (std::size_t j = 0; j < k_size; ++j) {
      std::vector<double> kj;
      for (const LiveSample& s : samples) kj.push_back(j < s.k.size() ? s.k[j] : nan);
      const std::string name = j == 0 ? "gamma1" : j == 1 ? "gamma2" : "chi_" + std::to_string(j - 1);
      out += ",\"" + name + "\":" + float_array_json(kj, false);
    }
  }
  out += "}}";
}

void LiveObserver::on_sample(const engine::RunSample& sample) { feed_->publish(live_sample(sample)); }

}  // namespace hybridnav::view
