#!/usr/bin/env bash
# Configures and builds Wingman into build/ (Release). Extra arguments go to cmake.
# WINGMAN_TARGETS (space-separated) builds only those targets, e.g. the main job's `wingman`;
# unset, everything (the tests and benchmarks included).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${WINGMAN_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j"$(nproc)" "${targets[@]}"
