#include "cli/commands.hpp"

#include <iostream>

namespace hybridnav::cli {

// Placeholder until the subcommand is built.
CommandRunner add_sweep_command(CLI::App& app) {
  app.add_subcommand("sweep", "(not available yet)")->allow_extras();
  return []() {
    std::cerr << "hybridnav sweep: not available yet\n";
    return static_cast<int>(kFailure);
  };
}

}  // namespace hybridnav::cli
