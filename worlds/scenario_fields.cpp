#include "worlds/scenario_fields.hpp"

#include "common/image_limits.hpp"
#include "common/number_text.hpp"
#include "worlds/strict_yaml_reader.hpp"

#include <charconv>
#include <cmath>

namespace hybridnav::worlds {

namespace {

// A number as the docs and range messages write it: the shortest round-trip text ("10", "0.1", "1e-10").
std::string plain(double v) { return common::shortest_text(v); }

// A number as scenario.yaml writes it: with a '.' or exponent so that YAML readers see a float.
std::string yaml_number(double v) { return common::yaml_float_text(v); }

std::string words(std::span<const std::string_view> choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i) out += i + 1 == choices.size() ? " or " : ", ";
    out += "`" + std::string(choices[i]) + "`";
  }
  return out;
}

// Markdown table cells may not hold a bare '|'.
std::string cell(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '|' && (i == 0 || text[i - 1] != '\\')) out += '\\';
    out += text[i];
  }
  return out;
}

}  // namespace

bool FieldRange::contains(double v) const {
  if (min && (min_open ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_open ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

std::string FieldRange::text(bool integer) const {
  (void)integer;
  if (!min && !max) return "";
  if (min && !max) return (min_open ? "> " : ">= ") + plain(*min);
  if (!min && max) return (max_open ? "< " : "<= ") + plain(*max);
  return std::string(min_open ? "(" : "[") + plain(*min) + ", " + plain(*max) + (max_open ? ")" : "]");
}

std::string FieldRange::violation(double v, bool integer) const {
  const std::string got = ", got " + (integer ? plain(v) : yaml_number(v));
  if (integer && min && max) return "must be between " + plain(*min) + " and " + plain(*max) + got;
  if (min && max && min_open && max_open) {
    return "must lie strictly between " + plain(*min) + " and " + plain(*max) + got;
  }
  if (min && (min_open ? !(v > *min) : !(v >= *min))) {
    if (*min == 0.0) return (min_open ? "must be positive" : "must not be negative") + got;
    return (min_open ? "must be more than " : "must be at least ") + plain(*min) + got;
  }
  std::string reason = max_reason.empty() ? std::string() : " (" + std::string(max_reason) + ")";
  return (max_open ? "must be less than " : "must be at most ") + plain(max.value_or(0.0)) + reason + got;
}

std::string field_type_text(FieldType type) {
  switch (type) {
    case FieldType::Number:
      return "number";
    case FieldType::OptionalNumber:
      return "number";
    case FieldType::Angle:
      return "angle";
    case FieldType::Integer:
      return "integer";
    case FieldType::Boolean:
      return "true/false";
    case FieldType::Text:
      return "text";
    case FieldType::Choice:
      return "word";
    case FieldType::Pair:
      return "[number, number]";
    case FieldType::Custom:
      return "";
  }
  return "";
}

template <class T>
std::string field_value_text(const Field<T>& f, const T& t) {
  T& m = const_cast<T&>(t);  // the accessors are shared with the reader; nothing is written here
  switch (f.type) {
    case FieldType::Number:
    case FieldType::Angle:
      return yaml_number(f.number(m));
    case FieldType::OptionalNumber:
      return f.optional(m) ? yaml_number(*f.optional(m)) : "";
    case FieldType::Integer:
      return std::to_string(f.integer(m));
    case FieldType::Boolean:
      return f.boolean(m) ? "true" : "false";
    case FieldType::Text:
      return f.text(m);
    case FieldType::Choice:
      return std::string(f.choices[f.get_choice(t)]);
    case FieldType::Pair: {
      const auto p = f.pair(m);
      return "[" + yaml_number(*p[0]) + ", " + yaml_number(*p[1]) + "]";
    }
    case FieldType::Custom:
      return "";
  }
  return "";
}

template <class T>
std::string markdown_table(const FieldTable<T>& table) {
  const T defaults{};
  std::string out = "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& f : table) {
    std::string type = f.type == FieldType::Custom   ? std::string(f.custom_type)
                       : f.type == FieldType::Choice ? words(f.choices)
                                                     : field_type_text(f.type);
    std::string def(f.default_text);
    if (def.empty() && f.type != FieldType::Custom && !f.required) {
      def = field_value_text(f, defaults);
      if (f.type == FieldType::Number || f.type == FieldType::Angle) def = plain(f.number(const_cast<T&>(defaults)));
      if (f.type == FieldType::Pair) {
        const auto p = f.pair(const_cast<T&>(defaults));
        def = "[" + plain(*p[0]) + ", " + plain(*p[1]) + "]";
      }
      if (f.type == FieldType::Choice) def = "`" + def + "`";
      if (f.type == FieldType::Text) def = "\"" + def + "\"";
    }
    out += "| `" + std::string(f.key) + "`" + (f.required ? "*" : "") + " | " + cell(type) + " | " + cell(f.unit) +
           " | " + cell(def) + " | " +
           cell(f.max_bytes > 0 ? "<= " + std::to_string(f.max_bytes) + " bytes" + (f.one_line ? ", one line" : "")
                                : f.range.text(f.type == FieldType::Integer)) +
           " | " + cell(f.doc) + " |\n";
  }
  return out;
}

// ---------- the tables ----------

#define FIELD_REF(T, member) \
  [](T & item) -> auto& { return item.member; }
#define FIELD_PAIR(T, a, b) [](T& item) { return std::array<double*, 2>{&item.a, &item.b}; }

const FieldTable<Scenario>& top_level_fields() {
  using S = Scenario;
  static const FieldTable<S> table = {
      custom_field<S>("version", "integer", "must be 1", "", true),
      text_field<S>("name", FIELD_REF(S, name), "shown in outputs and captions", {}, kMaxScenarioNameBytes, true),
      text_field<S>("description", FIELD_REF(S, description), "free text", {}, kMaxDescriptionBytes),
      custom_field<S>("seed", "integer", "the run's only seed; every noise source has its own stream derived from it",
                      "1"),
      custom_field<S>("arena", "map", "the arena, below"),
      custom_field<S>("robot_defaults", "map",
                      "defaults for every robot: `collision_radius_m`, `lookahead_m`, `body` (not written back: "
                      "scenario.yaml gives every robot's values)"),
      custom_field<S>("robots", "list", "the robots, below", "", true),
      custom_field<S>("patrol", "list", "patrol curves of some or all robots", "[]"),
      custom_field<S>("formation", "list", "formation polynomials", "[]"),
      custom_field<S>("obstacles", "list", "obstacle boundaries and bodies", "[]"),
      custom_field<S>("segments", "list",
                      "line-segment obstacles (the Robotarium's `obstacles`): thin walls in physics, seen by the range "
                      "sensors, drawn; the controllers do not know them, below",
                      "[]"),
      custom_field<S>("controller", "map", "the controllers' settings, below"),
      custom_field<S>("timing", "map", "rates and duration, below"),
      custom_field<S>("kinematic", "map", "kinematic-mode integration, below"),
      custom_field<S>("noise", "map", "sensing and actuation noise (physics mode), below"),
      custom_field<S>("estimation", "map", "pose filter and online wheel calibration (physics mode), below"),
      custom_field<S>("disturbances", "list", "scripted pushes (physics mode), below", "[]"),
      custom_field<S>("ground", "map", "ground friction (physics mode), below"),
      custom_field<S>("snapshots", "map", "pictures written by `run`, below"),
      custom_field<S>("metrics", "map", "how a run is judged, below"),
  };
  return table;
}

namespace {
FieldTable<ScenarioRobot> make_robot_fields(bool defaults_only) {
  using R = ScenarioRobot;
  FieldTable<R> t;
  if (!defaults_only) {
    Field<R> name = text_field<R>("name", FIELD_REF(R, name), "label", "the robot's number", kMaxRobotNameBytes, true);
    name.emitted = [](const R& r) { return !r.name.empty(); };
    t.push_back(name);
    t.push_back(required(number_field<R>(
        "x_m", FIELD_REF(R, initial.x_m), "m", {},
        "initial x of the point P (the controlled point, `lookahead_m` ahead of the wheel axle), world frame")));
    t.push_back(required(number_field<R>("y_m", FIELD_REF(R, initial.y_m), "m", {}, "initial y of the point P")));
    t.push_back(required(angle_field<R>("theta_rad", FIELD_REF(R, initial.theta_rad),
                                        "initial heading; a number or a multiple of pi: `pi/2`, `-3*pi/4`, `1.5*pi`")));
  }
  t.push_back(number_field<R>("collision_radius_m", FIELD_REF(R, collision_radius_m), "m", positive(),
                              "r_i: robots i and j collide when their P points are closer than r_i + r_j"));
  t.push_back(number_field<R>("lookahead_m", FIELD_REF(R, lookahead_m), "m", positive(),
                              "L_i of the feedback linearization (26): P is L_i ahead of the wheel axle"));
  t.push_back(custom_field<R>("body", "map", "physical parameters, below (any subset)", "GRITSbot"));
  return t;
}
}  // namespace

const FieldTable<ScenarioRobot>& robot_fields() {
  static const FieldTable<ScenarioRobot> table = make_robot_fields(false);
  return table;
}

const FieldTable<ScenarioRobot>& robot_default_fields() {
  static const FieldTable<ScenarioRobot> table = make_robot_fields(true);
  return table;
}

const FieldTable<RobotBodySettings>& body_fields() {
  using B = RobotBodySettings;
  static const FieldTable<B> table = {
      number_field<B>("chassis_radius_m", FIELD_REF(B, chassis_radius_m), "m", positive(),
                      "chassis cylinder radius (0.11 m across)"),
      number_field<B>("chassis_height_m", FIELD_REF(B, chassis_height_m), "m", positive(), "chassis cylinder height"),
      number_field<B>("chassis_clearance_m", FIELD_REF(B, chassis_clearance_m), "m", non_negative(),
                      "gap between the ground and the chassis bottom"),
      number_field<B>("chassis_mass_kg", FIELD_REF(B, chassis_mass_kg), "kg", positive(),
                      "chassis mass, battery and electronics included"),
      number_field<B>("wheel_radius_m", FIELD_REF(B, wheel_radius_m), "m", positive(), "drive wheel radius"),
      number_field<B>("wheel_mass_kg", FIELD_REF(B, wheel_mass_kg), "kg", positive(), "mass of each drive wheel"),
      number_field<B>("axle_length_m", FIELD_REF(B, axle_length_m), "m", positive(),
                      "distance between the two wheel contact points"),
      number_field<B>("caster_radius_m", FIELD_REF(B, caster_radius_m), "m", positive(),
                      "passive caster sphere radius"),
      number_field<B>("caster_offset_m", FIELD_REF(B, caster_offset_m), "m", {},
                      "caster position along the body's x (negative: behind the axle; not 0; the sphere within the "
                      "chassis footprint)"),
      number_field<B>("wheel_speed_max_radps", FIELD_REF(B, wheel_speed_max_radps), "rad/s", positive(),
                      "each wheel's speed command is clipped to it"),
      number_field<B>("wheel_torque_max_Nm", FIELD_REF(B, wheel_torque_max_Nm), "N m", positive(),
                      "motor torque limit"),
      number_field<B>("v_max_mps", FIELD_REF(B, v_max_mps), "m/s", positive(),
                      "linear speed limit of the uniform scaling (Section 5)"),
      number_field<B>("omega_max_radps", FIELD_REF(B, omega_max_radps), "rad/s", positive(),
                      "angular speed limit of the uniform scaling"),
      number_field<B>("chassis_com_x_m", FIELD_REF(B, chassis_com_x_m), "m", {},
                      "chassis centre of mass along the body's x, between the axle and the caster"),
      number_field<B>("chassis_friction", FIELD_REF(B, chassis_friction), "", non_negative(),
                      "chassis friction factor (Bullet multiplies the two bodies' factors)"),
  };
  return table;
}

const FieldTable<ScenarioPatrol>& patrol_fields() {
  using P = ScenarioPatrol;
  static const FieldTable<P> table = {
      custom_field<P>("robots", "list or `all`", "robot numbers (1 to N) the curve applies to, or `all`", "", true),
      custom_field<P>("polynomials", "polynomial or list",
                      "one polynomial or a list, in the robot's local `x`, `y`; two lines make a point target", "",
                      true),
  };
  return table;
}

const FieldTable<ScenarioObstacle>& obstacle_fields() {
  using O = ScenarioObstacle;
  static const FieldTable<O> table = {
      text_field<O>("name", FIELD_REF(O, name), "unique name used in messages", "\"obstacle i\"", kMaxObstacleNameBytes,
                    true),
      custom_field<O>("boundary", "polynomial",
                      "s(x, y), whose zero set is the obstacle's boundary (enlarged by the robot's size, as in the "
                      "paper)",
                      "", true),
      choice_field<O, FreeSide>("free_side", FIELD_REF(O, free_side),
                                "`positive` (s > 0 is free), `negative`, or `initial`: each robot's side at the "
                                "initial state"),
      custom_field<O>("geometry", "map", "the physical body in the physics world, below", "none"),
  };
  return table;
}

const FieldTable<ObstacleGeometry>& geometry_fields() {
  using G = ObstacleGeometry;
  using K = G::Kind;
  const auto physical = [](const G& g) { return g.kind != K::None; };
  static FieldTable<G> table = [&] {
    FieldTable<G> t = {
        required(choice_field<G, K>("type", FIELD_REF(G, kind), "the body's shape (`none`: for the controller only)")),
        pair_field<G>("center_m", FIELD_PAIR(G, center_x_m, center_y_m), "m", {},
                      "[x, y] of the centre (required unless none)"),
        number_field<G>("height_m", FIELD_REF(G, height_m), "m", positive(), "extrusion height"),
        pair_field<G>("size_m", FIELD_PAIR(G, size_x_m, size_y_m), "m", positive(), "box: full extents [sx, sy]"),
        number_field<G>("radius_m", FIELD_REF(G, radius_m), "m", positive(), "disc: radius"),
        pair_field<G>("radii_m", FIELD_PAIR(G, radius_x_m, radius_y_m), "m", positive(), "ellipse: semi-axes [rx, ry]"),
        angle_field<G>("yaw_rad", FIELD_REF(G, yaw_rad), "box, ellipse: rotation about z"),
    };
    t[1].emitted = physical;
    t[2].emitted = physical;
    t[3].emitted = [](const G& g) { return g.kind == K::Box; };
    t[4].emitted = [](const G& g) { return g.kind == K::Disc; };
    t[5].emitted = [](const G& g) { return g.kind == K::Ellipse; };
    t[6].emitted = [](const G& g) { return g.kind == K::Box || g.kind == K::Ellipse; };
    return t;
  }();
  return table;
}

const FieldTable<Arena>& arena_fields() {
  using A = Arena;
  static const FieldTable<A> table = {
      number_field<A>("x_min_m", FIELD_REF(A, x_min_m), "m", {}, "the Robotarium's 3.2 m x 2.0 m arena (world frame)"),
      number_field<A>("x_max_m", FIELD_REF(A, x_max_m), "m", {}, "more than `x_min_m`"),
      number_field<A>("y_min_m", FIELD_REF(A, y_min_m), "m", {}, ""),
      number_field<A>("y_max_m", FIELD_REF(A, y_max_m), "m", {}, "more than `y_min_m`"),
      boolean_field<A>("walls", FIELD_REF(A, walls), "static wall boxes just outside the bounds in the physics world"),
      number_field<A>("wall_height_m", FIELD_REF(A, wall_height_m), "m", positive(), ""),
      number_field<A>("wall_thickness_m", FIELD_REF(A, wall_thickness_m), "m", positive(), ""),
  };
  return table;
}

const FieldTable<ControllerSettings>& controller_fields() {
  using C = ControllerSettings;
  static const FieldTable<C> table = {
      choice_field<C, controller::ControllerType>(
          "type", FIELD_REF(C, type),
          "`hybrid` (the paper), `barrier_certificate` (the Robotarium's single-integrator barrier certificates, a "
          "QP per tick), `orca` (optimal reciprocal collision avoidance, an LP per robot per tick), `external` (the "
          "robots are commanded from Python; no patrol or formation needed; the built-in command is standstill)"),
      number_field<C>("mu", FIELD_REF(C, hybrid.mu), "", FieldRange{0.0, 1.0, true, true, {}},
                      "flow while l <= -mu rho, jump when l >= -mu rho"),
      custom_field<C>("gamma1", "map", "its interval in A, k(0), and its term w (kappa - c)^2 of Pi (below)",
                      "`{min: 1e-3, max: 1e3, initial: 1, weight: 1, target: 0}`"),
      custom_field<C>("gamma2", "map", "as `gamma1`", "`{min: 1e-3, max: 1e3, initial: 1, weight: 1, target: 0}`"),
      custom_field<C>("chi", "list of maps",
                      "one `{min, max, initial, weight, target}` per column of g, or one for all; missing keys "
                      "default to `{min: -1e3, max: 1e3, initial: 1, weight: 1, target: 1}`; an empty list uses that "
                      "default for every column. Without columns (no formation constraints, g empty) it is unused: "
                      "a warning",
                      "[]"),
      choice_field<C, controller::ChiScaling>(
          "chi_mode", FIELD_REF(C, hybrid.chi_scaling),
          "`constant`: chi is part of k (the paper); `unit_speed`: chi_c(x) = k_chi_c / \\|g_c(x)\\|, the same patrol "
          "rate everywhere on the curve; `arrive_then_patrol`: unit speed divided by 1 + D_c / d0^2, D_c the summed "
          "squared distance of the column's robots to their target sets (docs/controller.md, \"chi modes\")"),
      number_field<C>("chi_arrival_distance_m", FIELD_REF(C, hybrid.chi_arrival_distance_m), "m", positive(),
                      "`arrive_then_patrol`: d0"),
      custom_field<C>("b_min", "`initial`, `target` or number",
                      "b_min of rho (24): `initial` (b at x(0)), `target` (the least b over sampled collision-free "
                      "points of V), or a positive number",
                      "`initial`"),
      custom_field<C>("W", "`identity`, number or map",
                      "the weight of the closed-form design Lambda = J W J^T, f_b = -W J^T p: `identity`, a positive "
                      "number (`\"1/4\"`), `{diagonal: [2N values]}`, `{agent_blocks: NxN matrix}` (W = M (x) I_2), "
                      "`{full: 2Nx2N matrix}`; entries may be fractions as text",
                      "`identity`"),
      custom_field<C>("explicit", "map",
                      "`{g: [2N rows of h], f_b: [2N polynomials], Lambda: [s rows of s]}`: Algorithm 1's output given "
                      "by hand (to reproduce a paper); `g` alone takes f_b and Lambda from the closed form; checked "
                      "exactly: J f_b + Lambda p == 0 and J g == 0",
                      "none"),
      number_field<C>("dwell_time_s", FIELD_REF(C, hybrid.dwell_time_s), "s", non_negative(),
                      "least time between two jumps, against chattering"),
      number_field<C>("jump_v_tolerance", FIELD_REF(C, hybrid.jump_v_tolerance), "", non_negative(),
                      "no jumps while V = \\|p\\|^2 is below it (there l + mu rho is round-off)"),
      [] {
        static constexpr std::string_view kNames[] = {"slow_only", "to_limit", "barrier_bounded", "rate_bounded"};
        Field<C> f;
        f.key = "velocity_scaling";
        f.type = FieldType::Choice;
        f.choices = kNames;
        f.get_choice = [](const C& c) {
          if (!c.scaling.speed_up) return std::size_t{0};
          return std::size_t{c.scaling.barrier_bounded ? 2u : c.scaling.rate_bound_per_s > 0.0 ? 3u : 1u};
        };
        f.set_choice = [](C& c, std::size_t i) {
          c.scaling.speed_up = i >= 1;
          c.scaling.barrier_bounded = i == 2;
          c.scaling.rate_bound_per_s = i == 3 ? controller::kRateBoundPerS : 0.0;
        };
        f.doc =
            "`slow_only`: F = min{1, s vmax / max\\|v_i\\|, s wmax / max\\|w_i\\|} (Section 5); `to_limit`: "
            "without the 1, so also speeds up (same paths); `barrier_bounded` (local barrier, b per group): "
            "F at most 1 / b_G^2 of the least slowed group still away from its targets, 1 once all have "
            "arrived (docs/controller.md); `rate_bounded`: to the limit, but at most so fast that V decays at "
            "2/s, -F l <= 2 V (the targets are approached at rate 1/s at most, as the barrier certificates' "
            "task gain), so robots at their goals do not jitter";
        return f;
      }(),
      number_field<C>("speed_fraction", FIELD_REF(C, scaling.fraction), "",
                      FieldRange{0.0, 1.0, true, false, "a fraction of the limits"}, "s in F (the paper's factor 1/2)"),
      choice_field<C, controller::BarrierKind>(
          "barrier", FIELD_REF(C, hybrid.barrier),
          "`product`: b = the product of every factor (the paper, Lemma 1); `local`: b = the product of "
          "sigma_delta(factor), 1 for every factor beyond its delta (docs/controller.md, \"The local barrier\")"),
      custom_field<C>("local_barrier", "map", "the local barrier's deltas, below", "from the margin"),
      choice_field<C, Tuning>(
          "tuning", FIELD_REF(C, tuning),
          "`manual`: the values written (and these defaults); `auto`: gamma1, gamma2, chi (and `chi_mode`), k(0), "
          "Pi's targets, `b_min` and `mu` derived from the scenario's scales and checked by a short kinematic run "
          "(docs/controller.md); also picks `barrier: local` unless `barrier` is written. A hybrid scenario that "
          "writes none of `tuning`, `gamma1`, `gamma2`, `chi`, `chi_mode`, `b_min`, `mu`, `explicit` gets `auto` "
          "(and `kinematic.limit_speed: true` unless written)"),
      number_field<C>("task_gain", FIELD_REF(C, baseline.task_gain), "", positive(),
                      "baselines: nominal velocity u_nom = F task_gain (f_b + g chi(0)) with the hybrid's uniform "
                      "scaling F (1/s for point targets)"),
      choice_field<C, controller::UnicycleMapping>(
          "unicycle_map", FIELD_REF(C, baseline.mapping),
          "baselines: `feedback_linearization`: (26) with each robot's `lookahead_m`; "
          "`si_to_uni`: the Robotarium's si_to_uni_dynamics, a map of the axle midpoint's "
          "velocity: refused where the safety filter acts on P (ORCA, the `hybridnav` barrier "
          "pipeline); the `robotarium` pipelines map by it whatever this says"),
      custom_field<C>("si_to_uni", "map", "baselines: the si_to_uni map's gains, below"),
      custom_field<C>("barrier_certificate", "map", "the barrier certificates' settings, below"),
      custom_field<C>("orca", "map", "ORCA's settings, below"),
  };
  return table;
}

const FieldTable<controller::ParameterRange>& parameter_fields() {
  using P = controller::ParameterRange;
  static const FieldTable<P> table = {
      number_field<P>("min", FIELD_REF(P, min), "", {}, "lower end of its interval in A (gamma: positive)",
                      "1e-3 (chi: -1e3)"),
      number_field<P>("max", FIELD_REF(P, max), "", {}, "upper end (gamma: positive)", "1e3"),
      number_field<P>("initial", FIELD_REF(P, initial), "", {}, "its value in k(0), within [min, max]", "1"),
      number_field<P>("weight", FIELD_REF(P, weight), "", non_negative(), "w in its term w (kappa - c)^2 of Pi", "1"),
      number_field<P>("target", FIELD_REF(P, target), "", {}, "c in that term", "0 (chi: 1)"),
  };
  return table;
}

const FieldTable<controller::BaselineSettings>& si_to_uni_fields() {
  using B = controller::BaselineSettings;
  static const FieldTable<B> table = {
      number_field<B>("gain", FIELD_REF(B, si_to_uni_gain), "", positive(), "v = gain (cos th ux + sin th uy)"),
      number_field<B>("angular_limit_rad_s", FIELD_REF(B, si_to_uni_angular_limit_rad_s), "rad/s", positive(),
                      "w = limit atan2(-sin th ux + cos th uy, v) / (pi/2)", "pi"),
  };
  return table;
}

const FieldTable<controller::BarrierCertificateSettings>& barrier_certificate_fields() {
  using B = controller::BarrierCertificateSettings;
  static const FieldTable<B> table = [] {
    FieldTable<B> t = {
        number_field<B>("gamma", FIELD_REF(B, gamma), "", positive(),
                        "-2 (x_i - x_j).(u_i - u_j) <= gamma h_ij^3, grad s_w.u_i >= -gamma s_w^3"),
        number_field<B>("safety_radius_m", FIELD_REF(B, safety_radius_m), "m", positive(),
                        "r in h_ij = \\|x_i - x_j\\|^2 - r^2: the least distance between two P's (the Robotarium's "
                        "default; set it to the scenario's pair threshold r_i + r_j to compare like with like)"),
        number_field<B>("max_speed_mps", FIELD_REF(B, max_speed_mps), "m/s", positive(),
                        "the octagon inscribed in \\|u_i\\| <= this bounds each P's velocity"),
        choice_field<B, controller::BarrierPipeline>(
            "pipeline", FIELD_REF(B, pipeline),
            "`hybridnav`: the nominal scaled uniformly, the QP on P (octagon vertices on the axes), (26), the output "
            "scaled uniformly; `robotarium`: as the Robotarium's si_barriers example (rps): all at the axle midpoint, "
            "the nominal clipped per robot, the arena's boundary rows, rps's octagon, si_to_uni, rps's wheel "
            "thresholding; `robotarium_unicycle`: as rps's uni_barriers example (its unicycle barrier certificate; "
            "rps uses `gamma` 150, `safety_radius_m` 0.12 there) (docs/baselines.md)"),
        number_field<B>(
            "nominal_limit_mps", FIELD_REF(B, nominal_limit_mps), "m/s", positive(),
            "robotarium pipelines: each robot's nominal task_gain (f_b + g chi(0)) clipped to this norm (rps's "
            "velocity_magnitude_limit)"),
        optional_field<B>("boundary_margin_m", FIELD_REF(B, boundary_margin_m), "m", non_negative(),
                          "robotarium pipelines: the boundary rows keep each point r/2 inside the arena grown by this",
                          "0.1 (`robotarium`: rps's [-1.7, 1.7, -1.1, 1.1]), 0 (`robotarium_unicycle`)"),
        number_field<B>(
            "projection_distance_m", FIELD_REF(B, projection_distance_m), "m", positive(),
            "`robotarium_unicycle`: the barrier acts on the points this far ahead of the axle midpoint, with "
            "radius `safety_radius_m` + 2 x this"),
    };
    // The pipeline's keys are written back only when not at their defaults, so that older runs'
    // scenario files stay as they were.
    const B d{};
    for (auto& f : t) {
      if (f.key == "pipeline") f.emitted = [d](const B& b) { return b.pipeline != d.pipeline; };
      if (f.key == "nominal_limit_mps")
        f.emitted = [d](const B& b) { return b.nominal_limit_mps != d.nominal_limit_mps; };
      if (f.key == "projection_distance_m") {
        f.emitted = [d](const B& b) { return b.projection_distance_m != d.projection_distance_m; };
      }
    }
    return t;
  }();
  return table;
}

const FieldTable<controller::OrcaSettings>& orca_fields() {
  using O = controller::OrcaSettings;
  static const FieldTable<O> table = {
      optional_field<O>("radius_m", FIELD_REF(O, radius_m), "m", positive(),
                        "ORCA's robot radius (pairs are kept r_i + r_j apart)", "each robot's `collision_radius_m`"),
      number_field<O>("time_horizon_s", FIELD_REF(O, lp.time_horizon_s), "s", positive(),
                      "tau of the velocity obstacles between robots"),
      number_field<O>("obstacle_time_horizon_s", FIELD_REF(O, lp.obstacle_time_horizon_s), "s", positive(),
                      "tau of the obstacle lines n.v >= -d / tau (d = s / \\|grad s\\|)"),
      number_field<O>("neighbor_distance_m", FIELD_REF(O, lp.neighbor_distance_m), "m", positive(),
                      "robots farther apart are ignored"),
      number_field<O>("max_speed_mps", FIELD_REF(O, lp.max_speed_mps), "m/s", positive(), "the speed disc of the LP"),
      number_field<O>("keep_right_rad", FIELD_REF(O, keep_right_rad), "rad", non_negative(),
                      "a robot whose velocity ORCA had to change prefers the right side by this angle (0: textbook "
                      "ORCA, which deadlocks a symmetric swap)"),
  };
  return table;
}

const FieldTable<LocalBarrierScenarioSettings>& local_barrier_fields() {
  using L = LocalBarrierScenarioSettings;
  static const FieldTable<L> table = {
      optional_field<L>("margin_m", FIELD_REF(L, margin_m), "m", positive(),
                        "the distance beyond contact at which a factor stops counting: two robots at the largest "
                        "`v_max` close it in 15 control periods T (0.198 m for GRITSbots at 33 ms); the deltas below "
                        "default from it",
                        "2 v_max (15 T)"),
      optional_field<L>("pair_delta_m2", FIELD_REF(L, pair_delta_m2), "m^2", positive(),
                        "delta of every pair factor \\|x_i - x_j\\|^2 - (r_i + r_j)^2",
                        "(r_i + r_j + margin)^2 - (r_i + r_j)^2"),
      choice_field<L, LocalBarrierScope>(
          "scope", FIELD_REF(L, scope),
          "`team`: one b for the whole team; `group`: each robot group (robots tied by a target row) moves with "
          "b_G of the factors that touch it, and its patrol slows only for the near robots it closes in on "
          "(docs/controller.md, \"b per robot group\"); `auto`: `tuning: auto` chooses by its check runs, "
          "`tuning: manual` takes `team`"),
      optional_field<L>(
          "swirl_kappa", FIELD_REF(L, swirl_kappa), "", non_negative(),
          "kappa: the collision term -gamma2 a eta becomes -gamma2 a (eta + kappa R eta), R the quarter "
          "turn counterclockwise in each robot's block, so that robots meeting head-on pass each other; R "
          "is skew, so a / b still decreases along it (docs/controller.md, \"The swirl\")",
          "0; 1 with `tuning: auto`"),
      optional_field<L>(
          "slide_kappa", FIELD_REF(L, slide_kappa), "", non_negative(),
          "kappa of the slide: along every column of g whose chi is 0 (a motion along V that does not "
          "patrol) chi gains kappa tanh(margin g_c . grad log b / \\|g_c\\|) / \\|g_c\\|, so robots free to "
          "move along V make way toward larger b (gamma1 b^2 kappa m/s at most; docs/controller.md, \"The "
          "slide\")",
          "0; with `tuning: auto`: v / (gamma1 b^2) when a column of g does not patrol"),
      choice_field<L, YieldRelease>(
          "yield_release", FIELD_REF(L, yield_release),
          "b per group: `on`: a robot that yields to a near robot ahead credits the gap's opening by that "
          "robot's own (yielded) patrol, so it goes on at full speed once the gap stops closing (a full ring "
          "patrols as a whole); `off`: it yields on its own patrol alone; `auto`: on with `tuning: auto`, off "
          "with `tuning: manual` (docs/controller.md, \"The yield release\")"),
      custom_field<L>(
          "obstacle_delta", "map",
          "`{obstacle name: delta}` in the obstacle polynomial's units; default: lines margin \\|grad s\\|, "
          "circles s at margin from the boundary on the free side, other polynomials margin x the median "
          "\\|grad s\\| at the robots' starts",
          "from the margin"),
  };
  return table;
}

const FieldTable<TimingSettings>& timing_fields() {
  using T = TimingSettings;
  static const FieldTable<T> table = {
      number_field<T>("duration_s", FIELD_REF(T, duration_s), "s", positive(), "simulated time"),
      number_field<T>("control_period_s", FIELD_REF(T, control_period_s), "s", positive(),
                      "the controller tick (the Robotarium's), zero-order hold; at most `duration_s`"),
      choice_field<T, PhysicsProfile>(
          "physics_profile", FIELD_REF(T, physics_profile),
          "`fast`: each robot one rigid body (under `ground.contact_model: creep`; the multibody under `coulomb`), 8 "
          "substeps, 5 solver iterations; `reference`: the multibody robot, 16 substeps, 10 iterations. Sets the "
          "defaults of the two keys below (explicit keys win); accuracy: "
          "[physics.md](physics.md#physics-profiles-reference-and-fast)"),
      integer_field<T>("physics_substeps", FIELD_REF(T, physics_substeps), "", between(1, 100000),
                       "Bullet steps per tick: dt = 0.033 / 8 s (about 242 Hz)", "8 (fast), 16 (reference)"),
      custom_field<T>("physics_dt_s", "number",
                      "instead of `physics_substeps` (s): must divide the control period a whole number of times "
                      "(written back as `physics_substeps`)"),
      integer_field<T>("solver_iterations", FIELD_REF(T, solver_iterations), "", between(1, 10000),
                       "Bullet solver iterations per step", "5 (fast), 10 (reference)"),
      number_field<T>("output_period_s", FIELD_REF(T, output_period_s), "s", positive(), "trajectory.csv sample period",
                      "the control period"),
      number_field<T>("convergence_tolerance_m", FIELD_REF(T, convergence_tolerance_m), "m", positive(),
                      "a run has converged when every robot's first-order distance to its target set, "
                      "\\|p_r\\| / \\|grad p_r\\| over its rows, stays at most this for the hold time (5 % of "
                      "`duration_s`); 5 mm: a twentieth of a GRITSbot, several times the tracking noise"),
  };
  return table;
}

const FieldTable<KinematicSettings>& kinematic_fields() {
  using K = KinematicSettings;
  static const FieldTable<K> table = [] {
    FieldTable<K> t = {
        choice_field<K, K::Model>("model", FIELD_REF(K, model),
                                  "`point`: dx/dt = f(x, k) (ideal points, Section 4; no speed limit unless "
                                  "`limit_speed`); `unicycle`: P, theta through (26) and the uniform scaling"),
        choice_field<K, K::Integrator>(
            "integrator", FIELD_REF(K, integrator),
            "`adaptive`: Dormand-Prince 5(4) with error control and located jumps; "
            "`fixed_step`: classical RK4, jumps at step ends; `sampled`: the control period, "
            "zero-order hold (the scaled commands, also for points); `robotarium`: the control period as "
            "the Robotarium simulator `rps` steps: wheels of (v, w) clipped to 12.5 rad/s with rps's "
            "radius 0.016 m and base 0.11 m, forward Euler of the axle midpoint (P - `lookahead_m` "
            "along the heading), heading wrapped to (-pi, pi]; `unicycle` model and "
            "`control_period_s` 0.033 only (docs/baselines.md)"),
        number_field<K>("rel_tol", FIELD_REF(K, rel_tol), "", positive(),
                        "adaptive: relative error tolerance per step"),
        number_field<K>("abs_tol", FIELD_REF(K, abs_tol), "m", positive(),
                        "adaptive: absolute error tolerance per step"),
        number_field<K>("max_step_s", FIELD_REF(K, max_step_s), "s", positive(), "adaptive: largest step"),
        number_field<K>("fixed_step_s", FIELD_REF(K, fixed_step_s), "s", positive(), "fixed-step: the RK4 step"),
        boolean_field<K>("limit_speed", FIELD_REF(K, limit_speed),
                         "`point` with `adaptive` or `fixed_step`: scale every P's velocity by one factor so that none "
                         "exceeds `speed_fraction` x its `v_max_mps` (as the unicycle scaling does, without the turn "
                         "rate); off: f unscaled (the paper's Section 4), which can be very fast far from the target"),
    };
    t.back().emitted = [](const K& k) { return k.limit_speed; };  // only when set: older runs' files stay as they were
    return t;
  }();
  return table;
}

const FieldTable<NoiseSettings>& noise_fields() {
  using N = NoiseSettings;
  static const FieldTable<N> table = {
      number_field<N>("pose_sigma_m", FIELD_REF(N, sensing.pose_sigma_m), "m", non_negative(),
                      "Gaussian noise on each measured coordinate of P"),
      number_field<N>("heading_sigma_rad", FIELD_REF(N, sensing.heading_sigma_rad), "rad", non_negative(),
                      "Gaussian noise on the measured heading"),
      integer_field<N>("delay_ticks", FIELD_REF(N, sensing.delay_ticks), "ticks", between(0, 1000),
                       "the controller sees the measurement of this many ticks ago (shorter than the run)"),
      number_field<N>("wheel_gain_sigma", FIELD_REF(N, actuation.wheel_gain_sigma), "", non_negative(),
                      "wheel noise a = f (w + b): f ~ N(1, sigma), drawn every tick per wheel"),
      number_field<N>("wheel_bias_sigma_radps", FIELD_REF(N, actuation.wheel_bias_sigma_radps), "rad/s", non_negative(),
                      "b ~ N(0, sigma), drawn once per wheel per run"),
      number_field<N>("wheel_radius_sigma", FIELD_REF(N, calibration.wheel_radius_sigma), "",
                      between(0, 0.1, "a fraction of the nominal value"),
                      "calibration error the controller does not know: each wheel's actual radius is nominal (1 + e), "
                      "e ~ N(0, sigma), drawn once per run (the factor is clamped to [0.5, 1.5])"),
      number_field<N>("axle_length_sigma", FIELD_REF(N, calibration.axle_length_sigma), "",
                      between(0, 0.1, "a fraction of the nominal value"), "the same for the actual axle length"),
      number_field<N>("push_rate_per_s", FIELD_REF(N, pushes.rate_per_s), "1/s", between(0, 100, "pushes per second"),
                      "random pushes: a Poisson process of this rate per robot; needs `push_impulse_Ns`"),
      number_field<N>("push_impulse_Ns", FIELD_REF(N, pushes.impulse_Ns), "N s", between(0, 10),
                      "random pushes: the impulse magnitude, direction uniform in [0, 2 pi)"),
  };
  return table;
}

const FieldTable<EstimationSettings>& estimation_fields() {
  using E = EstimationSettings;
  static const FieldTable<E> table = {
      choice_field<E, E::PoseFilter>(
          "pose_filter", FIELD_REF(E, pose_filter),
          "`kalman`: every controller reads each robot's pose from an extended Kalman filter "
          "on the unicycle driven by the commanded wheel speeds, the measurement delay "
          "predicted through the commands since ([estimation.md](estimation.md)); `none`: "
          "the measured pose"),
      choice_field<E, E::WheelCalibration>(
          "wheel_calibration", FIELD_REF(E, wheel_calibration),
          "`online`: recursive least squares of each robot's wheel radii and axle, its side slip on a curve and "
          "its response lags from its pose increments, the wheel command corrected with the estimate (never "
          "beyond the wheel limit); `none`: the nominal body"),
      optional_field<E>("measurement_sigma_m", FIELD_REF(E, measurement_sigma_m), "m", non_negative(),
                        "the filter's and the calibration's noise on each measured coordinate of P",
                        "`noise.pose_sigma_m`"),
      optional_field<E>("measurement_heading_sigma_rad", FIELD_REF(E, measurement_heading_sigma_rad), "rad",
                        non_negative(), "their noise on the measured heading", "`noise.heading_sigma_rad`"),
      optional_field<E>(
          "process_wheel_fraction", FIELD_REF(E, process_wheel_fraction), "", between(0, 1),
          "the filter's process noise on each rim speed, a fraction of it",
          "root sum of squares of `noise.wheel_gain_sigma`, `wheel_radius_sigma`, `axle_length_sigma`, at "
          "least 0.02"),
      number_field<E>("process_position_walk_m_per_sqrts", FIELD_REF(E, process_position_walk_m_per_sqrts), "m/sqrt(s)",
                      non_negative(), "the filter's random walk of P (slip, pushes, what the wheels do not say)"),
      number_field<E>("process_heading_walk_rad_per_sqrts", FIELD_REF(E, process_heading_walk_rad_per_sqrts),
                      "rad/sqrt(s)", non_negative(), "and of the heading"),
      number_field<E>("calibration_forgetting", FIELD_REF(E, calibration_forgetting), "",
                      FieldRange{0.0, 1.0, true, false, {}},
                      "the calibration's forgetting factor per control tick (memory about 1 / (1 - it) ticks)"),
      number_field<E>("calibration_window_s", FIELD_REF(E, calibration_window_s), "s", between(0.01, 60),
                      "the pose-increment window of the calibration (at least one control period)"),
      number_field<E>("calibration_initial_speed_lag_s", FIELD_REF(E, calibration_initial_speed_lag_s), "s",
                      between(0, 0.1),
                      "the time constant with which the body's speed follows the wheel command, as the calibration "
                      "starts (a GRITSbot's step response on the default floor); estimated online from there"),
      number_field<E>("calibration_initial_turn_lag_s", FIELD_REF(E, calibration_initial_turn_lag_s), "s",
                      between(0, 0.1), "and its turn rate's"),
  };
  return table;
}

const FieldTable<ScriptedPush>& disturbance_fields() {
  using D = ScriptedPush;
  static const FieldTable<D> table = {
      required(
          number_field<D>("t_s", FIELD_REF(D, t_s), "s", non_negative(), "when (after the end of the run: a warning)")),
      custom_field<D>("robot", "integer", "the robot's number (from 1)", "", true),
      required(pair_field<D>("impulse_Ns", FIELD_PAIR(D, impulse_x_Ns, impulse_y_Ns), "N s", {},
                             "[x, y] impulse on the chassis, world frame (magnitude at most 10)")),
  };
  return table;
}

const FieldTable<WallSegment>& segment_fields() {
  using W = WallSegment;
  static const FieldTable<W> table = {
      required(pair_field<W>("from_m", FIELD_PAIR(W, x0_m, y0_m), "m", {}, "[x, y] of one end, world frame")),
      required(pair_field<W>("to_m", FIELD_PAIR(W, x1_m, y1_m), "m", {}, "[x, y] of the other end")),
      number_field<W>("thickness_m", FIELD_REF(W, thickness_m), "m", between(1e-4, 1),
                      "the wall's thickness across the segment (its faces lie half of it off the line)"),
      number_field<W>("height_m", FIELD_REF(W, height_m), "m", positive(), ""),
  };
  return table;
}

const FieldTable<Ground>& ground_fields() {
  using G = Ground;
  static const FieldTable<G> table = {
      number_field<G>("wheel_friction", FIELD_REF(G, wheel_friction), "", between(0, 10, "Bullet's friction cap"),
                      "Coulomb coefficient between the wheels and the ground; lower values slip"),
      choice_field<G, WheelContactModel>(
          "contact_model", FIELD_REF(G, contact_model),
          "`creep`: frictionless Bullet wheel contact plus a brush-model traction force, so the wheels slip with the "
          "force they transmit; `coulomb`: Bullet's rigid Coulomb contact (no slip below mu N) "
          "([physics.md](physics.md#wheel-ground-contact-creep-and-coulomb))"),
      number_field<G>("slip_stiffness_N_per_mps", FIELD_REF(G, slip_stiffness_N_per_mps), "N/(m/s)",
                      FieldRange{0.0, 1e4, true, false, {}},
                      "creep: per-wheel slip stiffness C, traction per unit slip speed at small slip"),
      custom_field<G>("patches", "list of maps", "rectangles of their own wheel friction, below (no two overlapping)",
                      "[]"),
  };
  return table;
}

const FieldTable<FrictionPatch>& patch_fields() {
  using P = FrictionPatch;
  static const FieldTable<P> table = {
      required(number_field<P>("x_min_m", FIELD_REF(P, x_min_m), "m", {}, "the rectangle, world frame")),
      required(number_field<P>("x_max_m", FIELD_REF(P, x_max_m), "m", {}, "more than `x_min_m`")),
      required(number_field<P>("y_min_m", FIELD_REF(P, y_min_m), "m", {}, "")),
      required(number_field<P>("y_max_m", FIELD_REF(P, y_max_m), "m", {}, "more than `y_min_m`")),
      required(number_field<P>("wheel_friction", FIELD_REF(P, wheel_friction), "",
                               between(0, 10, "Bullet's friction cap"), "the wheel friction inside")),
  };
  return table;
}

const FieldTable<SnapshotSettings>& snapshot_fields() {
  using S = SnapshotSettings;
  static const FieldTable<S> table = [] {
    FieldTable<S> t = {
        custom_field<S>("times_s", "list of numbers",
                        "simulated times (s) of the snapshot PNGs written by `run` (`DIR/snapshots/t_010.00.png`); "
                        "after the end of the run: a warning",
                        "[]"),
        integer_field<S>("width_px", FIELD_REF(S, width_px), "px",
                         between(common::kMinFrameSidePx, common::kMaxImageSidePx),
                         "picture width (at most 40 million px in all)"),
        integer_field<S>("height_px", FIELD_REF(S, height_px), "px",
                         between(common::kMinFrameSidePx, common::kMaxImageSidePx), "picture height"),
        number_field<S>("trail_s", FIELD_REF(S, trail_s), "s", non_negative(),
                        "trail behind each robot (0: the whole path)"),
        boolean_field<S>("plots", FIELD_REF(S, plots),
                         "also write the run's plots (`render --plots`) into `DIR/plots/`"),
    };
    t[4].emitted = [](const S& s) { return s.plots; };  // only when set: older runs' files stay as they were
    return t;
  }();
  return table;
}

const FieldTable<MetricsSettings>& metrics_fields() {
  using M = MetricsSettings;
  static const FieldTable<M> table = {
      number_field<M>(
          "convergence_v_tolerance", FIELD_REF(M, convergence_v_tolerance), "", positive(),
          "the reference line of the V plot; no longer the verdict (that is `timing.convergence_tolerance_m`)"),
      number_field<M>("too_close_m", FIELD_REF(M, too_close_m), "m", non_negative(),
                      "Robotarium check: robot centres closer than this..."),
      number_field<M>("too_close_offset_m", FIELD_REF(M, too_close_offset_m), "m", {},
                      "...each centre taken this far ahead of the axle"),
      pair_field<M>("laps_center_m", FIELD_PAIR(M, laps_center_x_m, laps_center_y_m), "m", {},
                    "laps are counted as turns of P about this point"),
  };
  return table;
}

#undef FIELD_REF
#undef FIELD_PAIR

std::vector<SectionDoc> schema_markdown() {
  return {
      {"top level", markdown_table(top_level_fields())},
      {"`robots[i]`", markdown_table(robot_fields())},
      {"`robot_defaults`", markdown_table(robot_default_fields())},
      {"`body`", markdown_table(body_fields())},
      {"`patrol[i]`", markdown_table(patrol_fields())},
      {"`obstacles[i]`", markdown_table(obstacle_fields())},
      {"`obstacles[i].geometry`", markdown_table(geometry_fields())},
      {"`arena`", markdown_table(arena_fields())},
      {"`controller`", markdown_table(controller_fields())},
      {"`controller.gamma1`, `gamma2`, `chi[i]`", markdown_table(parameter_fields())},
      {"`controller.local_barrier`", markdown_table(local_barrier_fields())},
      {"`controller.si_to_uni`", markdown_table(si_to_uni_fields())},
      {"`controller.barrier_certificate`", markdown_table(barrier_certificate_fields())},
      {"`controller.orca`", markdown_table(orca_fields())},
      {"`timing`", markdown_table(timing_fields())},
      {"`kinematic`", markdown_table(kinematic_fields())},
      {"`noise`", markdown_table(noise_fields())},
      {"`estimation`", markdown_table(estimation_fields())},
      {"`disturbances[i]`", markdown_table(disturbance_fields())},
      {"`segments[i]`", markdown_table(segment_fields())},
      {"`ground`", markdown_table(ground_fields())},
      {"`ground.patches[i]`", markdown_table(patch_fields())},
      {"`snapshots`", markdown_table(snapshot_fields())},
      {"`metrics`", markdown_table(metrics_fields())},
  };
}

#define HYBRIDNAV_FIELD_TEMPLATES(T)                                   \
  template std::string field_value_text<T>(const Field<T>&, const T&); \
  template std::string markdown_table<T>(const FieldTable<T>&);
HYBRIDNAV_FIELD_TEMPLATES(Scenario)
HYBRIDNAV_FIELD_TEMPLATES(ScenarioRobot)
HYBRIDNAV_FIELD_TEMPLATES(RobotBodySettings)
HYBRIDNAV_FIELD_TEMPLATES(ScenarioPatrol)
HYBRIDNAV_FIELD_TEMPLATES(ScenarioObstacle)
HYBRIDNAV_FIELD_TEMPLATES(ObstacleGeometry)
HYBRIDNAV_FIELD_TEMPLATES(Arena)
HYBRIDNAV_FIELD_TEMPLATES(ControllerSettings)
HYBRIDNAV_FIELD_TEMPLATES(controller::ParameterRange)
HYBRIDNAV_FIELD_TEMPLATES(controller::BaselineSettings)
HYBRIDNAV_FIELD_TEMPLATES(controller::BarrierCertificateSettings)
HYBRIDNAV_FIELD_TEMPLATES(controller::OrcaSettings)
HYBRIDNAV_FIELD_TEMPLATES(LocalBarrierScenarioSettings)
HYBRIDNAV_FIELD_TEMPLATES(TimingSettings)
HYBRIDNAV_FIELD_TEMPLATES(KinematicSettings)
HYBRIDNAV_FIELD_TEMPLATES(NoiseSettings)
HYBRIDNAV_FIELD_TEMPLATES(EstimationSettings)
HYBRIDNAV_FIELD_TEMPLATES(ScriptedPush)
HYBRIDNAV_FIELD_TEMPLATES(Ground)
HYBRIDNAV_FIELD_TEMPLATES(FrictionPatch)
HYBRIDNAV_FIELD_TEMPLATES(SnapshotSettings)
HYBRIDNAV_FIELD_TEMPLATES(MetricsSettings)
#undef HYBRIDNAV_FIELD_TEMPLATES

}  // namespace hybridnav::worlds
