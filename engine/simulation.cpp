#include "engine/simulation.hpp"

#include "controller/unicycle.hpp"
#include "engine/run_record.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hybridnav::engine {

namespace {

// Robots are numbered from 1 in every message (as in the scenario file); per_robot values per robot:
// 2 (x, y) or 1.
void check_finite(std::span<const double> values, const char* what, std::size_t per_robot) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      const std::string robot = "robot " + std::to_string(i / per_robot + 1);
      throw std::invalid_argument(std::string(what) + " of " + robot +
                                  (per_robot == 2 ? (i % 2 == 0 ? " (x)" : " (y)") : std::string()) + " is not finite");
    }
  }
}

void check_wheels(std::span<const controller::WheelSpeeds> wheels, std::size_t n) {
  if (wheels.size() != n) {
    throw std::invalid_argument("wheel speeds for " + std::to_string(wheels.size()) + " robots, the scenario has " +
                                std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(wheels[i].left_radps) || !std::isfinite(wheels[i].right_radps)) {
      throw std::invalid_argument("the wheel speeds of robot " + std::to_string(i + 1) + " are not finite (" +
                                  std::to_string(wheels[i].left_radps) + ", " + std::to_string(wheels[i].right_radps) +
                                  " rad/s)");
    }
  }
}

void check_unicycle(std::span<const controller::UnicycleCommand> commands, std::size_t n) {
  if (commands.size() != n) {
    throw std::invalid_argument("unicycle commands for " + std::to_string(commands.size()) +
                                " robots, the scenario has " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(commands[i].v_mps) || !std::isfinite(commands[i].omega_radps)) {
      throw std::invalid_argument("the (v, omega) of robot " + std::to_string(i + 1) + " is not finite");
    }
  }
}

void check_velocities(std::span<const double> u, std::size_t n) {
  if (u.size() != 2 * n) {
    throw std::invalid_argument("velocities of " + std::to_string(u.size() / 2) + " points (" +
                                std::to_string(u.size()) + " values), the scenario has " + std::to_string(n) +
                                " robots");
  }
  check_finite(u, "the velocity", 2);
}

// Whether two arrays hold the same doubles (bit for bit, as the controller would see them).
bool same_values(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

void check_observation(std::span<const double> positions, std::span<const double> headings, std::size_t n) {
  if (positions.size() != 2 * n || headings.size() != n) {
    throw std::invalid_argument("an observation of " + std::to_string(n) + " robots needs " + std::to_string(2 * n) +
                                " position values and " + std::to_string(n) + " headings, got " +
                                std::to_string(positions.size()) + " and " + std::to_string(headings.size()));
  }
  check_finite(positions, "the position", 2);
  check_finite(headings, "the heading", 1);
}

}  // namespace

PhysicsRunStepper::PhysicsRunStepper(const worlds::Scenario& s, const ControllerSetup& setup,
                                     std::vector<RunEvent>& events, RunMetrics& metrics)
    : s_(s), n_(s.robots.size()), run_(s, setup, events, metrics), pending_(s, *setup.controller) {}

void PhysicsRunStepper::sense() {
  if (run_.finished()) return;
  run_.sense_tick();
}

std::span<const controller::WheelSpeeds> PhysicsRunStepper::controller_wheel_speeds() {
  sense();
  return pending_.decide(run_, run_.measured_positions(), run_.measured_headings(), pending_.command());
}

std::span<const controller::WheelSpeeds> PhysicsRunStepper::controller_wheel_speeds(std::span<const double> positions,
                                                                                    std::span<const double> headings) {
  check_observation(positions, headings, n_);
  sense();
  return pending_.decide(run_, positions, headings, pending_.command());
}

void PhysicsRunStepper::step(std::span<const controller::WheelSpeeds> wheels) {
  check_wheels(wheels, n_);
  sense();
  if (run_.finished())
    throw std::logic_error("the simulation has ended at t = " + common::run_file_number(run_.time_s()) + " s");
  pending_.adopt(run_);
  pending_.clear();
  run_.advance(wheels);
  run_.sense_tick();
}

