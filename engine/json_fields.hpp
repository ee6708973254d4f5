#pragma once
// Field tables for the JSON files hybridnav writes and reads back (summary.json, plan.json): the
// scenario's pattern (worlds/scenario_fields.hpp) for JSON. One row per key holds the key, its
// type, unit, when it is written, a one-line meaning and the accessor; the same table writes the
// object, reads it back strictly ("FILE: key.path: what is wrong" for an unknown key, a wrong type,
// a missing required key) and prints the key table of the docs.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hybridnav::engine {

/// Where a value is read: the file (or other source), the key path, and what the file is, for messages.
struct JsonPlace {
  std::string source;         ///< "runs/000003/summary.json"
  std::string path;           ///< "robustness.slip[0].robot" ("" at the top)
  std::string_view document;  ///< "a run summary": "missing (not a run summary?)"

  /// "path.key" (or "key" at the top).
  JsonPlace child(std::string_view key) const;
  /// "path[i]", i from 0 as in the JSON list.
  JsonPlace item(std::size_t index) const;
  /// Throws std::runtime_error "source: path: message" (no "path: " at the top).
  [[noreturn]] void fail(const std::string& message) const;
};

/// One JSON object being read: the keys the table takes are remembered, so that an unknown key is
/// refused at the end (check_all_taken).
class JsonObjectIn {
 public:
  /// Refuses a value that is not an object ("is not a JSON object (array)").
  JsonObjectIn(const nlohmann::json& object, JsonPlace place);

  /// The value of key, or nullptr when it is absent or null; marks key as known.
  const nlohmann::json* take(std::string_view key);
  /// Whether key is there (null counts).
  bool has(std::string_view key) const { return object_.contains(key); }
  const JsonPlace& place() const { return place_; }
  /// Throws for a required key that is absent ("key: missing (not a run summary?)") or null.
  [[noreturn]] void missing(std::string_view key) const;
  /// Throws for the first key no row took: "key: unknown key (not a field of a run summary)".
  void check_all_taken() const;

 private:
  const nlohmann::json& object_;
  JsonPlace place_;
  std::set<std::string, std::less<>> taken_;
};

/// When a key is written, and what reading accepts.
enum class JsonPresence {
  Required,  ///< always written; reading refuses it absent or null
  Always,    ///< always written (null when unset); absent or null reads as unset (null, empty list)
  WhenSet,   ///< written only when set (a list: when not empty); absent or null reads as unset
};

/// The words of an enum written as a JSON string, indexed by the enum's value, and what a value
/// is ("a run status"): "\"done\" is not a run status (\"ok\" or \"failed\")". Specialised per enum.
template <class E>
struct JsonWords;

/// The docs of one object's table: its heading ("`robustness.slip[i]`") and its markdown key table.
struct JsonKeyDoc {
  std::string heading;
  std::string markdown;
};

/// One key of an object of type T (or, for a group, several keys of a sub-struct).
template <class T>
struct JsonField {
  std::string_view key;
  std::string type;  ///< as the docs show it: "number", "integer >= 0", "list of numbers", ...
  std::string_view unit;
  JsonPresence presence{JsonPresence::Required};
  std::string written;   ///< when it is written, as the docs say it: "always", "when set", ...
  std::string_view doc;  ///< one line for the docs (markdown)
  /// Adds the key to object (or leaves it out: WhenSet).
  std::function<void(const T&, nlohmann::json& object)> write;
  /// Reads the key from in into out (checks presence, type and range).
  std::function<void(JsonObjectIn& in, T& out)> read;
  /// The keys this row reads (one; a group's: all of its table's).
  std::vector<std::string_view> keys;
  /// The docs of the objects below this key (nested tables), appended after the table's own.
  std::function<void(const std::string& path, std::vector<JsonKeyDoc>& docs)> nested_docs;
  bool group{false};  ///< a group: its keys sit in this object, documented in their own table
};

/// The table of one JSON object: its rows in read order, and a check of the values together after
/// every row was read (may be empty).
template <class T>
struct JsonFieldTable {
  explicit JsonFieldTable(std::vector<JsonField<T>> rows,
                          std::function<void(const T&, const JsonPlace&)> check_all = {})
      : fields(std::move(rows)), check(std::move(check_all)) {}

  std::vector<JsonField<T>> fields;
  std::function<void(const T&, const JsonPlace&)> check;
};

/// The table of struct S: specialised with `static const JsonFieldTable<S>& get();` for each struct
/// written as a JSON object (declare the specialisation before any table that holds an S).
template <class S>
struct JsonTable {};

