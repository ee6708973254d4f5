#!/bin/sh
# Fuzzing (docs/robustness-of-input.md).
#
#   scripts/fuzz.sh TARGET|all SECONDS   coverage-guided fuzzing with libFuzzer: builds the targets
#                                        (clang, -fsanitize=fuzzer,address,undefined) and runs each
#                                        for SECONDS; TARGET is scenario, polynomial, run_folder or plan
#   scripts/fuzz.sh build                only builds them
#   scripts/fuzz.sh mutants [BUILD_DIR] [COUNT] [SEED]
#                                        the seeded mutants of issue 15 (defaults: build 20000 1)
#
# The libFuzzer build goes into $HYBRIDNAV_FUZZ_BUILD (default: build-fuzz), a project of its own
# (tests/fuzz/clang/) with the compiler $HYBRIDNAV_FUZZ_CXX (default: clang++). Each run starts
# from the committed seeds and regression inputs (tests/fuzz/corpus/TARGET, tests/fuzz/regressions/
# TARGET; read only) and keeps what it finds in BUILD/corpus/TARGET; a finding (a crash, a hang
# over 30 s, a broken contract) is saved in BUILD/artifacts/TARGET/ and replayed with
# `BUILD/fuzz_TARGET FILE`. Extra libFuzzer flags: $HYBRIDNAV_FUZZ_FLAGS (e.g. "-fork=1
# -ignore_crashes=1" to go on after a finding).
#
# Exit status: 0 no finding, 1 a finding or a failed build, 2 usage, 77 clang or its fuzzer runtime
# (Debian: clang, lld, libclang-rt-14-dev; scripts/install-deps.sh) is absent.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
targets="scenario polynomial run_folder plan"

usage() {
  sed -n '4,10p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

[ $# -ge 1 ] || usage
case $1 in
  mutants)
    build=${2:-build}
    count=${3:-20000}
    seed=${4:-1}
    cmake --build "$build" -j2 --target fuzz_validate >/dev/null
    exec "$build/tests/cli/fuzz_validate" "$here" "$count" "$seed" 5 "$build/fuzz-current.yaml"
    ;;
  build) want=""; seconds=0 ;;
  all) [ $# -eq 2 ] || usage; want=$targets; seconds=$2 ;;
  *)
    [ $# -eq 2 ] || usage
    case " $targets " in *" $1 "*) ;; *) echo "fuzz.sh: unknown target '$1' (known: $targets, all)" >&2; exit 2 ;; esac
    want=$1; seconds=$2
    ;;
esac
case $seconds in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 2 ;; esac

build=${HYBRIDNAV_FUZZ_BUILD:-$here/build-fuzz}
cxx=${HYBRIDNAV_FUZZ_CXX:-clang++}
mkdir -p "$build"

if [ -n "$want" ] && [ "${HYBRIDNAV_FUZZ_NO_BUILD:-0}" = 1 ]; then
  # ctest's fuzz.TARGET: fuzz.build made the targets (or was skipped).
  for t in $want; do
    [ -x "$build/fuzz_$t" ] || { echo "fuzz.sh: skipped: $build/fuzz_$t was not built (see the test fuzz.build)" >&2; exit 77; }
  done
else
  # clang, its fuzzer and sanitizer runtimes and lld, tried on a program of one line.
  if ! command -v "$cxx" >/dev/null 2>&1; then
    echo "fuzz.sh: skipped: no $cxx (the libFuzzer targets need clang; Debian: apt-get install clang lld libclang-rt-14-dev)" >&2
    exit 77
  fi
  probe=$(mktemp -d)
  printf '%s\n' '#include <cstddef>' '#include <cstdint>' \
    'extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }' >"$probe/probe.cpp"
  if ! "$cxx" -fsanitize=fuzzer,address,undefined -fuse-ld=lld "$probe/probe.cpp" -o "$probe/probe" >"$probe/log" 2>&1; then
    echo "fuzz.sh: skipped: $cxx cannot link a libFuzzer program with -fsanitize=fuzzer,address,undefined -fuse-ld=lld" \
         "(Debian: apt-get install lld libclang-rt-14-dev):" >&2
    head -5 "$probe/log" >&2
    rm -rf "$probe"
    exit 77
  fi
  rm -rf "$probe"
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S "$here/tests/fuzz/clang" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" >"$build/configure.log" 2>&1 ||
      { cat "$build/configure.log" >&2; exit 1; }
  fi
  cmake --build "$build" -j"${HYBRIDNAV_FUZZ_JOBS:-2}" >"$build/build.log" 2>&1 || { tail -40 "$build/build.log" >&2; exit 1; }
  [ -n "$want" ] || { echo "fuzz.sh: built $(for t in $targets; do printf '%s ' "$build/fuzz_$t"; done)"; exit 0; }
fi

status=0
for t in $want; do
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t"
  log="$build/$t.log"
  inputs="$here/tests/fuzz/corpus/$t"
  [ ! -d "$here/tests/fuzz/regressions/$t" ] || inputs="$inputs $here/tests/fuzz/regressions/$t"
  set +e
  # 30 s per input under the sanitizers (an optimized build takes a tenth: test_fuzz_corpus allows 5 s).
  # shellcheck disable=SC2086 # HYBRIDNAV_FUZZ_FLAGS and inputs are lists
  "$build/fuzz_$t" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t/" ${HYBRIDNAV_FUZZ_FLAGS:-} "$build/corpus/$t" $inputs >"$log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*/[0-9a-zA-Z]*' "$log" | tail -1)
  if [ "$rc" -eq 0 ]; then
    echo "fuzz $t: ${runs:-?} executions in $seconds s (${rate:-?}/s), $cov: no finding"
  else
    status=1
    echo "fuzz $t: FINDING after ${runs:-?} executions (exit $rc); the log is $log, the input:"
    ls "$build/artifacts/$t/" | sed "s|^|  $build/artifacts/$t/|"
    grep -a -m3 -E 'contract violation|ERROR: (Address|libFuzzer)|runtime error|SUMMARY' "$log" | cut -c1-400 | sed 's/^/  /'
  fi
done
exit $status
