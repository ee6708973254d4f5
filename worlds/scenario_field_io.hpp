#pragma once
// Reading and writing a section through its field table (scenario_fields.hpp): the strict map
// check, required keys, typed values with their ranges, and the YAML written back. Custom
// fields are left to the section's own code (a hook writes them in table order).

#include "worlds/scenario_fields.hpp"
#include "worlds/strict_yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

namespace hybridnav::worlds {

/// Reads one non-Custom field of map into out when present; false when absent or refused.
template <class T>
bool read_field(StrictYamlReader& r, const YAML::Node& map, const std::string& path, const Field<T>& f, T& out) {
  const YAML::Node n = StrictYamlReader::get(map, f.key);
  if (!n.IsDefined()) return false;
  const std::string p = child_path(path, f.key);
  const auto in_range = [&](const YAML::Node& at, const std::string& at_path, double v, bool integer) {
    if (f.range.contains(v)) return true;
    r.error(at, at_path, f.range.violation(v, integer));
    return false;
  };
  switch (f.type) {
    case FieldType::Number:
    case FieldType::OptionalNumber: {
      double v = 0.0;
      if (!r.number(map, path, f.key, v) || !in_range(n, p, v, false)) return false;
      if (f.type == FieldType::Number)
        f.number(out) = v;
      else
        f.optional(out) = v;
      return true;
    }
    case FieldType::Angle: {
      double v = 0.0;
      if (!r.angle(map, path, f.key, v) || !in_range(n, p, v, false)) return false;
      f.number(out) = v;
      return true;
    }
    case FieldType::Integer: {
      long long v = 0;
      const long long lo = f.range.min ? static_cast<long long>(*f.range.min) : -2147483647LL;
      const long long hi = f.range.max ? static_cast<long long>(*f.range.max) : 2147483647LL;
      if (!r.integer(map, path, f.key, v, lo, hi)) return false;
      f.integer(out) = static_cast<int>(v);
      return true;
    }
    case FieldType::Boolean:
      return r.boolean(map, path, f.key, f.boolean(out));
    case FieldType::Text:
      return r.string(map, path, f.key, f.text(out), f.max_bytes, f.one_line);
    case FieldType::Choice: {
      std::size_t index = 0;
      std::vector<std::pair<std::string_view, std::size_t>> options;
      for (std::size_t i = 0; i < f.choices.size(); ++i) options.emplace_back(f.choices[i], i);
      if (!r.choice<std::size_t>(map, path, f.key, index, options)) return false;
      f.set_choice(out, index);
      return true;
    }
    case FieldType::Pair: {
      r.remember(p, n);
      if (!n.IsSequence() || n.size() != 2) {
        r.error(n, p, "expected a list of two numbers, got " + type_name(n));
        return false;
      }
      const auto a = r.parse_double(n[0], item_path(p, 0));
      const auto b = r.parse_double(n[1], item_path(p, 1));
      if (!a || !b) return false;
      if (!in_range(n[0], item_path(p, 0), *a, false) || !in_range(n[1], item_path(p, 1), *b, false)) return false;
      const auto refs = f.pair(out);
      *refs[0] = *a;
      *refs[1] = *b;
      return true;
    }
    case FieldType::Custom:
      return false;
  }
  return false;
}

/// Checks map against the table (a map, known and unique keys, the required ones present) and
/// reads every non-Custom field into out. False when node is not a map.
template <class T>
bool read_fields(StrictYamlReader& r, const YAML::Node& node, const std::string& path, const FieldTable<T>& table,
                 T& out) {
  if (!r.check_map(node, path, field_keys(table))) return false;
  for (const auto& f : table) {
    if (f.required) r.require(node, path, f.key);
  }
  for (const auto& f : table) {
    if (f.type != FieldType::Custom) read_field(r, node, path, f, out);
  }
  return true;
}

/// Writes one field's value (after its key) into the emitter.
template <class T>
void emit_field_value(YAML::Emitter& e, const Field<T>& f, const T& t) {
  switch (f.type) {
    case FieldType::Integer:
      e << YAML::Value << f.integer(const_cast<T&>(t));
      return;
    case FieldType::Text:
      e << YAML::Value << YAML::DoubleQuoted << f.text(const_cast<T&>(t));
      return;
    case FieldType::Pair: {
      const auto p = f.pair(const_cast<T&>(t));
      e << YAML::Value << YAML::Flow << YAML::BeginSeq << common::yaml_float_text(*p[0])
        << common::yaml_float_text(*p[1]) << YAML::EndSeq;
      return;
    }
    default:
      e << YAML::Value << field_value_text(f, t);
      return;
  }
}

/// Writes every field of the table in order (inside an open map): its own value, or for a
/// Custom field whatever custom(e, key) writes (key and value, or nothing).
template <class T>
void emit_fields(YAML::Emitter& e, const FieldTable<T>& table, const T& t,
                 const std::function<void(YAML::Emitter&, std::string_view)>& custom = {}) {
  for (const auto& f : table) {
    if (f.emitted && !f.emitted(t)) continue;
    if (f.type == FieldType::Custom) {
      if (custom) custom(e, f.key);
      continue;
    }
    e << YAML::Key << std::string(f.key);
    emit_field_value(e, f, t);
  }
}

/// A whole section as a map: BeginMap, the fields, EndMap.
template <class T>
void emit_section(YAML::Emitter& e, const FieldTable<T>& table, const T& t,
                  const std::function<void(YAML::Emitter&, std::string_view)>& custom = {}) {
  e << YAML::BeginMap;
  emit_fields(e, table, t, custom);
  e << YAML::EndMap;
}

}  // namespace hybridnav::worlds
