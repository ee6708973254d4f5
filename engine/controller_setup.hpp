#pragma once
// From a scenario to a ready controller: the navigation problem, Algorithm 1's design (checked
// exactly), the compiled model and the feasibility diagnostics. Errors name the scenario's
// file:line:col and key path.

#include "controller/algorithm1.hpp"
#include "controller/auto_tuning.hpp"
#include "controller/controller.hpp"
#include "controller/controller_step.hpp"
#include "controller/feasibility.hpp"
#include "controller/navigation_model.hpp"
#include "worlds/scenario.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hybridnav::engine {

/// A scenario turned into its controller.
struct ControllerSetup {
  controller::NavigationProblem problem;
  controller::Design design;
  std::shared_ptr<const controller::NavigationModel> model;  ///< compiled once; shared by the controller
  controller::CommandScaling scaling;
  controller::FeasibilityReport feasibility;
  bool starts_in_jump_set{false};                            ///< the jump condition already holds at t = 0
  std::optional<controller::TuningResult> tuning;            ///< controller.tuning: auto (or suggest_tuning)
  std::shared_ptr<const controller::Controller> controller;  ///< the one controller.type picks
};

/// Control periods in the default margin of the local barrier: two robots closing at v_max each
/// for this many periods T, 2 v_max (15 T).
inline constexpr double kLocalBarrierReactionTicks = 15.0;

/// The local barrier's margin (m): controller.local_barrier.margin_m, or 2 v_max x 15 T (= 30 v_max T)
/// with the largest speed limit v_max and the control period T (0.198 m for GRITSbots: 0.2 m/s, 33 ms).
double local_barrier_margin_m(const worlds::Scenario& scenario);

/// The navigation problem of a scenario (targets ordered robot by robot, then formation).
controller::NavigationProblem make_navigation_problem(const worlds::Scenario& scenario);

/// Builds and checks everything. Throws worlds::ScenarioError listing every error (identity
/// failures with their residuals, infeasible targets, initial collisions, ...).
ControllerSetup build_controller(const worlds::Scenario& scenario);

/// Builds like build_controller, and derives the hybrid parameters as controller.tuning: auto
/// does whatever the scenario says (hybridnav design --suggest).
ControllerSetup build_controller(const worlds::Scenario& scenario, bool force_auto_tuning);

/// The controller that scenario.controller.type picks, on the compiled model.
std::shared_ptr<const controller::Controller> make_controller(const worlds::Scenario& scenario,
                                                              std::shared_ptr<const controller::NavigationModel> model,
                                                              const controller::CommandScaling& scaling);

/// P positions (x1, y1, ..., xN, yN) and headings of the scenario's initial poses.
std::vector<double> initial_positions(const worlds::Scenario& scenario);
std::vector<double> initial_headings(const worlds::Scenario& scenario);

}  // namespace hybridnav::engine
