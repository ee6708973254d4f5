#pragma once
// The scenario schema as data: one field table per section (key, type, unit, default, range,
// doc line). The same table reads a section (strict_yaml_reader.hpp), writes it back into
// scenario.yaml (scenario_emitter.hpp) and is the key table of that section in
// docs/scenarios.md (a test compares them). Enums have one name table, used both ways.

#include "worlds/scenario.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::worlds {

/// The allowed interval of a number; an unset end is unbounded.
struct FieldRange {
  std::optional<double> min;
  std::optional<double> max;
  bool min_open{false};         ///< min itself is excluded
  bool max_open{false};         ///< max itself is excluded
  std::string_view max_reason;  ///< why the upper end, e.g. "Bullet's friction cap" (may be empty)

  /// Whether v lies in the interval.
  bool contains(double v) const;
  /// The interval as the docs write it: "> 0", ">= 0", "(0, 1)", "[0, 10]", "[1, 100000]"; "" for any.
  std::string text(bool integer = false) const;
  /// Why v is refused: "must be positive, got -1.0", "must be at most 10 (Bullet's friction cap), got 20.0".
  std::string violation(double v, bool integer = false) const;
};

/// Ranges used by many fields.
inline FieldRange positive() { return FieldRange{0.0, std::nullopt, true, false, {}}; }
inline FieldRange non_negative() { return FieldRange{0.0, std::nullopt, false, false, {}}; }
inline FieldRange between(double lo, double hi, std::string_view reason = {}) {
  return FieldRange{lo, hi, false, false, reason};
}

/// The kind of value a key holds.
enum class FieldType {
  Number,          ///< a double
  OptionalNumber,  ///< a double that may be unset (then derived; written back only when set)
  Angle,           ///< a double in radians, or a multiple of pi ("pi/2")
  Integer,         ///< an int within the range
  Boolean,         ///< true or false
  Text,            ///< a string
  Choice,          ///< one of the words of an enum's name table
  Pair,            ///< a list of two numbers [a, b], each in the range
  Custom,          ///< read and written by the section's own code (lists, polynomials, sub-maps)
};

/// The text of a field type in the docs ("number", "integer", "one of ...", ...).
std::string field_type_text(FieldType type);

/// One key of a section of type T.
template <class T>
struct Field {
  std::string_view key;
  FieldType type{FieldType::Number};
  std::string_view unit;  ///< "m", "s", "rad/s", ... ("" for none)
  FieldRange range;
  std::string_view doc;  ///< one line for the docs (markdown)
  /// The default as the docs show it; empty: the value of a default-constructed T.
  std::string_view default_text;
  bool required{false};

  // Access to the value (the one matching type is set).
  std::function<double&(T&)> number;                   ///< Number, Angle
  std::function<std::optional<double>&(T&)> optional;  ///< OptionalNumber
  std::function<int&(T&)> integer;                     ///< Integer
  std::function<bool&(T&)> boolean;                    ///< Boolean
  std::function<std::string&(T&)> text;                ///< Text
  std::function<std::array<double*, 2>(T&)> pair;      ///< Pair
  std::span<const std::string_view> choices;           ///< Choice: the words, in enum order
  std::function<std::size_t(const T&)> get_choice;     ///< Choice: the enum value's index
  std::function<void(T&, std::size_t)> set_choice;     ///< Choice: set from an index
  std::string_view custom_type;                        ///< Custom: the type as the docs show it
  std::size_t max_bytes{0};                            ///< Text: the longest value in bytes (0: no limit of its own)
  bool one_line{false};                                ///< Text: no line break or other control character (a name)

  /// Written back into scenario.yaml only when this holds (unset: always).
  std::function<bool(const T&)> emitted;
};

template <class T>
using FieldTable = std::vector<Field<T>>;

/// Field builders: the key, the accessor, the unit, the range and the doc line.
template <class T>
Field<T> make_field(std::string_view key, FieldType type, std::string_view unit, FieldRange range, std::string_view doc,
                    std::string_view default_text = {}) {
  Field<T> f;
  f.key = key;
  f.type = type;
  f.unit = unit;
  f.range = range;
  f.doc = doc;
  f.default_text = default_text;
  return f;
}

template <class T>
Field<T> number_field(std::string_view key, std::function<double&(T&)> get, std::string_view unit, FieldRange range,
                      std::string_view doc, std::string_view default_text = {}) {
  Field<T> f = make_field<T>(key, FieldType::Number, unit, range, doc, default_text);
  f.number = std::move(get);
  return f;
}

