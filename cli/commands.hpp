#pragma once
// The hybridnav subcommands. Each registers its options on the CLI11 app and runs when chosen.

#include "common/file_output.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

namespace hybridnav::cli {

/// Exit codes shared by every subcommand: 3 when a file could not be written (a full disk, a quota,
/// an I/O error; what was there before is left as it was).
enum ExitCode : int { kOk = 0, kFailure = 1, kInvalidInput = 2, kIoFailure = 3 };

/// The exit code of a file that could not be written: 3 when the storage failed (ENOSPC, EDQUOT,
/// EIO, EFBIG), 2 when the path cannot be used (ENOTDIR, EACCES, EROFS, ...: the user's input).
inline int exit_code_for(const common::OutputError& e) {
  return common::is_storage_failure(e.error_number()) ? kIoFailure : kInvalidInput;
}

/// A finite number >= 0 (CLI11's NonNegativeNumber lets "nan" and "inf" through).
inline CLI::Validator finite_non_negative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v) || v < 0.0) {
          return "expected a finite number >= 0, got '" + text + "'";
        }
        return {};
      },
      "NUMBER >= 0");
}

/// A decimal integer in 0 .. 2^64 - 1 (CLI11 turns "-1" and "18446744073709551616" into 2^64 - 1).
inline CLI::Validator unsigned_64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
          return "expected an integer from 0 to 18446744073709551615, got '" + text + "'";
        }
        return {};
      },
      "UINT64");
}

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

/// Registers `export robotarium SCENARIO [--set K=V]... --out DIR` on app.
CommandRunner add_export_command(CLI::App& app);

/// Registers `import robotarium DATA.npy --scenario SCENARIO --out RUN` on app.
CommandRunner add_import_command(CLI::App& app);

/// Registers `view RUN... | CAMPAIGN [--html FILE] [--host H] [--port P]` on app.
CommandRunner add_view_command(CLI::App& app);

}  // namespace hybridnav::cli
