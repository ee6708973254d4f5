#include "engine/stepped_run.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridnav::engine {

SteppedRun::SteppedRun(RunMode mode, const worlds::Scenario& s, const ControllerSetup& setup,
                       const worlds::SensingNoise& noise, std::vector<RunEvent>& events, RunMetrics& metrics)
    : s_(s),
      controller_(*setup.controller),
      events_(events),
      metrics_(metrics),
      mode_(mode),
      clock_(s),
      n_(controller_.model().n_agents),
      period_(s.timing.control_period_s),
      sense_(n_, s.seed, noise),
      state_(controller_.initial_state()),
      scratch_(controller_.make_scratch()),
      cmd_(controller_.make_command()),
      controller_events_(controller_) {}

void SteppedRun::step() {
  if (finished_) throw std::logic_error("SteppedRun::step after the final tick");
  sense_tick();
  if (finished_) return;
  decide(observed_positions(), observed_headings(), state_, cmd_);  // in place
  decided_ = true;
  act_on_command();
}

void SteppedRun::sense_tick() {
  if (finished_) throw std::logic_error("SteppedRun::sense_tick after the final tick");
  if (sensed_) return;
  t_ = clock_.time_s(tick_);
  read_true();
  measure_true();
  sense_.sense(SenseInput{tick_, t_, true_positions(), true_headings()});
  sensed_ = true;
  decided_ = false;
  if (tick_ == clock_.tick_count()) {  // the final tick: sensed and logged, no command
    log_final_tick();
    notify_observers(true);
    finished_ = true;
  }
}

void SteppedRun::decide(std::span<const double> positions, std::span<const double> headings,
                        controller::ControllerState& next, controller::ControllerCommand& command) const {
  controller_.step(state_, controller::ControllerObservation{t_, positions, headings}, next, command, *scratch_);
  for (double v : command.u) {
    if (!std::isfinite(v)) {
      throw RunAborted("the " + std::string(controller::to_string(controller_.type())) +
                       " controller returned a non-finite velocity at t = " + common::run_file_number(t_) + " s");
    }
  }
}

void SteppedRun::adopt_decision(controller::ControllerState& next, controller::ControllerCommand& command) {
  if (!sensed_ || finished_) throw std::logic_error("SteppedRun::adopt_decision outside a sensed tick");
  std::swap(state_, next);
  std::swap(cmd_, command);
  decided_ = true;
}

void SteppedRun::notify_observers(bool last) {
  if (observers_.empty()) return;
  const RunTick view = tick_view(last);
  for (RunObserver* o : observers_) o->on_tick(view);
  if (!clock_.is_output_tick(tick_)) return;
  const RunSample sample{mode_, t_, last, view.positions, view.headings, metrics_.last_V(), &view};
  for (RunObserver* o : observers_) o->on_sample(sample);
}

}  // namespace hybridnav::engine
