#!/bin/sh
# The long fuzzing run of issue 15 (docs/robustness-of-input.md): 20,000 seeded mutants of the
# paper scenarios, each validated as `hybridnav validate` does, under a 5 s budget per mutant.
# Exits 0 when no mutant crashed, took longer than the budget, or gave an unlocated error.
#
#   scripts/fuzz.sh [BUILD_DIR] [COUNT] [SEED]      (defaults: build 20000 1)
#
# A crash or a hang leaves the mutant being validated in BUILD_DIR/fuzz-current.yaml.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
count=${2:-20000}
seed=${3:-1}
cmake --build "$build" -j2 --target fuzz_validate >/dev/null
exec "$build/tests/cli/fuzz_validate" "$here" "$count" "$seed" 5 "$build/fuzz-current.yaml"
