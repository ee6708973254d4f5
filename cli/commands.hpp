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

}  // namespace hybridnav::cli
