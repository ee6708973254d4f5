#pragma once
// controller.tuning: auto. The hybrid controller's parameters (the boxes A of gamma1, gamma2 and
// chi, k(0), Pi's targets, b_min, mu, the chi mode) derived from the scenario's own scales: the
// target polynomials' gradients and f_b at the start, the barrier at the start and on sampled
// points of V, the speed limits; then checked by a short sampled kinematic run of the points P.
// docs/controller.md, "Parameters from the scenario".

#include "controller/command_scaling.hpp"
#include "controller/feasibility.hpp"
#include "controller/navigation_model.hpp"

#include <span>
#include <string>
#include <vector>

namespace hybridnav::controller {

/// The scales the derivation needs besides the model.
struct TuningInputs {
  double patrol_speed_mps{0.1};    ///< speed along g on V: speed_fraction * the smallest v_max
  double control_period_s{0.033};  ///< the check run's tick
  double check_duration_s{20.0};   ///< length of the check run (simulated s)
  bool chi_given{false};           ///< the scenario wrote controller.chi: keep its signs and zeros
  /// Local barrier: -1 tries b of the whole team and b per robot group and keeps the better
  /// check; 0 or 1 takes the one (1: per group).
  int grouped_barrier{-1};
  bool arrival_distance_given{false};  ///< the scenario wrote controller.chi_arrival_distance_m
  bool slide_given{false};             ///< the scenario wrote controller.local_barrier.slide_kappa
};

/// The outcome of the short check run.
struct TuningCheck {
  double duration_s{0.0};
  double V_start{0.0};
  double V_end{0.0};
  std::size_t jumps{0};
  std::size_t xi_empty{0};
  std::size_t collisions{0};   ///< factor sign changes
  double stopped_s{0.0};       ///< longest stretch with every robot below 1 mm/s while it should move
  double mean_speed_mps{0.0};  ///< the fastest robot's speed, averaged over the ticks with V < 1e-4 (at least 10), else
                               ///< over the last half
  bool passed{false};
  std::string summary;  ///< one line
};

/// The derived settings and why.
struct TuningResult {
  std::vector<ParameterRange> k_ranges;  ///< gamma1, gamma2, chi_1..chi_h
  ChiScaling chi_scaling{ChiScaling::Constant};
  double mu{0.01};
  double log_b_min{0.0};
  bool grouped_barrier{false};          ///< local barrier: each robot group moves with its own b_G
  double chi_arrival_distance_m{0.05};  ///< d0 of arrive_then_patrol (m)
  double slide{0.0};                    ///< local barrier: kappa of the slide along the idle columns of g
  std::vector<std::string> reasons;     ///< one line per derived value
  std::vector<TuningCheck> checks;      ///< every check run, the last one decides
};

/// Derives the parameters for model at x0 (report: its feasibility samples), runs the check,
/// and widens the boxes / lowers b_min while the check fails on an empty Xi (at most 3 rounds).
TuningResult auto_tune(const NavigationModel& model, const FeasibilityReport& report, std::span<const double> x0,
                       const CommandScaling& scaling, const TuningInputs& inputs);

/// The model with the tuning's parameters (k ranges, chi scaling, mu, b_min, grouped barrier); the
/// given model is not changed.
NavigationModel tuned_model(const NavigationModel& model, const TuningResult& result);

/// The short check: controller_step at the control period with the points P moving exactly as
/// commanded (zero-order hold), from x0 for the given duration.
TuningCheck check_run(const NavigationModel& model, const CommandScaling& scaling, std::span<const double> x0,
                      double period_s, double duration_s);

}  // namespace hybridnav::controller
