#!/usr/bin/env bash
# The figures of data-parallel training on this machine, in one run (README,
# "Training on several processes"): one paper-preset stage as 1 process x 2 BLAS
# threads and as 2 MPI ranks x 1 thread (updates/s and env steps/s over the
# whole stage, from its summary.json), then the allreduce of the paper network's
# gradient and one data-parallel update at batch 1024 (build/bench/wingman_mpi_bench).
# Usage: research/mpi_figures.sh [STEPS (default 40000)] [OUT (default out/mpi-figures)]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-40000}
out=${2:-out/mpi-figures}
rm -rf "$out"
mkdir -p "$out"
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl=self,vader OMP_WAIT_POLICY=PASSIVE  # one machine: shared memory
train=(train --config configs/paper.toml --stage pursuit-straight --set "schedule.basic_straight_steps=$steps")
build/wingman "${train[@]}" --set learner.threads=2 --out "$out/one-process" 2>"$out/one-process.log"
mpirun -q -np 2 --oversubscribe build/wingman "${train[@]}" --set learner.threads=1 --out "$out/two-ranks" 2>"$out/two-ranks.log"
{
  echo "| run | env steps | updates | wall s | updates/s | env steps/s |"
  echo "|---|---|---|---|---|---|"
  for run in one-process two-ranks; do
    python3 - "$out/$run/summary.json" "$run" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
label = {"one-process": "1 process x 2 BLAS threads", "two-ranks": "2 ranks x 1 BLAS thread"}[sys.argv[2]]
print(f"| {label} | {s['env_steps']} | {s['updates']} | {s['wall_s']:.1f} | {s['updates'] / s['wall_s']:.2f} | {s['env_steps'] / s['wall_s']:.0f} |")
PY
  done
} | tee "$out/training.md"
WINGMAN_BENCH_THREADS=2 build/bench/wingman_mpi_bench --benchmark_color=false 2>&1 | tee "$out/bench-one-process.txt"
mpirun -q -np 2 --oversubscribe build/bench/wingman_mpi_bench --benchmark_color=false 2>&1 | tee "$out/bench-two-ranks.txt"
echo "mpi_figures: written to $out" >&2
