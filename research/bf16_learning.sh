#!/usr/bin/env bash
# learner.precision: bf16 against fp32 learning curves (issue 32, item 3). `compare` trains
# MEADDQN + PER from random weights with each precision on the same training seeds: the quick
# preset's pursuit-matrix stage (100 000 steps, seeds 1-3) and the paper preset's
# pursuit-straight stage (200 000 steps, seed 1), each run's greedy pursuer flown on the held-out
# seeds 40001-40100 at every snapshot; then research/bf16_table.py prints the mean greedy win
# rate per snapshot for both and plots it. About 20 minutes on the 2-core machine.
#
#   research/bf16_learning.sh OUT
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 1 ] || { echo "bf16_learning: expected one argument, the output folder" >&2; exit 2; }
out=$1
wingman=${WINGMAN:-build/wingman}
for p in fp32 bf16; do
  "$wingman" compare --config configs/quick.toml --stage pursuit-matrix --steps 100000 --seeds 3 \
    --algorithms meaddqn_per --eval-episodes 100 --eval-seed 40001 --snapshots 10 \
    --set learner.precision=$p --out "$out/quick-$p"
  "$wingman" compare --config configs/paper.toml --stage pursuit-straight --steps 200000 --seeds 1 \
    --algorithms meaddqn_per --eval-episodes 100 --eval-seed 40001 --snapshots 5 \
    --set learner.precision=$p --out "$out/paper-$p"
done
python3 research/bf16_table.py "$out" | tee "$out/bf16.md"
