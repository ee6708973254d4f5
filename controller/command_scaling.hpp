#pragma once
// From a velocity of every point P to unicycle commands: feedback linearization (26) and the
// uniform scaling of Section 5, one factor for all robots so that the paths are kept.

#include "controller/controller.hpp"
#include "controller/navigation_model.hpp"

#include <limits>
#include <span>

namespace hybridnav::controller {

/// How the unicycle commands are scaled to the actuator limits (Section 5).
struct CommandScaling {
  bool speed_up{false};  ///< false: F <= 1 (as printed); true: F may exceed 1 (to the limit)
  double fraction{0.5};  ///< s: the limits used are s vmax_i and s wmax_i (the paper's 1/2)
  /// With speed_up: F is also at most exp(eval.speed_up_cap) times the field's own speed, so the
  /// barrier's slowdown of the robots still arriving is undone and the commands decay once all have
  /// arrived (velocity_scaling: barrier_bounded; b per group only).
  bool barrier_bounded{false};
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

/// The log_cap of scaling for an evaluated field: eval.speed_up_cap for barrier_bounded, else inf.
inline double speed_up_cap(const CommandScaling& scaling, const FieldEvaluation& eval) {
  return scaling.barrier_bounded ? eval.speed_up_cap : std::numeric_limits<double>::infinity();
}

/// scale_velocities for an evaluated field: f_hat = f / exp(eval.f_log_scale).
inline void scale_to_unicycle(const NavigationModel& model, const CommandScaling& scaling, const FieldEvaluation& eval,
                              std::span<const double> f_hat, std::span<const double> headings,
                              ControllerCommand& command) {
  scale_velocities(model, scaling, eval.f_log_scale, f_hat, headings, command, speed_up_cap(scaling, eval));
}

}  // namespace hybridnav::controller