void PhysicsRunStepper::step_controller() {
  sense();
  if (run_.finished()) return;
  step(controller_wheel_speeds());
}

std::vector<controller::WheelSpeeds> PhysicsRunStepper::unicycle_wheel_speeds(
    std::span<const controller::UnicycleCommand> commands) const {
  check_unicycle(commands, n_);
  std::vector<controller::WheelSpeeds> w(n_);
  unicycle_to_wheel_speeds(s_, commands, w);
  return w;
}

std::vector<controller::WheelSpeeds> PhysicsRunStepper::single_integrator_wheel_speeds(std::span<const double> u) {
  check_velocities(u, n_);
  sense();
  std::vector<controller::UnicycleCommand> c(n_);
  const auto theta = run_.measured_headings();
  for (std::size_t i = 0; i < n_; ++i) {
    c[i] = controller::feedback_linearize(u[2 * i], u[2 * i + 1], theta[i], s_.robots[i].lookahead_m);
  }
  return unicycle_wheel_speeds(c);
}

KinematicRunStepper::KinematicRunStepper(const worlds::Scenario& s, const ControllerSetup& setup, CsvWriter& trajectory,
                                         std::vector<RunEvent>& events, RunMetrics& metrics)
    : s_(s), n_(s.robots.size()), run_(s, setup, trajectory, events, metrics), pending_(s, *setup.controller) {}

void KinematicRunStepper::sense() {
  if (run_.finished()) return;
  run_.sense_tick();
}

std::span<const controller::WheelSpeeds> KinematicRunStepper::controller_wheel_speeds() {
  sense();
  return pending_.decide(run_, run_.observed_positions(), run_.observed_headings(), run_.command());
}

std::span<const controller::WheelSpeeds> KinematicRunStepper::controller_wheel_speeds(
    std::span<const double> positions, std::span<const double> headings) {
  check_observation(positions, headings, n_);
  sense();
  return pending_.decide(run_, positions, headings, run_.command());
}

bool KinematicRunStepper::begin_step() {
  sense();
  if (run_.finished())
    throw std::logic_error("the simulation has ended at t = " + common::run_file_number(run_.time_s()) + " s");
  return pending_.adopt(run_);
}

void KinematicRunStepper::step(std::span<const controller::WheelSpeeds> wheels) {
  check_wheels(wheels, n_);
  const bool decided = begin_step();
  const auto decided_wheels = pending_.wheels();  // adopting swaps the command, not these wheels
  for (std::size_t i = 0; i < n_; ++i) {
    if (decided && wheels[i].left_radps == decided_wheels[i].left_radps &&
        wheels[i].right_radps == decided_wheels[i].right_radps) {
      continue;
    }
    const auto& body = s_.robots[i].body;
    run_.set_unicycle_command(i, controller::from_wheel_speeds(wheels[i], body.wheel_radius_m, body.axle_length_m));
  }
  pending_.clear();
  run_.advance();
  run_.sense_tick();
}

void KinematicRunStepper::step_unicycle(std::span<const controller::UnicycleCommand> commands) {
  check_unicycle(commands, n_);
  begin_step();
  for (std::size_t i = 0; i < n_; ++i) run_.set_unicycle_command(i, commands[i]);
  pending_.clear();
  run_.advance();
  run_.sense_tick();
}

void KinematicRunStepper::step_single_integrator(std::span<const double> u) {
  check_velocities(u, n_);
  begin_step();
  for (std::size_t i = 0; i < n_; ++i) run_.set_velocity_command(i, u[2 * i], u[2 * i + 1]);
  pending_.clear();
  run_.advance();
  run_.sense_tick();
}

