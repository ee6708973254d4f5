#include "engine/run.hpp"

#include "engine/kinematic_loop.hpp"
#include "engine/physics_run.hpp"
#include "engine/run_clock.hpp"
#include "engine/run_metrics.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "engine/simulation.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <chrono>

namespace hybridnav::engine {

namespace {

// The progress line, the wall-time limit and cancellation of a physics run.
class ProgressObserver final : public PhysicsTickObserver {
 public:
  ProgressObserver(const RunSettings& settings, double sim_end_s, const RunMetrics& metrics)
      : clock_(settings), end_s_(sim_end_s), metrics_(metrics) {}
  void on_tick(const PhysicsTick& t) override { clock_.check(t.t_s, end_s_, metrics_.last_V(), t.state->jump_count); }
  void finish() { clock_.finish(); }

 private:
  RunClock clock_;
  double end_s_;
  const RunMetrics& metrics_;
};

}  // namespace

std::vector<RunEvent> initial_run_events(const worlds::Scenario& s, const ControllerSetup& setup) {
  std::vector<RunEvent> events;
  events.push_back({0.0, "controller", std::string(controller::to_string(setup.controller->type()))});
  for (const auto& w : s.load_warnings) events.push_back({0.0, "warning", w});
  for (const auto& w : setup.feasibility.warnings) events.push_back({0.0, "warning", w});
  return events;
}

void finish_run_events(std::vector<RunEvent>& events, const worlds::Scenario& s, const RunMetrics& metrics,
                       const std::string& error, double sim_time_s) {
  if (!error.empty()) events.push_back({sim_time_s, "failed", error});
  if (error.empty() && metrics.converged()) {
    events.push_back({metrics.time_to_converge_s(), "converged",
                      "every robot stays within " + format_number(s.timing.convergence_tolerance_m) +
                          " m of its target set from here on (V " + format_number(metrics.last_V()) + " at the end)"});
  }
  std::stable_sort(events.begin(), events.end(), [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
}

void finish_run_summary(RunSummary& summary, const worlds::Scenario& s, const ControllerSetup& setup, RunMode mode,
                        const RunMetrics& metrics, const std::string& error, double sim_time, double wall,
                        const std::string& scenario_path) {
  const bool ok = error.empty();
  summary.scenario = s.name;
  summary.scenario_file = scenario_path;
  summary.mode = mode;
  summary.seed = s.seed;
  summary.status = ok ? RunStatus::Ok : RunStatus::Failed;
  if (!ok) summary.error = error;
  summary.robots = s.robots.size();
  summary.sim_time_s = sim_time;
  summary.wall_time_s = wall;
  summary.real_time_factor = wall > 0 ? sim_time / wall : 0.0;
  metrics.write_summary(summary, sim_time, ok);
  summary.controller = setup.controller->type();
  summary.starts_in_jump_set = setup.starts_in_jump_set;
  summary.warnings = setup.feasibility.warnings;
}

RunResult run_scenario(const worlds::Scenario& s, const ControllerSetup& setup, RunMode mode,
                       const RunSettings& settings) {
  namespace fs = std::filesystem;
  const bool files = !settings.out_dir.empty();
  const auto file = [&](const char* name) { return files ? settings.out_dir / name : fs::path(); };
  if (files) {
    prepare_run_directory(settings.out_dir, settings.force);
    write_file_atomically(settings.out_dir / "scenario.yaml", emit_scenario(s));
  }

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
    if (mode == RunMode::Kinematic) {
      CsvWriter traj(file("trajectory.csv"), kinematic_trajectory_columns(), settings.trajectory);
      TimeSeriesLog series(s, *setup.controller, mode, file("timeseries.csv"), settings.timeseries);
      try {
        sim_time = run_kinematic_loop(s, setup, settings, traj, events, metrics, summary, &series);
      } catch (...) {
        traj.close();
        series.close();
        throw;
      }
      traj.close();
      series.close();
    } else {
      CsvWriter traj(file("trajectory.csv"), physics_trajectory_columns(), settings.trajectory);
      TimeSeriesLog series(s, *setup.controller, mode, file("timeseries.csv"), settings.timeseries);
      try {
        PhysicsSimulation sim(s, setup, events, metrics);
        PhysicsTrajectoryLog log(s, sim.run().tick_count(), traj);
        PhysicsTimeSeriesLog series_log(s, sim.run().tick_count(), metrics, series);
        sim.run().add_observer(&series_log);
        ProgressObserver progress(settings, static_cast<double>(sim.run().tick_count()) * s.timing.control_period_s,
                                  metrics);
        sim.run().add_observer(&progress);
        sim.run().add_observer(&log);
        while (!sim.finished()) sim.step_controller();
        progress.finish();
        sim_time = sim.run().time_s();
        sim.run().write_summary(summary);
      } catch (...) {
        traj.close();
        series.close();
        throw;
      }
      traj.close();
      series.close();
    }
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
