#include "engine/simulation.hpp"

#include "engine/run.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hybridnav::engine {

namespace {

void check_finite(std::span<const double> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] is not finite");
    }
  }
}

}  // namespace

PhysicsSimulation::PhysicsSimulation(const worlds::Scenario& s, const ControllerSetup& setup,
                                     std::vector<RunEvent>& events, RunMetrics& metrics)
    : s_(s),
      n_(s.robots.size()),
      run_(s, setup, events, metrics),
      pending_state_(setup.controller->initial_state()),
      pending_cmd_(setup.controller->make_command()),
      pending_wheels_(n_) {}

void PhysicsSimulation::sense() {
  if (run_.finished()) return;
  run_.sense_tick();
}

std::span<const controller::WheelSpeeds> PhysicsSimulation::controller_wheel_speeds() {
  sense();
  if (run_.finished()) throw std::logic_error("the simulation has ended: no command after the final tick");
  pending_state_ = run_.controller_state();  // as in place: fields a controller leaves alone stay
  run_.decide(run_.measured_positions(), run_.measured_headings(), pending_state_, pending_cmd_);
  for (std::size_t i = 0; i < n_; ++i) {
    const auto& body = s_.robots[i].body;
    pending_wheels_[i] = controller::wheel_speeds(pending_cmd_.unicycle[i], body.wheel_radius_m, body.axle_length_m);
  }
  pending_ = true;
  return pending_wheels_;
}

std::span<const controller::WheelSpeeds> PhysicsSimulation::controller_wheel_speeds(std::span<const double> positions,
                                                                                    std::span<const double> headings) {
  if (positions.size() != 2 * n_ || headings.size() != n_) {
    throw std::invalid_argument("an observation of " + std::to_string(n_) + " robots needs " + std::to_string(2 * n_) +
                                " position values and " + std::to_string(n_) + " headings, got " +
                                std::to_string(positions.size()) + " and " + std::to_string(headings.size()));
  }
  check_finite(positions, "positions");
  check_finite(headings, "headings");
  sense();
  if (run_.finished()) throw std::logic_error("the simulation has ended: no command after the final tick");
  pending_state_ = run_.controller_state();
  run_.decide(positions, headings, pending_state_, pending_cmd_);
  for (std::size_t i = 0; i < n_; ++i) {
    const auto& body = s_.robots[i].body;
    pending_wheels_[i] = controller::wheel_speeds(pending_cmd_.unicycle[i], body.wheel_radius_m, body.axle_length_m);
  }
  pending_ = true;
  return pending_wheels_;
}

void PhysicsSimulation::step(std::span<const controller::WheelSpeeds> wheels) {
  if (wheels.size() != n_) {
    throw std::invalid_argument("wheel speeds for " + std::to_string(wheels.size()) + " robots, the scenario has " +
                                std::to_string(n_));
  }
  for (std::size_t i = 0; i < n_; ++i) {
    if (!std::isfinite(wheels[i].left_radps) || !std::isfinite(wheels[i].right_radps)) {
      throw std::invalid_argument("the wheel speeds of robot " + std::to_string(i + 1) + " are not finite (" +
                                  std::to_string(wheels[i].left_radps) + ", " + std::to_string(wheels[i].right_radps) +
                                  " rad/s)");
    }
  }
  sense();
  if (run_.finished()) throw std::logic_error("the simulation has ended at t = " + format_number(run_.time_s()) + " s");
  if (pending_) run_.adopt_decision(pending_state_, pending_cmd_);
  pending_ = false;
  run_.advance(wheels);
  run_.sense_tick();
}

void PhysicsSimulation::step_controller() {
  sense();
  if (run_.finished()) return;
  step(controller_wheel_speeds());
}

