// libFuzzer target: the run-folder readers of render and merge (engine::read_run_folder, pictures::read_run_series,
// engine::read_run_summary). The input format and the contract: fuzz_entry_points.hpp. Built by tests/fuzz/clang/, run
// by scripts/fuzz.sh run_folder SECONDS.

#include "fuzz_entry_points.hpp"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    static const hybridnav::fuzz::ScratchFolder scratch("run");
    hybridnav::fuzz::check_run_folder_input(text, scratch.dir);
  } catch (const hybridnav::fuzz::ContractViolation& v) {
    std::fprintf(stderr, "contract violation: %s\n", v.what.c_str());
    std::abort();
  }
  return 0;
}