void KinematicRunStepper::step_controller() {
  sense();
  if (run_.finished()) return;
  step(controller_wheel_speeds());
}

RunSession::RunSession(worlds::Scenario scenario, ControllerSetup setup, RunMode mode)
    : scenario_(std::move(scenario)), setup_(std::move(setup)), mode_(mode) {
  if (mode_ == RunMode::Kinematic) {
    integrator_replaced_ = !kinematic_loop_is_sampled(scenario_, setup_);
    if (scenario_.kinematic.integrator != worlds::KinematicSettings::Integrator::Robotarium) {
      scenario_.kinematic.integrator = worlds::KinematicSettings::Integrator::Sampled;
    }
  }
  reset();
}

void RunSession::reset() {
  physics_series_.reset();
  series_log_.reset();
  timeseries_.clear();
  kin_.reset();
  log_.reset();
  sim_.reset();
  csv_.reset();
  metrics_.reset();
  error_.clear();
  series_ = RunSeries{};
  events_ = initial_run_events(scenario_, setup_);
  metrics_ = std::make_unique<RunMetrics>(scenario_, *setup_.model);
  metrics_->record_series(&series_);
  if (mode_ == RunMode::Kinematic) {
    csv_ = std::make_unique<CsvWriter>(std::filesystem::path(), kinematic_trajectory_columns(), &trajectory_);
    kin_ = std::make_unique<KinematicRunStepper>(scenario_, setup_, *csv_, events_, *metrics_);
    series_log_ = std::make_unique<TimeSeriesLog>(scenario_, *setup_.controller, mode_, timeseries_);
    kin_->run().set_time_series(series_log_.get());
  } else {
    csv_ = std::make_unique<CsvWriter>(std::filesystem::path(), physics_trajectory_columns(), &trajectory_);
    sim_ = std::make_unique<PhysicsRunStepper>(scenario_, setup_, events_, *metrics_);
    log_ = std::make_unique<PhysicsTrajectoryLog>(*csv_);
    sim_->run().add_observer(log_.get());
    // timeseries.csv's rows (the estimation's columns included) through the run's own observer.
    series_log_ = std::make_unique<TimeSeriesLog>(scenario_, *setup_.controller, mode_, timeseries_);
    physics_series_ = std::make_unique<PhysicsTimeSeriesLog>(*metrics_, *series_log_, sim_->run().estimation());
    sim_->run().add_observer(physics_series_.get());
  }
  for (RunObserver* o : observers_) stepped_run().add_observer(o);
  sensors_ = std::make_unique<RobotSensors>(scenario_);
  if (kin_)
    sensors_->start(axle_poses());
  else
    sensors_->start(sim_->run().world());
  start_ = std::chrono::steady_clock::now();
}

std::vector<double> RunSession::axle_poses() const {
  const auto th = kin_->run().headings();
  std::vector<double> poses;
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    double x = 0.0, y = 0.0;
    kin_->run().axle_position(i, x, y);
    poses.insert(poses.end(), {x, y, th[i]});
  }
  return poses;
}

void RunSession::update_sensors() {
  const double period = scenario_.timing.control_period_s;
  if (kin_)
    sensors_->update(axle_poses(), period);
  else
    sensors_->update(sim_->run().world(), period);
}

std::span<const double> RunSession::distances() {
  return kin_ ? sensors_->distances() : sensors_->distances(sim_->run().world());
}

template <class F>
auto RunSession::guarded(F&& f) -> decltype(f()) {
  if (failed()) throw RunAborted("the simulation failed earlier (" + error_ + "); call reset() to start again");
  try {
    return f();
  } catch (const RunAborted& e) {
    error_ = e.what();
    throw;
  } catch (const std::logic_error&) {
    throw;  // a refused argument or a finished run: checked before anything changed
  } catch (const std::exception& e) {
    error_ = e.what();  // anything else stopped a step half-way (e.g. a non-finite number to log)
    throw RunAborted(error_);
  }
}

