#pragma once
// The one interface every controller implements: a const model whose step is a function
// (state, observation) -> (next state, command). The loops (kinematic, physics) run any controller
// through it; sensing, noise, saturation, metrics and logs stay theirs.

#include "controller/navigation_field.hpp"
#include "controller/navigation_model.hpp"
#include "controller/unicycle.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace hybridnav::controller {

/// The controllers a scenario can pick (controller.type).
enum class ControllerType {
  Hybrid,              ///< the paper's hybrid navigation controller
  BarrierCertificate,  ///< the Robotarium's single-integrator barrier certificates (a QP per tick)
  Orca,                ///< optimal reciprocal collision avoidance (an LP per robot per tick)
  External,            ///< commanded from outside (Python); the built-in one stands still
};

/// "hybrid", "barrier_certificate", "orca" or "external".
/// The scenario names of the controller types, indexed by ControllerType (read and written by worlds/).
inline constexpr std::string_view kControllerTypeNames[] = {"hybrid", "barrier_certificate", "orca", "external"};

std::string_view to_string(ControllerType type);

/// A controller's state. Copyable; the loop owns it. Fields a controller does not use stay empty.
struct ControllerState {
  std::vector<double> k;  ///< hybrid: (gamma1, gamma2, chi_1, ..., chi_h)
  double last_jump_time_s{-std::numeric_limits<double>::infinity()};
  std::uint64_t jump_count{0};
  std::vector<double> velocity;  ///< ORCA: each P's velocity commanded last tick (m/s, world frame)
};

/// What the controller reads each tick (measured, possibly noisy).
struct ControllerObservation {
  double time_s{0.0};
  std::span<const double> positions;  ///< P of each robot, (x1, y1, ..., xN, yN) (m, world frame)
  std::span<const double> headings;   ///< theta of each robot (rad)
};

/// How a safety filter (barrier-certificate QP, ORCA LPs) ended at one tick.
enum class SafetyStatus {
  NotUsed,     ///< the controller has none (hybrid)
  Solved,      ///< optimal
  Fallback,    ///< ORCA: some robot's 2-D LP was infeasible; the 3-D fallback LP chose its velocity
  Infeasible,  ///< barrier QP: no velocity satisfies the constraints; its last iterate, inside the speed limit, is used
  Failed,      ///< the solver failed (iteration limit, non-finite data, inaccurate); its finite output is used
};

/// "not_used", "solved", "fallback", "infeasible" or "failed".
std::string_view to_string(SafetyStatus status);

/// What one tick produces. Buffers are sized once (Controller::make_command) and reused.
struct ControllerCommand {
  std::vector<double> u;                  ///< velocity of each P after scaling (m/s, world frame)
  std::vector<UnicycleCommand> unicycle;  ///< (v_i, w_i) after scaling
  double log_scale{0.0};                  ///< log F: the factor applied to the velocity before (26)
  bool jumped{false};                     ///< hybrid: k jumped this tick
  bool xi_empty{false};                   ///< hybrid: ... and Xi was empty
  std::vector<double> k_before;           ///< hybrid: k before the jump (when jumped)
  FieldEvaluation field;                  ///< the field at the observation (the k that flows; k(0) for baselines)
  double max_speed_mps{0.0};              ///< the fastest robot's commanded speed of P
  bool stalled{false};                    ///< see is_stalled
  SafetyStatus safety{SafetyStatus::NotUsed};
  std::size_t active_constraints{0};   ///< barrier QP: active rows; ORCA: robots whose LP bound the velocity
  std::size_t fallback_robots{0};      ///< ORCA: robots decided by the 3-D fallback LP
  std::uint32_t solver_iterations{0};  ///< barrier QP: active-set iterations
};

/// Scratch space a controller needs during a tick; made by the controller, reused every tick.
class ControllerScratch {
 public:
  virtual ~ControllerScratch() = default;
};

/// A controller: built once from a scenario, never changed; step is a pure function of its inputs
/// (scratch holds no information between ticks). step allocates nothing when next, command and
/// scratch were made by this controller.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControllerType type() const = 0;
  /// The scenario's compiled model: targets, Algorithm 1's fields, obstacles, radii, limits.
  virtual const NavigationModel& model() const = 0;
  /// The state at t = 0.
  virtual ControllerState initial_state() const = 0;
  /// A command with buffers sized for this controller.
  virtual ControllerCommand make_command() const;
  virtual std::unique_ptr<ControllerScratch> make_scratch() const = 0;
  /// One tick at observation: writes next (may be the same object as state) and command.
  virtual void step(const ControllerState& state, const ControllerObservation& observation, ControllerState& next,
                    ControllerCommand& command, ControllerScratch& scratch) const = 0;
};

}  // namespace hybridnav::controller
