#pragma once
// From a velocity of every point P to unicycle commands: feedback linearization (26) and the
// uniform scaling of Section 5, one factor for all robots so that the paths are kept.

#include "controller/controller.hpp"
#include "controller/navigation_model.hpp"

#include <cmath>
#include <limits>
#include <span>

namespace hybridnav::controller {

/// The rate of velocity_scaling rate_bounded (1/s): the barrier certificates' default task gain.
inline constexpr double kRateBoundPerS = 1.0;

/// How the unicycle commands are scaled to the actuator limits (Section 5).
struct CommandScaling {
  bool speed_up{false};  ///< false: F <= 1 (as printed); true: F may exceed 1 (to the limit)
  double fraction{0.5};  ///< s: the limits used are s vmax_i and s wmax_i (the paper's 1/2)
  /// With speed_up: F is also at most exp(eval.speed_up_cap) times the field's own speed, so the
  /// barrier's slowdown of the robots still arriving is undone and the commands decay once all have
  /// arrived (velocity_scaling: barrier_bounded; b per group only).
  bool barrier_bounded{false};
  /// With speed_up: F is also at most what makes V decay at 2 x this rate, -F l <= 2 rate V, so that
  /// near the targets the distance decays at most at this rate (1/s; velocity_scaling: rate_bounded).
  /// 0: no such bound.
  double rate_bound_per_s{0.0};
};

/// (26) and the uniform scaling of a velocity given as exp(log_scale) * u_hat (m/s, world frame):
/// fills command.u, command.unicycle, command.log_scale (log F) and command.max_speed_mps.
/// With scaling.speed_up, log_cap bounds log F - log_scale (inf: to the limit).
void scale_velocities(const NavigationModel& model, const CommandScaling& scaling, double log_scale,
                      std::span<const double> u_hat, std::span<const double> headings, ControllerCommand& command,
                      double log_cap = std::numeric_limits<double>::infinity());

/// The uniform scaling of ideal points (no heading, no turn rate): u = G f_hat with one factor G for
/// all robots, so that no P is faster than scaling.fraction x its v_max_mps (and G <= exp(log_scale),
/// the unscaled f, unless scaling.speed_up). u in m/s, world frame; returns the largest speed of P.
double scale_point_velocities(const NavigationModel& model, const CommandScaling& scaling, double log_scale,
                              std::span<const double> f_hat, std::span<double> u,
                              double log_cap = std::numeric_limits<double>::infinity());

/// The log_cap of scaling for an evaluated field: eval.speed_up_cap for barrier_bounded; for
/// rate_bound_per_s > 0, log(2 rate) - eval.log_v_decay_rate, at least 0 (0 where l >= 0); else inf.
inline double speed_up_cap(const CommandScaling& scaling, const FieldEvaluation& eval) {
  double cap = scaling.barrier_bounded ? eval.speed_up_cap : std::numeric_limits<double>::infinity();
  if (scaling.rate_bound_per_s > 0.0) {
    const double rate = std::log(2.0 * scaling.rate_bound_per_s) - eval.log_v_decay_rate;
    cap = std::min(cap, std::isnan(rate) ? 0.0 : std::max(rate, 0.0));
  }
  return cap;
}

/// scale_velocities for an evaluated field: f_hat = f / exp(eval.f_log_scale).
inline void scale_to_unicycle(const NavigationModel& model, const CommandScaling& scaling, const FieldEvaluation& eval,
                              std::span<const double> f_hat, std::span<const double> headings,
                              ControllerCommand& command) {
  scale_velocities(model, scaling, eval.f_log_scale, f_hat, headings, command, speed_up_cap(scaling, eval));
}

}  // namespace hybridnav::controller