template <class T>
Field<T> angle_field(std::string_view key, std::function<double&(T&)> get, std::string_view doc) {
  Field<T> f = number_field<T>(key, std::move(get), "rad", {}, doc);
  f.type = FieldType::Angle;
  return f;
}

template <class T>
Field<T> optional_field(std::string_view key, std::function<std::optional<double>&(T&)> get, std::string_view unit,
                        FieldRange range, std::string_view doc, std::string_view default_text) {
  Field<T> f = make_field<T>(key, FieldType::OptionalNumber, unit, range, doc, default_text);
  f.optional = std::move(get);
  f.emitted = [g = f.optional](const T& t) { return g(const_cast<T&>(t)).has_value(); };
  return f;
}

template <class T>
Field<T> integer_field(std::string_view key, std::function<int&(T&)> get, std::string_view unit, FieldRange range,
                       std::string_view doc, std::string_view default_text = {}) {
  Field<T> f = make_field<T>(key, FieldType::Integer, unit, range, doc, default_text);
  f.integer = std::move(get);
  return f;
}

template <class T>
Field<T> boolean_field(std::string_view key, std::function<bool&(T&)> get, std::string_view doc) {
  Field<T> f = make_field<T>(key, FieldType::Boolean, {}, {}, doc);
  f.boolean = std::move(get);
  return f;
}

/// A text of at most max_bytes bytes (0: no limit of its own); one_line for names that pictures
/// and messages show (no line break or other control character).
template <class T>
Field<T> text_field(std::string_view key, std::function<std::string&(T&)> get, std::string_view doc,
                    std::string_view default_text = {}, std::size_t max_bytes = 0, bool one_line = false) {
  Field<T> f = make_field<T>(key, FieldType::Text, {}, {}, doc, default_text);
  f.text = std::move(get);
  f.max_bytes = max_bytes;
  f.one_line = one_line;
  return f;
}

/// The longest names (bytes of UTF-8): a robot's and an obstacle's label, the scenario's caption.
inline constexpr std::size_t kMaxRobotNameBytes = 40;
inline constexpr std::size_t kMaxObstacleNameBytes = 40;
inline constexpr std::size_t kMaxScenarioNameBytes = 120;
/// The longest description (not drawn, kept in scenario.yaml).
inline constexpr std::size_t kMaxDescriptionBytes = 10000;

template <class T>
Field<T> pair_field(std::string_view key, std::function<std::array<double*, 2>(T&)> get, std::string_view unit,
                    FieldRange range, std::string_view doc) {
  Field<T> f = make_field<T>(key, FieldType::Pair, unit, range, doc);
  f.pair = std::move(get);
  return f;
}

/// A Custom field: documented and key-checked by the table, read and written by the section.
template <class T>
Field<T> custom_field(std::string_view key, std::string_view type, std::string_view doc,
                      std::string_view default_text = {}, bool required = false) {
  Field<T> f = make_field<T>(key, FieldType::Custom, {}, {}, doc, default_text);
  f.custom_type = type;
  f.required = required;
  return f;
}

/// A required copy of a field.
template <class T>
Field<T> required(Field<T> f) {
  f.required = true;
  return f;
}

// ---------- one name table per enum ----------

/// The scenario words of an enum, indexed by the enum's value (specialised per enum).
template <class E>
std::span<const std::string_view> enum_names();

// The controller's own tables (controller/ is the lower layer and names them in its messages).
template <>
inline std::span<const std::string_view> enum_names<controller::ChiScaling>() {
  return controller::kChiScalingNames;
}
template <>
inline std::span<const std::string_view> enum_names<controller::ControllerType>() {
  return controller::kControllerTypeNames;
}

#define HYBRIDNAV_ENUM_NAMES(E, ...)                            \
  template <>                                                   \
  inline std::span<const std::string_view> enum_names<E>() {    \
    static constexpr std::string_view kNames[] = {__VA_ARGS__}; \
    return kNames;                                              \
  }

