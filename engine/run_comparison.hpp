#pragma once
// Two runs of one scenario side by side in a text table (`hybridnav render A --compare B`): a
// simulation and the Robotarium run imported from its export, or two controllers. The distance
// between the runs' points P over time, V(t), the least distances, the arrival and lap figures.

#include <filesystem>
#include <string>

namespace hybridnav::engine {

/// The comparison table of run folders a and b (their summary.json, trajectory.csv and
/// timeseries.csv), as aligned text: a's column first. Throws RunFolderError for a folder that
/// cannot be read and std::runtime_error for runs of different robot counts.
std::string compare_runs_table(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace hybridnav::engine
