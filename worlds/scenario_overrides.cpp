#include "worlds/scenario_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace hybridnav::worlds {

ScenarioOverride parse_override(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument("override '" + std::string(text) + "' is not of the form key.path=value");
  }
  return ScenarioOverride{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

// Applies one override to the YAML tree, creating maps on the way.
void apply_override(YAML::Node root, const ScenarioOverride& o) {
  std::vector<std::pair<std::string, long>> steps;  // key, list index (-1 none)
  std::string key;
  const std::string& p = o.key_path;
  for (std::size_t i = 0; i <= p.size(); ++i) {
    if (i == p.size() || p[i] == '.') {
      if (key.empty()) throw std::invalid_argument("override '" + p + "': empty key in path");
      long index = -1;
      const auto br = key.find('[');
      if (br != std::string::npos) {
        if (key.back() != ']') throw std::invalid_argument("override '" + p + "': malformed index");
        const std::string num = key.substr(br + 1, key.size() - br - 2);
        long v = 0;
        const auto res = std::from_chars(num.data(), num.data() + num.size(), v);
        if (num.empty() || res.ec != std::errc() || res.ptr != num.data() + num.size() || v < 1) {
          throw std::invalid_argument("override '" + p + "': list index must count from 1");
        }
        index = v - 1;
        key = key.substr(0, br);
      }
      steps.emplace_back(key, index);
      key.clear();
    } else {
      key.push_back(p[i]);
    }
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("override '" + p + "': value '" + o.value + "' is not valid YAML");
  }
  std::function<void(YAML::Node, std::size_t)> descend = [&](YAML::Node node, std::size_t k) {
    const auto& [name, index] = steps[k];
    const bool last = k + 1 == steps.size();
    if (!node.IsMap() && node.IsDefined() && !node.IsNull()) {
      throw std::invalid_argument("override '" + p + "': '" + name + "' is not inside a map");
    }
    if (index < 0) {
      if (last) {
        node[name] = value;
      } else {
        YAML::Node child = node[name];
        descend(child, k + 1);
      }
      return;
    }
    YAML::Node list = node[name];
    if (!list.IsSequence() || static_cast<std::size_t>(index) >= list.size()) {
      throw std::invalid_argument("override '" + p + "': '" + name + "' has no item " + std::to_string(index + 1));
    }
    if (last) {
      list[static_cast<std::size_t>(index)] = value;
    } else {
      descend(list[static_cast<std::size_t>(index)], k + 1);
    }
  };
  descend(root, 0);
}

std::string override_file(const ScenarioOverride& o) { return "--set '" + o.key_path + "=" + o.value + "'"; }

}  // namespace hybridnav::worlds