/// The markdown key table: | key | type | unit | written | meaning | (a group's keys are in their own).
template <class T>
std::string json_markdown_table(const JsonFieldTable<T>& table);

/// The docs of a table (heading: its heading in the docs) and of every table below it, in row order.
template <class T>
std::vector<JsonKeyDoc> json_key_docs(std::string heading, const JsonFieldTable<T>& table);

// ---------- values ----------

namespace json_detail {

template <class V>
struct is_optional : std::false_type {};
template <class V>
struct is_optional<std::optional<V>> : std::true_type {};
template <class V>
struct is_vector : std::false_type {};
template <class V>
struct is_vector<std::vector<V>> : std::true_type {};

template <class V, class = void>
struct has_table : std::false_type {};
template <class V>
struct has_table<V, std::void_t<decltype(JsonTable<V>::get())>> : std::true_type {};

std::string quoted_words(std::span<const std::string_view> words);      // "\"a\", \"b\" or \"c\""
std::string backticked_words(std::span<const std::string_view> words);  // "`a`, `b` or `c`"
double read_double(const nlohmann::json& v, const JsonPlace& at);
std::uint64_t read_count(const nlohmann::json& v, const JsonPlace& at);
std::int64_t read_integer(const nlohmann::json& v, const JsonPlace& at);
bool read_boolean(const nlohmann::json& v, const JsonPlace& at);
std::string read_text(const nlohmann::json& v, const JsonPlace& at);
/// The index of v among words, or a failure "\"v\" is not <what> (words)".
std::size_t read_word(const nlohmann::json& v, const JsonPlace& at, std::span<const std::string_view> words,
                      std::string_view what);
void require_list(const nlohmann::json& v, const JsonPlace& at);
/// "always", "always (null when unset)", "when set", "when not empty" (list).
std::string written_text(JsonPresence presence, bool optional, bool list);
/// A markdown table cell (a bare '|' escaped).
std::string markdown_cell(std::string_view text);

}  // namespace json_detail

/// How one C++ value type is written, read and named in the docs.
template <class V, class = void>
struct JsonValue;

template <>
struct JsonValue<double> {
  static nlohmann::json write(double v) { return v; }
  static double read(const nlohmann::json& j, const JsonPlace& at) { return json_detail::read_double(j, at); }
  static std::string type() { return "number"; }
};
template <>
struct JsonValue<std::uint64_t> {  // also std::size_t
  static nlohmann::json write(std::uint64_t v) { return v; }
  static std::uint64_t read(const nlohmann::json& j, const JsonPlace& at) { return json_detail::read_count(j, at); }
  static std::string type() { return "integer >= 0"; }
};
template <>
struct JsonValue<std::int64_t> {
  static nlohmann::json write(std::int64_t v) { return v; }
  static std::int64_t read(const nlohmann::json& j, const JsonPlace& at) { return json_detail::read_integer(j, at); }
  static std::string type() { return "integer"; }
};
template <>
struct JsonValue<bool> {
  static nlohmann::json write(bool v) { return v; }
  static bool read(const nlohmann::json& j, const JsonPlace& at) { return json_detail::read_boolean(j, at); }
  static std::string type() { return "boolean"; }
};
template <>
struct JsonValue<std::string> {
  static nlohmann::json write(const std::string& v) { return v; }
  static std::string read(const nlohmann::json& j, const JsonPlace& at) { return json_detail::read_text(j, at); }
  static std::string type() { return "text"; }
};
template <class E>
struct JsonValue<E, std::enable_if_t<std::is_enum_v<E>>> {
  static nlohmann::json write(E v) { return std::string(JsonWords<E>::names()[static_cast<std::size_t>(v)]); }
  static E read(const nlohmann::json& j, const JsonPlace& at) {
    return static_cast<E>(json_detail::read_word(j, at, JsonWords<E>::names(), JsonWords<E>::what));
  }
  static std::string type() { return json_detail::backticked_words(JsonWords<E>::names()); }
};
template <class V>
struct JsonValue<std::vector<V>> {
  static nlohmann::json write(const std::vector<V>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(JsonValue<V>::write(x));
    return a;
  }
  static std::vector<V> read(const nlohmann::json& j, const JsonPlace& at) {
    json_detail::require_list(j, at);
    std::vector<V> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(JsonValue<V>::read(j[i], at.item(i)));
    return out;
  }
  static std::string type() {
    if constexpr (json_detail::has_table<V>::value)
      return "list of objects";
    else
      return "list of " + plural(JsonValue<V>::type());
  }
  static std::string plural(const std::string& t) {
    if (t == "text") return "texts";
    if (t == "integer >= 0") return "integers >= 0";
    return t + "s";
  }
};