HYBRIDNAV_ENUM_NAMES(controller::BarrierKind, "product", "local")
HYBRIDNAV_ENUM_NAMES(Tuning, "manual", "auto")
HYBRIDNAV_ENUM_NAMES(LocalBarrierScope, "auto", "team", "group")
HYBRIDNAV_ENUM_NAMES(YieldRelease, "auto", "on", "off")
HYBRIDNAV_ENUM_NAMES(controller::UnicycleMapping, "feedback_linearization", "si_to_uni")
HYBRIDNAV_ENUM_NAMES(controller::BarrierPipeline, "hybridnav", "robotarium", "robotarium_unicycle")
HYBRIDNAV_ENUM_NAMES(FreeSide, "initial", "positive", "negative")
HYBRIDNAV_ENUM_NAMES(ObstacleGeometry::Kind, "none", "box", "disc", "ellipse")
HYBRIDNAV_ENUM_NAMES(PhysicsProfile, "reference", "fast")
HYBRIDNAV_ENUM_NAMES(KinematicSettings::Model, "point", "unicycle")
HYBRIDNAV_ENUM_NAMES(KinematicSettings::Integrator, "adaptive", "fixed_step", "sampled", "robotarium")
HYBRIDNAV_ENUM_NAMES(WheelContactModel, "coulomb", "creep")
HYBRIDNAV_ENUM_NAMES(EstimationSettings::PoseFilter, "none", "kalman")
HYBRIDNAV_ENUM_NAMES(EstimationSettings::WheelCalibration, "none", "online")
#undef HYBRIDNAV_ENUM_NAMES

/// The scenario word of an enum value.
template <class E>
std::string_view name_of(E value) {
  return enum_names<E>()[static_cast<std::size_t>(value)];
}

/// A Choice field over an enum member.
template <class T, class E>
Field<T> choice_field(std::string_view key, std::function<E&(T&)> get, std::string_view doc) {
  Field<T> f = make_field<T>(key, FieldType::Choice, {}, {}, doc);
  f.choices = enum_names<E>();
  f.get_choice = [get](const T& t) { return static_cast<std::size_t>(get(const_cast<T&>(t))); };
  f.set_choice = [get](T& t, std::size_t i) { get(t) = static_cast<E>(i); };
  return f;
}

// ---------- the tables ----------

/// A section's table, its heading in docs/scenarios.md and the key prefix of its paths.
struct SectionDoc {
  std::string_view heading;  ///< the start of its docs heading after "### ": "`timing`"
  std::string markdown;      ///< its key table
};

const FieldTable<Scenario>& top_level_fields();
const FieldTable<ScenarioRobot>& robot_fields();          ///< robots[i]
const FieldTable<ScenarioRobot>& robot_default_fields();  ///< robot_defaults (a subset of robots[i])
const FieldTable<RobotBodySettings>& body_fields();
const FieldTable<ScenarioPatrol>& patrol_fields();
const FieldTable<ScenarioObstacle>& obstacle_fields();
const FieldTable<ObstacleGeometry>& geometry_fields();
const FieldTable<Arena>& arena_fields();
const FieldTable<ControllerSettings>& controller_fields();
const FieldTable<controller::ParameterRange>& parameter_fields();  ///< gamma1, gamma2, chi[i]
const FieldTable<controller::BaselineSettings>& si_to_uni_fields();
const FieldTable<controller::BarrierCertificateSettings>& barrier_certificate_fields();
const FieldTable<controller::OrcaSettings>& orca_fields();
const FieldTable<LocalBarrierScenarioSettings>& local_barrier_fields();
const FieldTable<TimingSettings>& timing_fields();
const FieldTable<KinematicSettings>& kinematic_fields();
const FieldTable<NoiseSettings>& noise_fields();
const FieldTable<EstimationSettings>& estimation_fields();
const FieldTable<ScriptedPush>& disturbance_fields();
const FieldTable<WallSegment>& segment_fields();
const FieldTable<Ground>& ground_fields();
const FieldTable<FrictionPatch>& patch_fields();
const FieldTable<SnapshotSettings>& snapshot_fields();
const FieldTable<MetricsSettings>& metrics_fields();

/// Every section's key table as markdown, in the order of docs/scenarios.md.
std::vector<SectionDoc> schema_markdown();

/// The keys of a table (for the strict map check).
template <class T>
std::vector<std::string_view> field_keys(const FieldTable<T>& table) {
  std::vector<std::string_view> keys;
  for (const auto& f : table) keys.push_back(f.key);
  return keys;
}

/// The value of a non-Custom field as scenario.yaml writes it ("0.5", "true", "fast", "[0.0, 1.0]").
template <class T>
std::string field_value_text(const Field<T>& f, const T& t);

/// The markdown key table of a section: | key | type | unit | default | range | meaning |.
template <class T>
std::string markdown_table(const FieldTable<T>& table);

}  // namespace hybridnav::worlds
