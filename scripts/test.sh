#!/usr/bin/env bash
# Sets everything up, checks the sources' format, builds, and runs the whole test suite: the Release build
# (everything, LibTorch learner included); then the simulator, writers, CLI and
# replay tests built with AddressSanitizer + UndefinedBehaviorSanitizer; then the
# replay, environment and eval tests under ThreadSanitizer; both with assert()
# on; then each libFuzzer target for 60 s (scripts/fuzz.sh). (LibTorch is not
# instrumented, so the sanitizer builds leave the torch learner out.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/check_format.sh  # the sources follow .clang-format
scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")
# the recipe at the quick preset, random weights to its team (docs/recipe.md), and that team flown
rm -rf build/recipe-quick build/recipe-quick-eval
build/wingman train --recipe team --config configs/quick.toml --seed 1 --out build/recipe-quick
red=$(python3 -c 'import json; print(json.load(open("build/recipe-quick/summary.json"))["red"])')
build/wingman eval --scenarios 2v1,2v2 --time-limits 60 --episodes 5 --blue matrix --red "$red" \
  --out build/recipe-quick-eval >/dev/null
echo "test: the quick recipe ran, its team ($red) flew" >&2
# the allocation at 2v2, 8v8 and 16v16 (issue 9's bound), briefly: a figure, not a pass/fail
build/bench/wingman_team_bench --benchmark_min_time=0.05 >&2
echo "test: release suite passed; building with ASan+UBSan" >&2
# The sanitizer builds keep assert() on: RelWithDebInfo without its -DNDEBUG.
debug_flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g")
# (without MPI too: its tests need the learner, and OpenMPI's own allocations are not ours to check)
cmake -S . -B build-asan "${debug_flags[@]}" -DWINGMAN_WITH_TORCH=OFF -DWINGMAN_WITH_MPI=OFF \
  -DWINGMAN_SANITIZE=address,undefined >/dev/null
cmake --build build-asan -j"$(nproc)"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$(nproc)")
echo "test: sanitizer suite passed; building the replay, environment and eval tests with TSan" >&2
cmake -S . -B build-tsan "${debug_flags[@]}" -DWINGMAN_WITH_TORCH=OFF -DWINGMAN_WITH_MPI=OFF -DWINGMAN_SANITIZE=thread >/dev/null
cmake --build build-tsan -j"$(nproc)" --target wingman_rl_core_tests wingman_cli_tests wingman
export TSAN_OPTIONS=halt_on_error=1
build-tsan/tests/wingman_rl_core_tests
# eval's worker threads, in process and in the binary at 1, 2 and 8 jobs, and the ladder's
build-tsan/tests/wingman_cli_tests --gtest_filter='Eval.*:Golden.SmallEval*:HostileInput.ErrorsInsideEvalWorkers*:Ladder.TheSameFilesAtOneAndTwoJobs'
echo "test: thread-sanitizer suite passed; fuzzing each parser for 60 s" >&2
scripts/fuzz.sh 60
echo "test: all suites passed in $(( SECONDS / 60 )) min $(( SECONDS % 60 )) s" >&2