std::vector<controller::WheelSpeeds> PhysicsSimulation::unicycle_wheel_speeds(
    std::span<const controller::UnicycleCommand> commands) const {
  if (commands.size() != n_) {
    throw std::invalid_argument("unicycle commands for " + std::to_string(commands.size()) + " robots, the scenario has " +
                                std::to_string(n_));
  }
  std::vector<controller::WheelSpeeds> w(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    if (!std::isfinite(commands[i].v_mps) || !std::isfinite(commands[i].omega_radps)) {
      throw std::invalid_argument("the (v, omega) of robot " + std::to_string(i + 1) + " is not finite");
    }
    const auto& body = s_.robots[i].body;
    w[i] = controller::wheel_speeds(commands[i], body.wheel_radius_m, body.axle_length_m);
  }
  return w;
}

std::vector<controller::WheelSpeeds> PhysicsSimulation::single_integrator_wheel_speeds(std::span<const double> u) {
  if (u.size() != 2 * n_) {
    throw std::invalid_argument("velocities of " + std::to_string(u.size() / 2) + " points (" + std::to_string(u.size()) +
                                " values), the scenario has " + std::to_string(n_) + " robots");
  }
  check_finite(u, "velocities");
  sense();
  std::vector<controller::UnicycleCommand> c(n_);
  const auto theta = run_.measured_headings();
  for (std::size_t i = 0; i < n_; ++i) {
    c[i] = controller::feedback_linearize(u[2 * i], u[2 * i + 1], theta[i], s_.robots[i].lookahead_m);
  }
  return unicycle_wheel_speeds(c);
}

SimulationSession::SimulationSession(worlds::Scenario scenario, ControllerSetup setup)
    : scenario_(std::move(scenario)), setup_(std::move(setup)) {
  reset();
}

void SimulationSession::reset() {
  log_.reset();
  sim_.reset();
  csv_.reset();
  metrics_.reset();
  error_.clear();
  series_ = RunSeries{};
  events_ = initial_run_events(scenario_, setup_);
  metrics_ = std::make_unique<RunMetrics>(scenario_, *setup_.model);
  metrics_->record_series(&series_);
  csv_ = std::make_unique<CsvWriter>(std::filesystem::path(), physics_trajectory_columns(), &trajectory_);
  sim_ = std::make_unique<PhysicsSimulation>(scenario_, setup_, events_, *metrics_);
  log_ = std::make_unique<PhysicsTrajectoryLog>(scenario_, sim_->run().tick_count(), *csv_);
  sim_->run().add_observer(log_.get());
  start_ = std::chrono::steady_clock::now();
}

template <class F>
auto SimulationSession::guarded(F&& f) -> decltype(f()) {
  if (failed()) throw std::logic_error("the simulation failed earlier: " + error_);
  try {
    return f();
  } catch (const RunAborted& e) {
    error_ = e.what();
    throw;
  }
}

void SimulationSession::step(std::span<const controller::WheelSpeeds> wheels) {
  guarded([&] { sim_->step(wheels); });
}

std::span<const controller::WheelSpeeds> SimulationSession::controller_wheel_speeds() {
  return guarded([&] { return sim_->controller_wheel_speeds(); });
}

std::span<const controller::WheelSpeeds> SimulationSession::controller_wheel_speeds(std::span<const double> positions,
                                                                                    std::span<const double> headings) {
  return guarded([&] { return sim_->controller_wheel_speeds(positions, headings); });
}

RunSummary SimulationSession::summary() const {
  RunSummary summary;
  const double sim_time = failed() ? metrics_->last_t() : sim_->run().time_s();
  if (!failed()) sim_->run().write_summary(summary);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  finish_run_summary(summary, scenario_, setup_, RunMode::Physics, *metrics_, error_, sim_time, wall,
                     scenario_.source_file);
  return summary;
}

std::vector<RunEvent> SimulationSession::events() const {
  std::vector<RunEvent> events = events_;
  finish_run_events(events, scenario_, *metrics_, error_, failed() ? metrics_->last_t() : sim_->run().time_s());
  return events;
}

}  // namespace hybridnav::engine
