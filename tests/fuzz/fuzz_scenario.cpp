// libFuzzer target: the scenario loader with --set overrides (worlds::load_scenario_text).
// The input format and the contract: fuzz_entry_points.hpp. Built by tests/fuzz/clang/, run by
// scripts/fuzz.sh scenario SECONDS.

#include "fuzz_entry_points.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    hybridnav::fuzz::check_scenario_input(text);
  } catch (const hybridnav::fuzz::ContractViolation& v) {
    std::fprintf(stderr, "contract violation: %s\n", v.what.c_str());
    std::abort();
  }
  return 0;
}