PhysicsRunStepper& RunSession::simulation() {
  if (!sim_) throw std::logic_error("not a physics simulation");
  return *sim_;
}

const PhysicsRunStepper& RunSession::simulation() const {
  if (!sim_) throw std::logic_error("not a physics simulation");
  return *sim_;
}

KinematicRunStepper& RunSession::kinematic() {
  if (!kin_) throw std::logic_error("not a kinematic simulation");
  return *kin_;
}

const KinematicRunStepper& RunSession::kinematic() const {
  if (!kin_) throw std::logic_error("not a kinematic simulation");
  return *kin_;
}

void RunSession::sense() {
  if (kin_)
    kin_->sense();
  else
    sim_->sense();
}

const SteppedRun& RunSession::stepped_run() const {
  if (kin_) return kin_->run();
  return sim_->run();
}

SteppedRun& RunSession::stepped_run() {
  if (kin_) return kin_->run();
  return sim_->run();
}

void RunSession::add_observer(RunObserver* observer) {
  observers_.push_back(observer);
  stepped_run().add_observer(observer);
}

bool RunSession::finished() const { return stepped_run().finished(); }
std::uint64_t RunSession::tick() const { return stepped_run().tick(); }
double RunSession::time_s() const { return stepped_run().time_s(); }
std::uint64_t RunSession::tick_count() const { return stepped_run().tick_count(); }

void RunSession::step(std::span<const controller::WheelSpeeds> wheels) {
  guarded([&] {
    if (kin_)
      kin_->step(wheels);
    else
      sim_->step(wheels);
    update_sensors();
  });
}

void RunSession::step_unicycle(std::span<const controller::UnicycleCommand> commands) {
  guarded([&] {
    if (kin_)
      kin_->step_unicycle(commands);
    else
      sim_->step(sim_->unicycle_wheel_speeds(commands));
    update_sensors();
  });
}

void RunSession::step_single_integrator(std::span<const double> velocities) {
  guarded([&] {
    if (kin_)
      kin_->step_single_integrator(velocities);
    else
      sim_->step(sim_->single_integrator_wheel_speeds(velocities));
    update_sensors();
  });
}

std::span<const controller::WheelSpeeds> RunSession::controller_wheel_speeds() {
  return guarded([&] { return kin_ ? kin_->controller_wheel_speeds() : sim_->controller_wheel_speeds(); });
}

std::span<const controller::WheelSpeeds> RunSession::controller_wheel_speeds(std::span<const double> positions,
                                                                             std::span<const double> headings) {
  if (failed()) throw RunAborted("the simulation failed earlier (" + error_ + "); call reset() to start again");
  guarded([&] { sense(); });
  const SteppedRun& run = stepped_run();
  const bool current =
      same_values(positions, run.observed_positions()) && same_values(headings, run.observed_headings());
  if (current) return controller_wheel_speeds();  // the run's own measurement: as `hybridnav run`
  // Other poses are hypothetical: a controller that fails there changes nothing.
  try {
    return kin_ ? kin_->controller_wheel_speeds(positions, headings)
                : sim_->controller_wheel_speeds(positions, headings);
  } catch (const RunAborted& e) {
    throw std::invalid_argument(std::string(e.what()) + " at the given observation (the run is unchanged)");
  }
}

RunSummary RunSession::summary() const {
  RunSummary summary;
  const double sim_time = failed() ? metrics_->last_t() : time_s();
  if (!failed()) stepped_run().write_summary(summary);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  finish_run_summary(summary, scenario_, setup_, mode_, *metrics_, error_, sim_time, wall, scenario_.source_file);
  return summary;
}

std::vector<RunEvent> RunSession::events() const {
  std::vector<RunEvent> events = events_;
  finish_run_events(events, scenario_, *metrics_, error_, failed() ? metrics_->last_t() : time_s());
  return events;
}

}  // namespace hybridnav::engine
