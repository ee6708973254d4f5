#pragma once
// One control tick of the hybrid navigation controller, as a function:
// (model, state, observation) -> (next state, command). The hybrid parameter k is in the state.

#include "controller/hybrid_jump.hpp"
#include "controller/navigation_field.hpp"
#include "controller/unicycle.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// The controller's state: k and the jump bookkeeping.
struct ControllerState {
  std::vector<double> k;  ///< (gamma1, gamma2, chi_1, ..., chi_h)
  double last_jump_time_s{-std::numeric_limits<double>::infinity()};
  std::uint64_t jump_count{0};
};

/// The state at t = 0: k = k(0), no jumps yet.
ControllerState initial_controller_state(const NavigationModel& model);

/// What the controller reads each tick (measured, possibly noisy).
struct ControllerObservation {
  double time_s{0.0};
  std::span<const double> positions;  ///< P of each robot, (x1, y1, ..., xN, yN) (m, world frame)
  std::span<const double> headings;   ///< theta of each robot (rad)
};

/// How the unicycle commands are scaled to the actuator limits (Section 5).
struct CommandScaling {
  bool speed_up{false};  ///< false: F <= 1 (as printed); true: F may exceed 1 (to the limit)
  double fraction{0.5};  ///< s: the limits used are s vmax_i and s wmax_i (the paper's 1/2)
};

/// What one tick produces. Buffers are sized once (make_command) and reused.
struct ControllerCommand {
  std::vector<double> u;                  ///< velocity of each P after scaling (m/s, world frame)
  std::vector<UnicycleCommand> unicycle;  ///< (v_i, w_i) after scaling
  double log_scale{0.0};                  ///< log F: the factor applied to f(x, k)
  bool jumped{false};
  bool xi_empty{false};
  std::vector<double> k_before;  ///< k before the jump (when jumped)
  FieldEvaluation field;         ///< the evaluation with the k that flows
  double max_speed_mps{0.0};     ///< the fastest robot's commanded speed of P
  bool stalled{false};           ///< see is_stalled
};

/// A command with buffers sized for model.
ControllerCommand make_command(const NavigationModel& model);

/// Scratch space for controller_step.
struct ControllerWorkspace {
  explicit ControllerWorkspace(const NavigationModel& model) : field(model) {}
  FieldWorkspace field;
};

/// One tick: jump if (x, k) is in D (after the dwell time), then f(x, k), (26) and the uniform
/// scaling. next may be the same object as state. Allocates nothing when next and command were
/// made for this model.
void controller_step(const NavigationModel& model, const CommandScaling& scaling, const ControllerState& state,
                     const ControllerObservation& observation, ControllerState& next, ControllerCommand& command,
                     ControllerWorkspace& workspace);

/// (26) and the uniform scaling for an evaluated field: fills command.u, command.unicycle,
/// command.log_scale and command.max_speed_mps from f_hat = f / exp(eval.f_log_scale).
void scale_to_unicycle(const NavigationModel& model, const CommandScaling& scaling, const FieldEvaluation& eval,
                       std::span<const double> f_hat, std::span<const double> headings, ControllerCommand& command);

/// Speeds below this count as stopped (m/s): 0.1 mm/s.
inline constexpr double kStallSpeed_mps = 1e-4;

/// The robots have stopped although the task asks them to move: the fastest speed is below
/// kStallSpeed_mps while V > 1e-6 (not at the target set) or a patrol along g is requested
/// (some chi nonzero). Typically gamma1 b^2 -> 0 freezing the field (NOTES.md).
bool is_stalled(const NavigationModel& model, const FieldEvaluation& eval, std::span<const double> k,
                double max_speed_mps);

/// The jump decision at the initial state alone (D is closed: a state can start in it).
bool starts_in_jump_set(const NavigationModel& model, std::span<const double> x0, ControllerWorkspace& workspace);

}  // namespace hybridnav::controller
