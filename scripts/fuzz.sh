#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) into build-fuzz/, replays
# every kept regression input, then fuzzes each target for SECONDS (default 60)
# from its seed corpus in fuzz/corpus/TARGET. A crash is copied to
# fuzz/regressions/TARGET/ (commit it: it is replayed on every run from then on)
# and the script exits non-zero. Usage: scripts/fuzz.sh [SECONDS]
# (WINGMAN_FUZZ_LOADER=1 also fuzzes whole model loads through LibTorch; see below.)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWINGMAN_WITH_TORCH=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" -DWINGMAN_FUZZ=ON -DWINGMAN_BUILD_TESTS=OFF -DWINGMAN_WITH_MPI=OFF >/dev/null
targets=(config specs model)
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/wingman_fuzz_}"
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1  # LibTorch keeps caches for the process
export UBSAN_OPTIONS=print_stacktrace=1
status=0
for t in "${targets[@]}"; do
  bin=build-fuzz/fuzz/wingman_fuzz_$t
  regressions=fuzz/regressions/$t
  if compgen -G "$regressions/*" >/dev/null; then
    "$bin" -runs=0 "$regressions"/* 2>"build-fuzz/$t-regressions.log" ||
      { echo "fuzz: $t fails on a kept regression input (build-fuzz/$t-regressions.log)" >&2; status=1; continue; }
  fi
  work=build-fuzz/corpus-$t
  mkdir -p "$work" build-fuzz/crashes-$t
  # -rss_limit_mb: a model file must not be able to make the loader allocate gigabytes
  if ! "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/crashes-$t/" "$work" "fuzz/corpus/$t" >"build-fuzz/$t.log" 2>&1; then
    mkdir -p "$regressions"
    cp build-fuzz/crashes-$t/* "$regressions"/ 2>/dev/null || true
    echo "fuzz: $t found a failure, kept in $regressions (log: build-fuzz/$t.log):" >&2
    grep -m3 -E "ERROR|SUMMARY|==[0-9]+==" "build-fuzz/$t.log" >&2 || tail -5 "build-fuzz/$t.log" >&2
    status=1
  else
    echo "fuzz: $t: $(grep -m1 -oE 'stat::number_of_executed_units: *[0-9]+' "build-fuzz/$t.log" | grep -oE '[0-9]+') runs in ${seconds} s, no failure" >&2
  fi
done
# The whole model load as simulate does it (fuzz/model_load_fuzz.cc): only the driver
# is clang-built, linked against the Release tree's GCC-built libraries, so it
# mutates blindly. Its kept regressions (the two it found when model files were
# LibTorch archives) are replayed whenever build/ exists; fuzzing it is opt-in
# (WINGMAN_FUZZ_LOADER=1).
if [ -f build/libwingman_rl.a ] && [ -f build/CMakeFiles/wingman.dir/link.txt ]; then
  libs=$(tr ' ' '\n' < build/CMakeFiles/wingman.dir/link.txt | grep -E '^/usr/lib.*[.]so|^-Wl|^-lpthread' | tr -d '"' | tr '\n' ' ')
  # shellcheck disable=SC2086
  clang++ -std=c++20 -O1 -g -fsanitize=fuzzer -Isrc fuzz/model_load_fuzz.cc -o build-fuzz/wingman_fuzz_model_load \
    build/libwingman_rl.a build/libwingman_config.a build/libwingman_io.a build/libwingman_rl_core.a \
    build/libwingman_team.a build/libwingman_sim.a build/libwingman_dist.a $libs
  if compgen -G "fuzz/regressions/model_load/*" >/dev/null; then
    build-fuzz/wingman_fuzz_model_load -runs=0 fuzz/regressions/model_load/* 2>build-fuzz/model_load-regressions.log ||
      { echo "fuzz: model_load fails on a kept regression input (build-fuzz/model_load-regressions.log)" >&2; status=1; }
  fi
  if [ "${WINGMAN_FUZZ_LOADER:-0}" = 1 ]; then
    mkdir -p build-fuzz/corpus-model_load build-fuzz/crashes-model_load
    build-fuzz/wingman_fuzz_model_load -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=16384 \
      -artifact_prefix=build-fuzz/crashes-model_load/ build-fuzz/corpus-model_load fuzz/corpus/model \
      >build-fuzz/model_load.log 2>&1 ||
      { echo "fuzz: model_load crashed (build-fuzz/crashes-model_load/; log: build-fuzz/model_load.log)" >&2; status=1; }
  fi
fi
exit $status
