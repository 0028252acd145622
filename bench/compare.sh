#!/usr/bin/env bash
# Compares the speed of a base commit with the working tree in one run: builds a
# benchmark target from each (Release, no LibTorch unless the target needs it) and runs
# the two binaries alternately, ROUNDS times each, then prints each benchmark's median
# time at the base and here, and their ratio (base / here: above 1, the tree is faster).
# The machine is noisy: only ratios within one run mean anything.
#
#   bench/compare.sh BASE [TARGET] [FILTER] [ROUNDS] [-- CMAKE_ARGS...]
#
# e.g. bench/compare.sh 568a47b wingman_bench 'BM_StepDuelStraight|BM_MatrixGameDecision/1' 5
# CMAKE_ARGS go to both builds (e.g. -DCMAKE_CXX_FLAGS=...); the builds stay in
# build/bench-compare/ and are reused.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:?usage: bench/compare.sh BASE [TARGET] [FILTER] [ROUNDS] [-- CMAKE_ARGS...]}
shift
target=wingman_bench filter=. rounds=5
[ $# -gt 0 ] && [ "$1" != "--" ] && { target=$1; shift; }
[ $# -gt 0 ] && [ "$1" != "--" ] && { filter=$1; shift; }
[ $# -gt 0 ] && [ "$1" != "--" ] && { rounds=$1; shift; }
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
cmake_args=("$@")
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "compare: ROUNDS '$rounds': expected a positive integer" >&2; exit 2; }
commit=$(git rev-parse --verify --quiet "$base^{commit}") ||
  { echo "compare: BASE '$base': not a commit of this repository" >&2; exit 2; }

work=build/bench-compare
mkdir -p "$work"
torch=OFF
[[ "$target" == wingman_rl_bench || "$target" == wingman_mpi_bench ]] && torch=ON
if [ ! -d "$work/base-src/.git" ] && [ ! -f "$work/base-src/.git" ]; then
  git worktree add --detach "$work/base-src" "$commit" >/dev/null
else
  git -C "$work/base-src" checkout --quiet --detach "$commit"
fi
build_one() {  # SOURCE BUILD
  { cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DWINGMAN_WITH_TORCH=$torch -DWINGMAN_BUILD_PYTHON=OFF \
      -DWINGMAN_WITH_MPI=OFF -DWINGMAN_BUILD_TESTS=OFF "${cmake_args[@]}" &&
    cmake --build "$2" -j"$(nproc)" --target "$target"; } > "$2.log" 2>&1 ||
    { tail -5 "$2.log" >&2; echo "compare: building $target in $2 failed (log: $2.log)" >&2; exit 1; }
}
echo "compare: building $target at $(git rev-parse --short "$commit") and at the working tree" >&2
build_one "$work/base-src" "$work/base"
build_one . "$work/head"
binary() { find "$1" -type f -name "$target" -perm -u+x | head -1; }
base_bin=$(binary "$work/base") head_bin=$(binary "$work/head")
[ -n "$base_bin" ] && [ -n "$head_bin" ] || { echo "compare: no $target binary was built" >&2; exit 1; }
for ((r = 1; r <= rounds; r++)); do
  for side in base head; do
    bin=$base_bin
    [ "$side" = head ] && bin=$head_bin
    "$bin" --benchmark_filter="$filter" --benchmark_format=json --benchmark_out="$work/$side-$r.json" \
      --benchmark_out_format=json >/dev/null
  done
  echo "compare: round $r of $rounds" >&2
done
python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
times = {"base": {}, "head": {}}
for side in times:
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{work}/{side}-{r}.json"))["benchmarks"]:
            if b.get("run_type", "iteration") == "iteration":
                scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
                times[side].setdefault(b["name"], []).append(b["real_time"] * scale)
unit = "ns"
print(f"| benchmark | base ({unit}, median) | here ({unit}, median) | base / here |")
print("|---|---|---|---|")
for name in times["head"]:
    if name not in times["base"]:
        print(f"| {name} | – | {statistics.median(times['head'][name]):.1f} | – |")
        continue
    b, h = statistics.median(times["base"][name]), statistics.median(times["head"][name])
    print(f"| {name} | {b:.1f} | {h:.1f} | {b / h:.2f} |")
PY
