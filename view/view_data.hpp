#pragma once
// The browser view's data (docs/view.md): one run folder, several, or a campaign turned into one
// compact JSON text the page loads. The arena is what the snapshots draw (pictures::RunPictures:
// the same zero-set polylines, bodies, goals, robots and links) and the plots are the run plots
// (pictures::run_plots: the same series, thresholds and jumps); nothing is traced or computed twice.

#include "pictures/run_pictures.hpp"
#include "worlds/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace hybridnav::view {

/// Positions and angles of live samples are written to 1e-5 m, 1e-5 rad.
inline constexpr int kPositionDecimals = 5;

/// The arena of a run as the page draws it: view bounds, obstacle bodies, zero-set curves, goals,
/// formation links and each robot's geometry and colour (world frame, m; colours "#rrggbbaa").
nlohmann::json scene_json(const pictures::RunPictures& pictures);

/// The scene of a scenario that has not run yet (a live run): the robots at their start poses.
nlohmann::json scenario_scene_json(const worlds::Scenario& scenario);

/// One run folder's page data as JSON text: label, scenario, controller, scene, the trajectory
/// (sample-major columns: times as f64, poses and speeds as f32 arrays), the series the read-out
/// shows and the run plots (f64 arrays), events and summary.json. Throws
/// engine::RunFolderError / pictures::PictureInputError for a folder that is not a readable run.
std::string run_json(const std::filesystem::path& run_dir, const std::string& label);

/// The page data of run folders: {"kind": "runs", "runs": [...], "overlay": plots of all runs
/// together (run_plots of several runs; absent for one run)}. Run k gets "color" (its series colour
/// in the plots) and "files": the server path of its folder's files (files_prefix[k], or
/// "files/K/" when files_prefix is empty).
std::string runs_view_json(const std::vector<std::filesystem::path>& run_dirs,
                           const std::vector<std::string>& files_prefix = {});

/// Whether dir is a campaign folder (plan.json and runs/).
bool is_campaign_folder(const std::filesystem::path& dir);

/// The page data of a campaign: {"kind": "campaign", "campaign": {name, axes, cells: [{cell,
/// values, runs, successes, success_rate, wilson_low, wilson_high, failed, converged, collisions,
/// min_pair_distance_median, run_dirs}], "runs": [{index, cell, replicate, seed, status, success,
/// dir}]}}. Run folders are named relative to the campaign (runs/000003).
std::string campaign_view_json(const std::filesystem::path& campaign_dir);

/// The run folders of one campaign cell; throws std::out_of_range for a cell it lacks.
std::vector<std::filesystem::path> campaign_cell_runs(const std::filesystem::path& campaign_dir, std::size_t cell);

/// The page data of one campaign cell's runs (runs_view_json, files served from the campaign folder).
std::string campaign_cell_json(const std::filesystem::path& campaign_dir, std::size_t cell);

/// v as JSON number text with at most `decimals` decimals, trailing zeros dropped ("1.25", "-3");
/// non-finite values give "null".
std::string fixed_json(double v, int decimals);
/// Numbers as {"f32": BASE64} or {"f64": BASE64}: the little-endian IEEE floats of values, base64
/// encoded (the page decodes them into typed arrays far faster than it parses JSON numbers).
std::string float_array_json(const std::vector<double>& values, bool single_precision);
/// RFC 4648 base64 of bytes (with padding).
std::string base64(std::string_view bytes);

/// Appends fixed_json(v, decimals) / short_json(v) to out (no temporary strings).
void append_fixed_json(std::string& out, double v, int decimals);
void append_short_json(std::string& out, double v);

/// v as JSON number text with 6 significant digits ("0.0123457", "1.5e-07"); non-finite: "null".
std::string short_json(double v);

}  // namespace hybridnav::view
