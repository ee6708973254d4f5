#include "engine/pending_decision.hpp"

#include <stdexcept>
#include <utility>

namespace hybridnav::engine {

PendingDecision::PendingDecision(const worlds::Scenario& s, const controller::Controller& controller)
    : s_(s), state_(controller.initial_state()), cmd_(controller.make_command()), wheels_(s.robots.size()) {}

std::span<const controller::WheelSpeeds> PendingDecision::decide(SteppedRun& run, std::span<const double> positions,
                                                                 std::span<const double> headings,
                                                                 const controller::ControllerCommand& base) {
  if (run.finished()) throw std::logic_error("the simulation has ended: no command after the final tick");
  controller::ControllerState next = run.controller_state();
  controller::ControllerCommand cmd = base;
  run.decide(positions, headings, next, cmd);
  std::swap(state_, next);
  std::swap(cmd_, cmd);
  unicycle_to_wheel_speeds(s_, cmd_.unicycle, wheels_);
  pending_ = true;
  return wheels_;
}

bool PendingDecision::adopt(SteppedRun& run) {
  if (!pending_) return false;
  run.adopt_decision(state_, cmd_);
  return true;
}

void unicycle_to_wheel_speeds(const worlds::Scenario& s, std::span<const controller::UnicycleCommand> commands,
                              std::span<controller::WheelSpeeds> wheels) {
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const auto& body = s.robots[i].body;
    wheels[i] = controller::wheel_speeds(commands[i], body.wheel_radius_m, body.axle_length_m);
  }
}

}  // namespace hybridnav::engine
