#include "engine/json_fields.hpp"

#include <stdexcept>

namespace hybridnav::engine {

using nlohmann::json;

JsonPlace JsonPlace::child(std::string_view key) const {
  return {source, path.empty() ? std::string(key) : path + "." + std::string(key), document};
}

JsonPlace JsonPlace::item(std::size_t index) const {
  return {source, path + "[" + std::to_string(index) + "]", document};
}

void JsonPlace::fail(const std::string& message) const {
  throw std::runtime_error(source + ": " + (path.empty() ? "" : path + ": ") + message);
}

JsonObjectIn::JsonObjectIn(const json& object, JsonPlace place) : object_(object), place_(std::move(place)) {
  if (!object_.is_object()) place_.fail("is not a JSON object (" + std::string(object_.type_name()) + ")");
}

const json* JsonObjectIn::take(std::string_view key) {
  taken_.emplace(key);
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

void JsonObjectIn::missing(std::string_view key) const {
  place_.child(key).fail(has(key) ? "is null" : "missing (not " + std::string(place_.document) + "?)");
}

void JsonObjectIn::check_all_taken() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (!taken_.count(it.key())) {
      place_.child(it.key()).fail("unknown key (not a field of " + std::string(place_.document) + ")");
    }
  }
}

namespace json_detail {

namespace {
std::string listed(std::span<const std::string_view> words, const char* open, const char* close) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += i + 1 == words.size() ? " or " : ", ";
    out += open + std::string(words[i]) + close;
  }
  return out;
}
}  // namespace

std::string quoted_words(std::span<const std::string_view> words) { return listed(words, "\"", "\""); }

std::string backticked_words(std::span<const std::string_view> words) { return listed(words, "`", "`"); }

double read_double(const json& v, const JsonPlace& at) {
  if (!v.is_number()) at.fail("must be a number, not " + std::string(v.type_name()));
  const double d = v.get<double>();
  if (!std::isfinite(d)) at.fail("must be finite");
  return d;
}

std::uint64_t read_count(const json& v, const JsonPlace& at) {
  // nlohmann's get<std::uint64_t> would cast a float and wrap a negative number.
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
    at.fail("must be a non-negative integer");
  }
  return v.get<std::uint64_t>();
}

std::int64_t read_integer(const json& v, const JsonPlace& at) {
  if (!v.is_number_integer()) at.fail("must be an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
    at.fail("is too large");
  }
  return v.get<std::int64_t>();
}

bool read_boolean(const json& v, const JsonPlace& at) {
  if (!v.is_boolean()) at.fail("must be true or false");
  return v.get<bool>();
}

std::string read_text(const json& v, const JsonPlace& at) {
  if (!v.is_string()) at.fail("must be a string, not " + std::string(v.type_name()));
  return v.get<std::string>();
}

std::size_t read_word(const json& v, const JsonPlace& at, std::span<const std::string_view> words,
                      std::string_view what) {
  const std::string text = read_text(v, at);
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (text == words[i]) return i;
  }
  at.fail("\"" + text + "\" is not " + std::string(what) + " (" + quoted_words(words) + ")");
}

void require_list(const json& v, const JsonPlace& at) {
  if (!v.is_array()) at.fail("must be a list, not " + std::string(v.type_name()));
}

std::string written_text(JsonPresence presence, bool optional, bool list) {
  switch (presence) {
    case JsonPresence::Required:
      return "always";
    case JsonPresence::Always:
      return optional ? "always (null when unset)" : "always";
    case JsonPresence::WhenSet:
      return list ? "when not empty" : "when set";
  }
  return "always";
}

std::string markdown_cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

}  // namespace json_detail

}  // namespace hybridnav::engine
