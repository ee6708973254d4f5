// The baseline controllers through the run loops, and the Controller interface's contract: a
// controller that throws or returns NaN stops the run with a clear error and a complete folder.

#include "engine_test_support.hpp"

#include "controller/controller_step.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace hybridnav;

namespace {

std::string baseline_scenario(const std::string& name) {
  return std::string(HYBRIDNAV_SOURCE_DIR) + "/scenarios/baselines/" + name;
}

worlds::Scenario load_baseline(const std::string& file, std::vector<std::string> sets) {
  sets.push_back("snapshots.times_s=[]");
  std::vector<worlds::ScenarioOverride> overrides;
  for (const auto& s : sets) overrides.push_back(worlds::parse_override(s));
  return worlds::load_scenario_file(baseline_scenario(file), overrides);
}

nlohmann::json summary_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(test::read_text(dir / "summary.json"));
}

// A controller that misbehaves from t = 1 s on: throws, or commands NaN.
class FaultyController final : public controller::Controller {
 public:
  FaultyController(std::shared_ptr<const controller::Controller> inner, bool throws)
      : inner_(std::move(inner)), throws_(throws) {}
  controller::ControllerType type() const override { return inner_->type(); }
  const controller::NavigationModel& model() const override { return inner_->model(); }
  controller::ControllerState initial_state() const override { return inner_->initial_state(); }
  std::unique_ptr<controller::ControllerScratch> make_scratch() const override { return inner_->make_scratch(); }
  void step(const controller::ControllerState& s, const controller::ControllerObservation& o,
            controller::ControllerState& next, controller::ControllerCommand& cmd,
            controller::ControllerScratch& scratch) const override {
    inner_->step(s, o, next, cmd, scratch);
    if (o.time_s < 1.0) return;
    if (throws_) throw std::runtime_error("the test controller gives up");
    cmd.u[0] = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::shared_ptr<const controller::Controller> inner_;
  bool throws_;
};

}  // namespace

TEST_CASE("barrier certificates: the swap keeps every pair at the safety radius in kinematic mode", "[baselines]") {
  const auto s = load_baseline("swap8.yaml", {"controller.type=barrier_certificate"});
  REQUIRE(s.controller.barrier_certificate.safety_radius_m == 0.2);
  const auto dir = test::fresh_dir("bc-swap8");
  const auto r = test::run(s, engine::RunMode::Kinematic, dir);
  REQUIRE(r.ok);
  const auto j = summary_of(dir);
  CHECK(j["controller"] == "barrier_certificate");
  CHECK(j["kinematic_integrator"] == "sampled");
  // The QP keeps P's 0.2 m apart at every tick; between ticks the unicycles' P's move on arcs,
  // which may cut the distance by a few millimetres (docs/baselines.md): tolerance 2 mm.
  CHECK(j["min_pair_distance_m"].get<double>() >= 0.2 - 2e-3);
  CHECK(j["safety_infeasible_ticks"] == 0);
  CHECK(j["safety_failed_ticks"] == 0);
  CHECK(j["converged"] == true);
  CHECK(j["active_constraints_mean"].get<double>() > 0.0);  // the crossing was contested
}

TEST_CASE("ORCA: the swap resolves without contacts in physics at zero noise", "[baselines][physics]") {
  const auto s = load_baseline("swap8.yaml", {"controller.type=orca"});
  const auto dir = test::fresh_dir("orca-swap8");
  const auto r = test::run(s, engine::RunMode::Physics, dir);
  REQUIRE(r.ok);
  const auto j = summary_of(dir);
  CHECK(j["controller"] == "orca");
  CHECK(j["contacts_robot_robot"] == 0);
  CHECK(j["contacts_robot_obstacle"] == 0);
  CHECK(j["converged"] == true);  // every robot at its antipode
  CHECK(j["min_pair_distance_m"].get<double>() > 0.19);
}

TEST_CASE("a controller that throws or returns NaN fails the run with a clear error and a complete folder",
          "[baselines][contract]") {
  const auto s = test::load("experiment2.yaml", {"timing.duration_s=3", "snapshots.times_s=[]"});
  for (const bool throws : {true, false}) {
    for (const auto mode : {engine::RunMode::Kinematic, engine::RunMode::Physics}) {
      INFO((throws ? "throws" : "NaN") << ", " << engine::to_string(mode));
      engine::ControllerSetup setup = engine::build_controller(s);
      setup.controller = std::make_shared<const FaultyController>(setup.controller, throws);
      auto scenario = s;
      // The continuous hybrid flow does not call step(): sample it so the faulty step runs.
      if (mode == engine::RunMode::Kinematic)
        scenario.kinematic.integrator = worlds::KinematicSettings::Integrator::Sampled;
      const auto dir = test::fresh_dir(std::string("faulty-") + (throws ? "throw" : "nan"));
      engine::RunSettings settings;
      settings.out_dir = dir;
      const auto r = engine::run_scenario(scenario, setup, mode, settings);
      CHECK_FALSE(r.ok);
      const auto j = summary_of(dir);
      CHECK(j["status"] == "failed");
      const std::string error = j["error"];
      CHECK_THAT(error, Catch::Contains(throws ? "the test controller gives up" : "non-finite velocity at t = 1"));
      CHECK(j["sim_time_s"].get<double>() == Approx(1.0).margin(0.04));
      CHECK(std::filesystem::exists(dir / "trajectory.csv"));
      CHECK(std::filesystem::exists(dir / "scenario.yaml"));
      CHECK_THAT(test::read_text(dir / "events.csv"), Catch::Contains(",failed,"));
      CHECK_THAT(test::read_text(dir / "trajectory.csv"), !Catch::Contains("nan"));
    }
  }
}

TEST_CASE("controller.type picks the controller, and every output names it", "[baselines]") {
  for (const char* type : {"hybrid", "barrier_certificate", "orca"}) {
    INFO(type);
    const auto s = load_baseline("ellipse4.yaml", {std::string("controller.type=") + type, "timing.duration_s=5"});
    const auto dir = test::fresh_dir(std::string("type-") + type);
    REQUIRE(test::run(s, engine::RunMode::Kinematic, dir).ok);
    CHECK(summary_of(dir)["controller"] == type);
    // scenario.yaml is the scenario with every default: it loads back to the same controller.
    const auto back = worlds::load_scenario_file((dir / "scenario.yaml").string());
    CHECK(controller::to_string(back.controller.type) == type);
  }
}
