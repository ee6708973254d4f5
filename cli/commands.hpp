#pragma once
// The hybridnav subcommands. Each registers its options on the CLI11 app and runs when chosen.

#include <CLI/CLI.hpp>

#include <functional>

namespace hybridnav::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int { kOk = 0, kFailure = 1, kInvalidInput = 2 };

/// A registered subcommand: run() is called when the user chose it and returns the exit code.
using CommandRunner = std::function<int()>;

/// Registers `validate FILE...` on app.
CommandRunner add_validate_command(CLI::App& app);

/// Registers `design SCENARIO [--json]` on app.
CommandRunner add_design_command(CLI::App& app);

/// Registers `run SCENARIO --out DIR [--mode physics|kinematic]` on app.
CommandRunner add_run_command(CLI::App& app);

/// Registers `render RUN_DIR [--at T...] [--overview] [--frames FPS] [--size WxH]` on app.
CommandRunner add_render_command(CLI::App& app);

/// Registers `sweep SCENARIO [--set KEY=V1,V2,...]... --runs K --seed S --out DIR` on app.
CommandRunner add_sweep_command(CLI::App& app);

/// Registers `merge DIR... [--out MERGED]` on app.
CommandRunner add_merge_command(CLI::App& app);

}  // namespace hybridnav::cli
