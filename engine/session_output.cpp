#include "engine/session_output.hpp"

#include "engine/run_folder.hpp"
#include "engine/run_output.hpp"
#include "worlds/scenario_emitter.hpp"

namespace hybridnav::engine {

std::vector<std::string> write_session_run(const RunSession& session, const std::filesystem::path& dir, bool force,
                                           const std::string& scenario_file) {
  StagedRunFolder folder(dir, force);  // locked, staged, committed whole (or removed)
  const std::filesystem::path& staging = folder.staging();
  write_file_atomically(staging / "scenario.yaml", worlds::emit_scenario(session.scenario()));
  const NumericTable& t = session.trajectory();
  {
    CsvWriter csv(staging / "trajectory.csv", t.columns);
    const std::size_t cols = t.columns.size();
    for (std::size_t r = 0; cols > 0 && r < t.rows(); ++r) {
      for (std::size_t c = 0; c < cols; ++c) csv.add(t.values[r * cols + c]);
      csv.end_row();
    }
    csv.close();
  }
  write_file_atomically(staging / "timeseries.csv", session.timeseries_csv());
  write_events(staging / "events.csv", session.events());
  RunSummary summary = session.summary();
  if (!scenario_file.empty()) summary.scenario_file = scenario_file;
  write_file_atomically(staging / "summary.json", summary_text(summary));
  return folder.commit();
}

}  // namespace hybridnav::engine
