#include "controller/polynomial_parser.hpp"
#include "test_files.hpp"
#include "worlds/scenario_loader.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

using namespace hybridnav;
using namespace hybridnav::worlds;
namespace fs = std::filesystem;

namespace {

std::string source_dir() { return HYBRIDNAV_SOURCE_DIR; }
std::string paper(const std::string& name) { return source_dir() + "/scenarios/paper/" + name; }

using hybridnav::test::read_text;

controller::Polynomial local(const std::string& text) {
  return controller::parse_polynomial(text, controller::VariableSet::planar());
}

std::vector<ScenarioDiagnostic> errors_of(const std::string& text, const std::string& name = "t.yaml",
                                          const std::vector<ScenarioOverride>& overrides = {}) {
  try {
    load_scenario_text(text, name, overrides);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

const char* kMinimal =
    "version: 1\n"
    "robots:\n"
    "  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
    "  - {x_m: 1, y_m: 0, theta_rad: 0}\n"
    "patrol:\n"
    "  - {robots: [1, 2], polynomials: [\"x^2 + y^2 - 1\"]}\n";

}  // namespace

TEST_CASE("example 1 loads to the paper's values", "[scenario]") {
  const Scenario s = load_scenario_file(paper("example1.yaml"));
  REQUIRE(s.robots.size() == 4);
  const double x0[] = {-1.2, -0.4, 0.4, 1.2};
  for (int i = 0; i < 4; ++i) {
    CHECK(s.robots[i].initial.x_m == x0[i]);
    CHECK(s.robots[i].initial.y_m == 0.0);
    CHECK(s.robots[i].collision_radius_m == 0.15);  // pair threshold 0.3 (NOTES 5)
  }
  REQUIRE(s.patrol.size() == 4);
  CHECK(s.patrol[0].robots == std::vector<std::size_t>{0});
  CHECK(s.patrol[0].polynomials[0].polynomial == local("x + 1"));
  CHECK(s.patrol[0].polynomials[1].polynomial == local("y + 1/2"));
  CHECK(s.patrol[3].polynomials[1].polynomial == local("y + 0.5"));
  CHECK(target_polynomial_count(s) == 8);
  REQUIRE(s.obstacles.size() == 4);
  CHECK(s.obstacles[0].boundary.polynomial == local("x - 7/5"));
  CHECK(s.obstacles[3].boundary.polynomial == local("y - 4/5"));
  CHECK(s.obstacles[0].free_side == FreeSide::Initial);
  CHECK(s.controller.hybrid.mu == 0.01);
  CHECK(s.controller.hybrid.gamma1.min == 1e-3);
  CHECK(s.controller.hybrid.gamma1.max == 1e3);
  CHECK(s.controller.hybrid.gamma1.initial == 1.0);
  CHECK(s.controller.hybrid.gamma2.initial == 0.5);
  CHECK(s.controller.hybrid.gamma1.weight == 1.0);
  CHECK(s.controller.hybrid.gamma1.target == 0.0);
  CHECK(s.controller.hybrid.chi.empty());
  CHECK_FALSE(s.controller.explicit_design.has_value());
}

TEST_CASE("example 2 loads to the paper's values", "[scenario]") {
  const Scenario s = load_scenario_file(paper("example2.yaml"));
  REQUIRE(s.robots.size() == 3);
  CHECK(s.robots[0].initial.x_m == -0.5);
  CHECK(s.robots[2].initial.y_m == 0.5);
  REQUIRE(s.patrol.size() == 1);
  CHECK(s.patrol[0].robots == std::vector<std::size_t>{0, 1, 2});
  CHECK(s.patrol[0].polynomials[0].polynomial ==
        local("x^4 - x^2 + y^2") - controller::Polynomial(controller::Rational(1, 100)));
  CHECK(s.controller.hybrid.gamma1.min == 1e3);
  CHECK(s.controller.hybrid.gamma1.max == 1e6);
  CHECK(s.controller.hybrid.gamma1.initial == 1e3);
  CHECK(s.controller.hybrid.gamma2.initial == 1e-2);
  REQUIRE(s.controller.hybrid.chi.size() == 1);
  CHECK(s.controller.hybrid.chi[0].initial == 1.0);
  CHECK(s.controller.hybrid.chi[0].target == 1.0);
  REQUIRE(s.controller.explicit_design.has_value());
  const auto& d = *s.controller.explicit_design;
  CHECK(d.f_b.size() == 6);
  CHECK(d.g.size() == 6);
  CHECK(d.g[0].size() == 3);
  CHECK(d.lambda.size() == 3);
  const auto vars = controller::VariableSet::agents(3);
  CHECK(d.g[1][2].polynomial == controller::parse_polynomial("x1 - 2*x1^3", vars));
}

TEST_CASE("example 3 and the experiments load to the paper's values", "[scenario]") {
  const Scenario s = load_scenario_file(paper("example3.yaml"));
  const auto vars = controller::VariableSet::agents(3);
  REQUIRE(s.formation.size() == 2);
  CHECK(s.formation[0].polynomial == controller::parse_polynomial("(x1 - x2)^2 + (y1 - y2)^2 - 1/4", vars));
  CHECK(s.patrol[0].polynomials[0].polynomial == local("x^2 + y^2 - 1/8"));
  CHECK(s.robots[0].initial.x_m == -1.0);
  CHECK(s.robots[0].initial.y_m == -0.6);
  CHECK(s.robots[2].initial.y_m == 0.6);
  REQUIRE(s.controller.hybrid.chi.size() == 3);
  CHECK(s.controller.hybrid.chi[0].initial == 0.0);
  CHECK(s.controller.hybrid.chi[2].initial == 1.0);
  CHECK(s.controller.hybrid.gamma2.initial == 1e-3);

  const Scenario e1 = load_scenario_file(paper("experiment1.yaml"));
  CHECK(e1.robots[0].initial.theta_rad == 0.0);
  CHECK(e1.robots[1].initial.theta_rad == Approx(M_PI / 2));
  CHECK(e1.robots[2].initial.theta_rad == Approx(M_PI));
  CHECK(e1.robots[3].initial.theta_rad == Approx(1.5 * M_PI));
  CHECK(e1.robots[3].lookahead_m == 0.1);
  const Scenario e2 = load_scenario_file(paper("experiment2.yaml"));
  CHECK(e2.robots[0].initial.theta_rad == Approx(M_PI));
  CHECK(e2.robots[1].initial.theta_rad == Approx(M_PI / 2));
  CHECK(e2.robots[2].initial.theta_rad == Approx(1.5 * M_PI));
  const Scenario e3 = load_scenario_file(paper("experiment3.yaml"));
  for (const auto& r : e3.robots) CHECK(r.initial.theta_rad == 0.0);
  CHECK(e3.robots[1].initial.x_m == -0.5);
  // GRITSbot defaults.
  CHECK(e3.robots[0].body.wheel_radius_m == 0.016);
  CHECK(e3.robots[0].body.axle_length_m == 0.105);
  CHECK(e3.robots[0].body.wheel_speed_max_radps == 12.5);
  CHECK(e3.robots[0].body.v_max_mps == 0.2);
  CHECK(e3.robots[0].body.chassis_radius_m * 2 == 0.11);
}

TEST_CASE("every broken file of the corpus yields its message at its line and column", "[scenario]") {
  const fs::path dir = fs::path(source_dir()) / "tests/worlds/broken";
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string text = read_text(entry.path().string());
    const std::string name = entry.path().filename().string();
    const auto diags = errors_of(text, name);
    CAPTURE(name);
    REQUIRE_FALSE(diags.empty());
    // Each "# expect: LINE:COL: text" line names one diagnostic that must be present.
    std::istringstream lines(text);
    std::string line;
    std::size_t expectations = 0;
    const std::regex expect_re("^# expect: ([0-9]+):([0-9]+): (.*)$");
    while (std::getline(lines, line)) {
      std::smatch m;
      if (!std::regex_match(line, m, expect_re)) continue;
      ++expectations;
      const int want_line = std::stoi(m[1]);
      const int want_col = std::stoi(m[2]);
      const std::string want_text = m[3];
      bool found = false;
      std::string all;
      for (const auto& d : diags) {
        const std::string formatted = d.format();
        all += formatted + "\n";
        const std::string head = name + ":" + std::to_string(want_line) + ":" + std::to_string(want_col) + ": error: ";
        if (formatted.rfind(head, 0) == 0 && formatted.find(want_text) != std::string::npos) found = true;
      }
      CAPTURE(line, all);
      CHECK(found);
    }
    CHECK(expectations > 0);
  }
  CHECK(files >= 15);
}

TEST_CASE("a polynomial error carries a caret under the offending character", "[scenario]") {
  const std::string text =
      "version: 1\n"
      "robots:\n"
      "  - {x_m: 0, y_m: 0, theta_rad: 0}\n"
      "patrol:\n"
      "  - robots: [1]\n"
      "    polynomials: ['x + w']\n";
  const auto diags = errors_of(text);
  REQUIRE(diags.size() == 1);
  CHECK(diags[0].location.line == 6);
  CHECK(diags[0].location.column == 24);  // the 'w'
  CHECK(diags[0].detail == "    polynomials: ['x + w']\n" + std::string(23, ' ') + "^");
}

TEST_CASE("the resolved scenario loads back to the same values", "[scenario]") {
  for (const char* f : {"example1.yaml", "example2.yaml", "example3.yaml", "experiment1.yaml"}) {
    CAPTURE(f);
    const Scenario a = load_scenario_file(paper(f));
    const std::string emitted = emit_scenario(a);
    const Scenario b = load_scenario_text(emitted, "resolved.yaml");
    CHECK(emit_scenario(b) == emitted);
    REQUIRE(b.robots.size() == a.robots.size());
    for (std::size_t i = 0; i < a.robots.size(); ++i) {
      CHECK(b.robots[i].initial.theta_rad == a.robots[i].initial.theta_rad);  // bit-exact
      CHECK(b.robots[i].body.chassis_mass_kg == a.robots[i].body.chassis_mass_kg);
    }
    CHECK(b.controller.hybrid.gamma1.max == a.controller.hybrid.gamma1.max);
    CHECK(b.controller.explicit_design.has_value() == a.controller.explicit_design.has_value());
    CHECK(b.patrol.size() == a.patrol.size());
    CHECK(b.patrol[0].polynomials[0].polynomial == a.patrol[0].polynomials[0].polynomial);
    CHECK(b.obstacles.size() == a.obstacles.size());
  }
}

TEST_CASE("overrides change values and are checked like the file", "[scenario]") {
  const Scenario s =
      load_scenario_text(kMinimal, "m.yaml",
                         {parse_override("noise.pose_sigma_m=0.01"), parse_override("robots[2].x_m=0.75"),
                          parse_override("ground.wheel_friction=0.3"), parse_override("timing.duration_s=5")});
  CHECK(s.noise.sensing.pose_sigma_m == 0.01);
  CHECK(s.robots[1].initial.x_m == 0.75);
  CHECK(s.ground.wheel_friction == 0.3);
  CHECK(s.timing.duration_s == 5.0);
  // A misspelt override key is an unknown key like any other.
  const auto diags = errors_of(kMinimal, "m.yaml", {parse_override("noise.pose_sigma=0.01")});
  REQUIRE(diags.size() == 1);
  CHECK(diags[0].message == "unknown key 'pose_sigma' (did you mean 'pose_sigma_m'?)");
  CHECK(diags[0].key_path == "noise.pose_sigma");
  // A bad value is a type error; an index past the list is refused.
  CHECK(errors_of(kMinimal, "m.yaml", {parse_override("controller.mu=abc")}).at(0).message ==
        "expected a number, got 'abc'");
  CHECK(errors_of(kMinimal, "m.yaml", {parse_override("robots[3].x_m=1")}).at(0).message.find("has no item 3") !=
        std::string::npos);
  CHECK_THROWS_AS(parse_override("no-equals-sign"), std::invalid_argument);
}

TEST_CASE("the robustness keys load, default and round-trip", "[scenario][robustness]") {
  const Scenario d = load_scenario_text(kMinimal, "m.yaml");
  CHECK(d.ground.contact_model == WheelContactModel::Creep);
  CHECK(d.ground.slip_stiffness_N_per_mps == 5.0);
  CHECK(d.timing.physics_profile == PhysicsProfile::Fast);
  CHECK(d.timing.physics_substeps == kFastSubsteps);
  CHECK(d.timing.solver_iterations == kFastSolverIterations);
  CHECK(d.noise.calibration.wheel_radius_sigma == 0.0);
  CHECK(d.disturbances.empty());

  const std::string text = std::string(kMinimal) +
                           "timing: {physics_profile: reference, solver_iterations: 20}\n"
                           "ground: {contact_model: coulomb, slip_stiffness_N_per_mps: 12, wheel_friction: 0.3}\n"
                           "noise: {wheel_radius_sigma: 0.01, axle_length_sigma: 0.02, push_rate_per_s: 0.1,"
                           " push_impulse_Ns: 0.005}\n"
                           "disturbances:\n"
                           "  - {t_s: 2.5, robot: 2, impulse_Ns: [0.01, -0.02]}\n";
  const Scenario s = load_scenario_text(text, "r.yaml");
  CHECK(s.timing.physics_profile == PhysicsProfile::Reference);
  CHECK(s.timing.physics_substeps == 16);
  CHECK(s.timing.solver_iterations == 20);  // the explicit key wins over the profile
  CHECK(s.ground.contact_model == WheelContactModel::Coulomb);
  CHECK(s.ground.slip_stiffness_N_per_mps == 12.0);
  CHECK(s.noise.calibration.wheel_radius_sigma == 0.01);
  CHECK(s.noise.calibration.axle_length_sigma == 0.02);
  CHECK(s.noise.pushes.rate_per_s == 0.1);
  CHECK(s.noise.pushes.impulse_Ns == 0.005);
  REQUIRE(s.disturbances.size() == 1);
  CHECK(s.disturbances[0].t_s == 2.5);
  CHECK(s.disturbances[0].robot == 1);
  CHECK(s.disturbances[0].impulse_x_Ns == 0.01);
  CHECK(s.disturbances[0].impulse_y_Ns == -0.02);
  // The emitted scenario reads back to the same values.
  const Scenario again = load_scenario_text(emit_scenario(s), "again.yaml");
  CHECK(again.timing.physics_substeps == 16);
  CHECK(again.timing.solver_iterations == 20);
  CHECK(again.ground.contact_model == WheelContactModel::Coulomb);
  CHECK(again.noise.calibration.axle_length_sigma == 0.02);
  REQUIRE(again.disturbances.size() == 1);
  CHECK(again.disturbances[0].robot == 1);
  CHECK(again.disturbances[0].impulse_y_Ns == -0.02);
  // --set reaches the new keys.
  const Scenario o = load_scenario_text(
      kMinimal, "m.yaml",
      {parse_override("ground.contact_model=coulomb"), parse_override("timing.physics_profile=reference")});
  CHECK(o.ground.contact_model == WheelContactModel::Coulomb);
  CHECK(o.timing.physics_substeps == 16);
  CHECK(o.timing.solver_iterations == 10);
}

TEST_CASE("controller.barrier, local_barrier and tuning load, default and fail with file:line:col", "[scenario]") {
  const Scenario d = load_scenario_text(kMinimal, "m.yaml");
  CHECK(d.controller.hybrid.barrier == BarrierKind::Product);
  // kMinimal writes no tuning key: tuning auto by default, and the point model's speed limit.
  CHECK(d.controller.tuning == Tuning::Auto);
  CHECK(d.controller.tuning_defaulted);
  CHECK(d.kinematic.limit_speed);
  // One tuning key written: manual, and no speed limit unless asked for.
  for (const char* key : {"mu: 0.5", "gamma1: {min: 1, max: 10, initial: 2, weight: 1, target: 2}",
                          "chi_mode: unit_speed", "b_min: initial", "tuning: manual"}) {
    INFO(key);
    const Scenario m = load_scenario_text(std::string(kMinimal) + "controller:\n  " + key + "\n", "m.yaml");
    CHECK(m.controller.tuning == Tuning::Manual);
    CHECK_FALSE(m.controller.tuning_defaulted);
    CHECK_FALSE(m.kinematic.limit_speed);
  }
  // The baselines take no tuning: their scenarios stay as written.
  CHECK(load_scenario_text(std::string(kMinimal) + "controller: {type: orca}\n", "m.yaml").controller.tuning ==
        Tuning::Manual);
  CHECK(!d.controller.local_barrier.margin_m);
  const std::string text = std::string(kMinimal) +
                           "obstacles:\n"
                           "  - {name: disc, boundary: \"x^2 + y^2 - 0.04\"}\n"
                           "controller:\n"
                           "  barrier: local\n"
                           "  tuning: auto\n"
                           "  local_barrier: {margin_m: 0.3, pair_delta_m2: 0.2, obstacle_delta: {disc: 0.05}}\n";
  const Scenario s = load_scenario_text(text, "l.yaml");
  CHECK(s.controller.hybrid.barrier == BarrierKind::Local);
  CHECK(s.controller.tuning == Tuning::Auto);
  CHECK(*s.controller.local_barrier.margin_m == 0.3);
  CHECK(*s.controller.local_barrier.pair_delta_m2 == 0.2);
  CHECK(s.controller.local_barrier.obstacle_delta.at("disc") == 0.05);
  // The resolved scenario keeps them.
  const Scenario back = load_scenario_text(emit_scenario(s), "back.yaml");
  CHECK(back.controller.hybrid.barrier == BarrierKind::Local);
  CHECK(back.controller.tuning == Tuning::Auto);
  CHECK(back.controller.local_barrier.obstacle_delta.at("disc") == 0.05);
  CHECK(emit_scenario(back) == emit_scenario(s));

  auto one_error = [](const std::string& t) {
    const auto diags = errors_of(t, "e.yaml");
    REQUIRE(diags.size() == 1);
    return diags[0];
  };
  const std::string head = std::string(kMinimal) + "obstacles:\n  - {name: disc, boundary: \"x^2 + y^2 - 0.04\"}\n";
  auto e = one_error(head + "controller: {barrier: locl}\n");
  CHECK(e.message == "unknown value 'locl' (did you mean 'local'?)");
  CHECK(e.key_path == "controller.barrier");
  CHECK(e.location.line == 9);
  CHECK(e.location.column == 23);
  e = one_error(head + "controller: {tuning: automatic}\n");
  CHECK(e.key_path == "controller.tuning");
  e = one_error(head + "controller:\n  local_barrier: {margin_m: -1}\n");
  CHECK(e.key_path == "controller.local_barrier.margin_m");
  CHECK(e.message == "must be positive, got -1.0");
  CHECK(e.location.line == 10);
  e = one_error(head + "controller:\n  local_barrier: {margin: 1}\n");
  CHECK(e.message == "unknown key 'margin' (did you mean 'margin_m'?)");
  e = one_error(head + "controller:\n  local_barrier:\n    obstacle_delta: {dsic: 0.1}\n");
  CHECK(e.key_path == "controller.local_barrier.obstacle_delta.dsic");
  CHECK(e.message == "no obstacle is named 'dsic' (did you mean 'disc'?)");
  CHECK(e.location.line == 11);
  CHECK(e.location.column == 22);
  e = one_error(head + "controller:\n  local_barrier:\n    obstacle_delta: {disc: \"0.1\"}\n");
  CHECK(e.message == "expected a number, got the string '0.1'");
}

TEST_CASE("snapshots.plots: a boolean, false by default, emitted only when set", "[scenario]") {
  const Scenario plain = load_scenario_text(kMinimal, "t.yaml");
  CHECK_FALSE(plain.snapshots.plots);
  CHECK(emit_scenario(plain).find("plots") == std::string::npos);  // older runs' scenario.yaml unchanged
  const Scenario with = load_scenario_text(std::string(kMinimal) + "snapshots: {plots: true}\n", "t.yaml");
  CHECK(with.snapshots.plots);
  CHECK(load_scenario_text(emit_scenario(with), "resolved.yaml").snapshots.plots);
  const auto errors = errors_of(std::string(kMinimal) + "snapshots: {plots: 1}\n");
  REQUIRE(errors.size() == 1);
  CHECK_THAT(errors[0].message, Catch::Contains("expected true or false"));
  CHECK(errors[0].location.line == 7);
  CHECK(errors[0].key_path == "snapshots.plots");
}
