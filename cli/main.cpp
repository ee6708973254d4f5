// hybridnav: physics testbed for teams of differential-drive robots under the hybrid
// formation-patrolling controller of Cen Cheng et al. (2023).

#include "cli/commands.hpp"
#include "common/file_output.hpp"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
  using namespace hybridnav::cli;
  CLI::App app{
      "hybridnav: a physics testbed for teams of differential-drive robots under the hybrid\n"
      "formation-patrolling controller of Cen Cheng et al. (2023). See README.md and docs/."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hybridnav 0.1.0");
  std::map<CLI::App*, CommandRunner> runners;
  auto add = [&](CommandRunner runner) { runners[app.get_subcommands({}).back()] = std::move(runner); };
  add(add_validate_command(app));
  add(add_design_command(app));
  add(add_run_command(app));
  add(add_render_command(app));
  add(add_sweep_command(app));
  add(add_merge_command(app));
  add(add_export_command(app));
  add(add_import_command(app));
  add(add_view_command(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kInvalidInput;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const hybridnav::common::OutputError& e) {
        std::cerr << "hybridnav: error: " << e.what() << "\n";
        return exit_code_for(e);
      } catch (const std::exception& e) {
        std::cerr << "hybridnav: error: " << e.what() << "\n";
        return kFailure;
      }
    }
  }
  return kInvalidInput;
}