/// Writes a table's object (every row, in table order; nlohmann sorts the keys).
template <class T>
nlohmann::json write_json_object(const JsonFieldTable<T>& table, const T& value) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : table.fields) f.write(value, j);
  return j;
}

/// Reads the rows of table from in (in table order), without the unknown-key check.
template <class T>
void read_json_fields(const JsonFieldTable<T>& table, JsonObjectIn& in, T& out) {
  for (const auto& f : table.fields) f.read(in, out);
}

/// Reads a table's object strictly: every row, the unknown keys, then the table's check.
template <class T>
T read_json_object(const JsonFieldTable<T>& table, const nlohmann::json& j, const JsonPlace& at) {
  JsonObjectIn in(j, at);
  T out{};
  read_json_fields(table, in, out);
  in.check_all_taken();
  if (table.check) table.check(out, at);
  return out;
}

template <class S>
struct JsonValue<S, std::enable_if_t<json_detail::has_table<S>::value>> {
  static nlohmann::json write(const S& v) { return write_json_object(JsonTable<S>::get(), v); }
  static S read(const nlohmann::json& j, const JsonPlace& at) { return read_json_object(JsonTable<S>::get(), j, at); }
  static std::string type() { return "object"; }
};

// ---------- rows ----------

namespace json_detail {

template <class V>
void add_nested_docs(std::string_view key, std::function<void(const std::string&, std::vector<JsonKeyDoc>&)>& out) {
  if constexpr (has_table<V>::value) {
    out = [key](const std::string& path, std::vector<JsonKeyDoc>& docs) {
      const std::string here = (path.empty() ? "" : path + ".") + std::string(key);
      docs.push_back({"`" + here + "`", json_markdown_table(JsonTable<V>::get())});
      for (const auto& f : JsonTable<V>::get().fields) {
        if (f.nested_docs) f.nested_docs(here, docs);
      }
    };
  } else if constexpr (is_vector<V>::value) {
    using Item = typename V::value_type;
    if constexpr (has_table<Item>::value) {
      out = [key](const std::string& path, std::vector<JsonKeyDoc>& docs) {
        const std::string here = (path.empty() ? "" : path + ".") + std::string(key) + "[i]";
        docs.push_back({"`" + here + "`", json_markdown_table(JsonTable<Item>::get())});
        for (const auto& f : JsonTable<Item>::get().fields) {
          if (f.nested_docs) f.nested_docs(here, docs);
        }
      };
    }
  }
}

}  // namespace json_detail

/// A row over a member of T: V is a value type above, a std::optional of one (unset: null, or left
/// out with WhenSet), or a std::vector (WhenSet: left out when empty).
template <class T, class V>
JsonField<T> json_field(std::string_view key, V T::*member, std::string_view unit, JsonPresence presence,
                        std::string_view doc) {
  JsonField<T> f;
  f.key = key;
  f.unit = unit;
  f.presence = presence;
  f.doc = doc;
  f.keys = {key};
  const std::string k(key);
  if constexpr (json_detail::is_optional<V>::value) {
    using U = typename V::value_type;
    f.type = JsonValue<U>::type();
    f.written = json_detail::written_text(presence, true, false);
    f.write = [k, member, presence](const T& t, nlohmann::json& j) {
      const V& v = t.*member;
      if (v)
        j[k] = JsonValue<U>::write(*v);
      else if (presence != JsonPresence::WhenSet)
        j[k] = nullptr;
    };
    f.read = [key, member, presence](JsonObjectIn& in, T& t) {
      const nlohmann::json* v = in.take(key);
      if (v == nullptr) {
        if (presence == JsonPresence::Required) in.missing(key);
        return;
      }
      t.*member = JsonValue<U>::read(*v, in.place().child(key));
    };
    json_detail::add_nested_docs<U>(key, f.nested_docs);
  } else {
    f.type = JsonValue<V>::type();
    f.written = json_detail::written_text(presence, false, json_detail::is_vector<V>::value);
    f.write = [k, member, presence](const T& t, nlohmann::json& j) {
      const V& v = t.*member;
      if constexpr (json_detail::is_vector<V>::value) {
        if (presence == JsonPresence::WhenSet && v.empty()) return;
      }
      j[k] = JsonValue<V>::write(v);
    };
    f.read = [key, member, presence](JsonObjectIn& in, T& t) {
      const nlohmann::json* v = in.take(key);
      if (v == nullptr) {
        if (presence == JsonPresence::Required) in.missing(key);
        return;
      }
      t.*member = JsonValue<V>::read(*v, in.place().child(key));
    };
    json_detail::add_nested_docs<V>(key, f.nested_docs);
  }
  return f;
}

