#pragma once
// What the run loops share: how to run (RunSettings) and how a loop stops a run (RunAborted).
// The top-level entry (run_scenario) is engine/run.hpp; the run folder pipeline engine/run_pipeline.hpp.

#include "engine/run_metrics.hpp"
#include "engine/run_output.hpp"

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::engine {

class RunObserver;

/// How to run.
struct RunSettings {
  std::filesystem::path out_dir;  ///< empty: no run folder, nothing is written

  bool force{false};                         ///< allow a non-empty out_dir (previous outputs are replaced)
  std::string scenario_path;                 ///< recorded in summary.json
  bool progress{false};                      ///< a progress line on stderr
  double wall_time_limit_s{0.0};             ///< 0: none; otherwise the run fails when it takes longer
  const std::atomic<bool>* cancel{nullptr};  ///< set to stop the run (it then fails)
  NumericTable* trajectory{nullptr};         ///< receives trajectory.csv's rows too (nullptr: not kept)
  NumericTable* timeseries{nullptr};  ///< receives timeseries.csv's rows too (text columns as NaN; nullptr: not kept)
  RunSeries* series{nullptr};         ///< receives V and the least pair distance at every observation
  /// See every control tick and output sample (engine/run_observer.hpp), after the run's own logs;
  /// they must not change the run (a live view, a recorder). Not owned.
  std::vector<RunObserver*> observers;
};

/// Raised inside a loop to stop it (time limit, cancel, non-finite state).
class RunAborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hybridnav::engine
