#!/usr/bin/env bash
# The pursuit half of the paper's 1v1 schedule with the paper's test-run
# interception reward r_final = 2 (ours is 30; docs/MODEL.md §7, §19), stage after
# stage into runs/rfinal2/. Resumable: a finished stage is skipped, an interrupted
# one continues from its checkpoint. Writes runs/rfinal2/pursuit-matrix/model.pt.
set -euo pipefail
cd "$(dirname "$0")/.."
out=runs/rfinal2
init=()
for stage in pursuit-straight pursuit-circle pursuit-random pursuit-mixed pursuit-matrix; do
  dir=$out/$stage
  if [ -f "$dir/summary.json" ] && [ -f "$dir/model.pt" ]; then
    echo "train_rfinal2: $stage already complete" >&2
  else
    resume=()
    [ -d "$dir/checkpoint" ] && resume=(--resume)
    OMP_WAIT_POLICY=PASSIVE build/wingman train --config configs/paper.toml --set reward.pursuit.r_intercept=2 \
      --stage "$stage" "${init[@]}" "${resume[@]}" --out "$dir"
  fi
  init=(--init "$dir/model.pt")
done