/// A row written and read by its own code (a value that is not one member: "[a, b]", a word for a
/// bool, a count derived from a list). write returns nullopt to leave the key out; read gets the
/// value (nullptr when absent or null: then Required fails before read is called).
template <class T>
JsonField<T> json_custom_field(std::string_view key, std::string type, std::string_view unit, JsonPresence presence,
                               std::string_view doc, std::function<std::optional<nlohmann::json>(const T&)> write,
                               std::function<void(const nlohmann::json*, const JsonPlace&, T&)> read) {
  JsonField<T> f;
  f.key = key;
  f.type = std::move(type);
  f.unit = unit;
  f.presence = presence;
  f.doc = doc;
  f.written = json_detail::written_text(presence, false, false);
  f.keys = {key};
  const std::string k(key);
  f.write = [k, write = std::move(write)](const T& t, nlohmann::json& j) {
    if (auto v = write(t)) j[k] = std::move(*v);
  };
  f.read = [key, presence, read = std::move(read)](JsonObjectIn& in, T& t) {
    const nlohmann::json* v = in.take(key);
    if (v == nullptr && presence == JsonPresence::Required) in.missing(key);
    read(v, in.place().child(key), t);
  };
  return f;
}

/// A text member restricted to words ("creep" or "coulomb").
template <class T>
JsonField<T> json_word_field(std::string_view key, std::string T::*member, std::span<const std::string_view> words,
                             std::string_view what, std::string_view doc) {
  return json_custom_field<T>(
      key, json_detail::backticked_words(words), {}, JsonPresence::Required, doc,
      [member](const T& t) -> std::optional<nlohmann::json> { return t.*member; },
      [member, words, what](const nlohmann::json* v, const JsonPlace& at, T& t) {
        t.*member = std::string(words[json_detail::read_word(*v, at, words, what)]);
      });
}

/// A group: the keys of sub-struct G's table written into this object when the member is set (the
/// physics fields of a physics run). Reading: when any of them is there, all of G's Required and
/// Always keys must be ("a, b: missing although c is there (<what> fields come together)").
template <class T, class G>
JsonField<T> json_group(std::optional<G> T::*member, std::string_view what, std::string_view heading) {
  JsonField<T> f;
  f.group = true;
  f.doc = what;
  f.nested_docs = [heading](const std::string& path, std::vector<JsonKeyDoc>& docs) {
    docs.push_back({std::string(heading), json_markdown_table(JsonTable<G>::get())});
    for (const auto& g : JsonTable<G>::get().fields) {
      if (g.nested_docs) g.nested_docs(path, docs);
    }
  };
  for (const auto& g : JsonTable<G>::get().fields) f.keys.insert(f.keys.end(), g.keys.begin(), g.keys.end());
  f.write = [member](const T& t, nlohmann::json& j) {
    if (!(t.*member)) return;
    for (const auto& g : JsonTable<G>::get().fields) g.write(*(t.*member), j);
  };
  f.read = [member, what](JsonObjectIn& in, T& t) {
    std::string present, missing;
    for (const auto& g : JsonTable<G>::get().fields) {
      for (const auto k : g.keys) {
        if (in.has(k)) {
          if (present.empty()) present = std::string(k);
        } else if (g.presence != JsonPresence::WhenSet) {
          missing += (missing.empty() ? "" : ", ") + std::string(k);
        }
      }
    }
    if (present.empty()) return;
    if (!missing.empty()) {
      in.place().child(missing).fail("missing although " + present + " is there (" + std::string(what) +
                                     " fields come together)");
    }
    G g{};
    read_json_fields(JsonTable<G>::get(), in, g);
    t.*member = std::move(g);
  };
  return f;
}

// ---------- docs ----------

template <class T>
std::string json_markdown_table(const JsonFieldTable<T>& table) {
  using json_detail::markdown_cell;
  std::string out = "| key | type | unit | written | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : table.fields) {
    if (f.group) continue;
    out += "| `" + std::string(f.key) + "` | " + markdown_cell(f.type) + " | " + markdown_cell(f.unit) + " | " +
           markdown_cell(f.written) + " | " + markdown_cell(f.doc) + " |\n";
  }
  return out;
}

template <class T>
std::vector<JsonKeyDoc> json_key_docs(std::string heading, const JsonFieldTable<T>& table) {
  std::vector<JsonKeyDoc> docs{{std::move(heading), json_markdown_table(table)}};
  for (const auto& f : table.fields) {
    if (f.nested_docs) f.nested_docs("", docs);
  }
  return docs;
}

}  // namespace hybridnav::engine
