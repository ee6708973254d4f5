#pragma once
// Running the built hybridnav executable from the tests (HYBRIDNAV_BINARY, HYBRIDNAV_SOURCE_DIR).

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace hybridnav::test {

/// The exit status of a command (-1: killed by a signal) and what it printed.
struct CliOutcome {
  int status{-1};
  std::string output;  // stdout and stderr together
};

/// Runs a shell command, stdout and stderr captured together.
inline CliOutcome run_shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CliOutcome o;
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) o.output += buf.data();
  const int rc = pclose(pipe);
  o.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return o;
}

/// Runs `hybridnav ARGS` (ARGS as shell words) from the source folder, stdout and stderr captured together.
inline CliOutcome run_hybridnav(const std::string& args) {
  return run_shell(std::string("cd '") + HYBRIDNAV_SOURCE_DIR + "' && '" + HYBRIDNAV_BINARY + "' " + args);
}

}  // namespace hybridnav::test
