# Fuzzing (docs/robustness-of-input.md "Coverage-guided fuzzing").
# test_fuzz_corpus replays the committed seeds and regression inputs through the fuzzers' entry
# points with this build's compiler, so they run without clang too.
hybridnav_add_test(test_fuzz_corpus SOURCES test_fuzz_corpus.cpp LIBS hybridnav_pictures hybridnav_campaigns
  hybridnav_engine)
# The libFuzzer targets need clang, so they are a project of their own (tests/fuzz/clang/, only the
# sources they reach) that fuzz.build configures and builds into build/fuzz; then each target runs
# for 30 s from the committed corpus. Without clang (or its fuzzer runtime, or lld) all five are
# skipped with the reason (scripts/fuzz.sh exits 77).
set(HYBRIDNAV_FUZZ_ENV "HYBRIDNAV_FUZZ_BUILD=${CMAKE_BINARY_DIR}/fuzz")
add_test(NAME fuzz.build COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh build)
# Started first: the longest test (about 200 s of CPU compiling on a fresh clone).
set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP fuzz_build SKIP_RETURN_CODE 77 COST 10000
  ENVIRONMENT "${HYBRIDNAV_FUZZ_ENV}" TIMEOUT 1200)
foreach(target scenario polynomial run_folder plan)
  add_test(NAME fuzz.${target} COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${target} 30)
  set_tests_properties(fuzz.${target} PROPERTIES FIXTURES_REQUIRED fuzz_build SKIP_RETURN_CODE 77
    ENVIRONMENT "${HYBRIDNAV_FUZZ_ENV};HYBRIDNAV_FUZZ_NO_BUILD=1" TIMEOUT 300)
endforeach()
