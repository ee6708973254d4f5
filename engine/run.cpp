#include "engine/run.hpp"

#include "engine/kinematic_loop.hpp"
#include "engine/physics_run.hpp"
#include "engine/run_clock.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_observer.hpp"
#include "engine/run_output.hpp"
#include "engine/simulation.hpp"
#include "engine/stepped_run.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <chrono>

namespace hybridnav::engine {

namespace {

// The progress line, the wall-time limit and cancellation of a stepped run.
class ProgressObserver final : public RunObserver {
 public:
  ProgressObserver(const RunSettings& settings, double sim_end_s, const RunMetrics& metrics)
      : clock_(settings), end_s_(sim_end_s), metrics_(metrics) {}
  void on_tick(const RunTick& t) override { clock_.check(t.t_s, end_s_, metrics_.last_V(), t.state->jump_count); }
  void finish() { clock_.finish(); }

 private:
  RunClock clock_;
  double end_s_;
  const RunMetrics& metrics_;
};

// Steps a run to its end with the scenario's controller, the progress and the caller's observers
// after the run's own logs; fills the loop's summary fields. Returns the simulated time reached.
template <class Simulation>
double run_stepped(Simulation& sim, const RunSettings& settings, const RunMetrics& metrics, RunSummary& summary) {
  SteppedRun& run = sim.run();
  ProgressObserver progress(settings, run.clock().time_s(run.tick_count()), metrics);
  run.add_observer(&progress);
  for (RunObserver* o : settings.observers) run.add_observer(o);
  while (!sim.finished()) sim.step_controller();
  progress.finish();
  run.write_summary(summary);
  return run.time_s();
}

}  // namespace

RunResult run_scenario(const worlds::Scenario& s, const ControllerSetup& setup, RunMode mode,
                       const RunSettings& settings) {
  namespace fs = std::filesystem;
  const bool files = !settings.out_dir.empty();
  const auto file = [&](const char* name) { return files ? settings.out_dir / name : fs::path(); };
  begin_run_folder(settings.out_dir, settings.force, s);

  RunResult result;
  std::vector<RunEvent>& events = result.events;
  RunMetrics metrics(s, *setup.model);
  metrics.record_series(settings.series);
  RunSummary& summary = result.summary;
  const auto start = std::chrono::steady_clock::now();
  double sim_time = 0.0;
  events = initial_run_events(s, setup);
  if (mode == RunMode::Kinematic) {
    if (const std::string w = worlds::kinematic_mode_warning(s); !w.empty()) events.push_back({0.0, "warning", w});
  }
  try {
    const bool kinematic = mode == RunMode::Kinematic;
    CsvWriter traj(file("trajectory.csv"), kinematic ? kinematic_trajectory_columns() : physics_trajectory_columns(),
                   settings.trajectory);
    TimeSeriesLog series(s, *setup.controller, mode, file("timeseries.csv"), settings.timeseries);
    try {
      if (kinematic && !kinematic_loop_is_sampled(s, setup)) {
        sim_time = run_continuous_kinematic_loop(s, setup, settings, traj, events, metrics, &series);
      } else if (kinematic) {
        KinematicRunStepper sim(s, setup, traj, events, metrics);
        sim.run().set_time_series(&series);
        sim_time = run_stepped(sim, settings, metrics, summary);
      } else {
        PhysicsRunStepper sim(s, setup, events, metrics);
        PhysicsTimeSeriesLog series_log(metrics, series, sim.run().estimation());
        PhysicsTrajectoryLog log(traj);
        sim.run().add_observer(&series_log);
        sim.run().add_observer(&log);
        sim_time = run_stepped(sim, settings, metrics, summary);
      }
    } catch (...) {
      traj.close();
      series.close();
      throw;
    }
    traj.close();
    series.close();
    result.ok = true;
  } catch (const common::OutputError&) {
    throw;  // not the run's failure: its folder cannot hold it (the caller discards the staging)
  } catch (const std::exception& e) {
    result.ok = false;
    result.error = e.what();
    sim_time = metrics.last_t();  // how far the run got
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  finish_run_events(events, s, metrics, result.error, sim_time);
  finish_run_summary(summary, s, setup, mode, metrics, result.error, sim_time, wall, settings.scenario_path);
  if (!files) return result;
  write_events(settings.out_dir / "events.csv", events);
  write_file_atomically(settings.out_dir / "summary.json", summary_text(summary));
  return result;
}

}  // namespace hybridnav::engine
