#!/usr/bin/env bash
# The roles in training (docs/MODEL.md §18): the shipped pursuer's last turn trained as the
# paper trains it (roles fixed, a bait beside it) and without roles (schedule.multi_no_roles),
# once per training seed, both behind the shield; each pursuer then flown as the role-less team
# behind the shield on 2v2 at 60 and 300 s, and the two set-ups compared by
# scripts/compare_setups.py (per-model table, exact one-sided rank-sum test of the 60 s wins).
#   scripts/roles_in_training.sh OUT SEEDS EVAL_SEED EPISODES [--set KEY=VALUE ...]
# e.g. scripts/roles_in_training.sh runs/roles-in-training 1,2,3,4,5 12101 500
# Trains OUT/roles-sN and OUT/noroles-sN (the two of one seed side by side, one core each;
# about 17 min a pair here), evaluates into OUT/eval/, writes OUT/compare.md. Run again after a
# kill: finished runs and evals are kept, a killed run resumes from its checkpoint. Extra
# arguments go to every `wingman train` (a test uses a tiny budget). WINGMAN names the binary
# (default build/wingman).
set -euo pipefail
wingman=${WINGMAN:+$(realpath "$WINGMAN")}
cd "$(dirname "$0")/.."
wingman=${wingman:-$PWD/build/wingman}
if [ $# -lt 4 ]; then
  echo "roles_in_training: error: expected OUT SEEDS EVAL_SEED EPISODES [--set KEY=VALUE ...], got $# arguments" >&2
  exit 2
fi
out=$1 seeds=$2 eval_seed=$3 episodes=$4
shift 4
mkdir -p "$out/eval"

train() {  # train DIR [--set ...]: one multi-pursuit turn, resumed if it was killed
  local dir=$1
  shift
  [ -f "$dir/model.pt" ] && [ -f "$dir/summary.json" ] && return 0
  local resume=()
  if [ -f "$dir/checkpoint/state.json" ] || [ -f "$dir/checkpoint.old/state.json" ]; then resume=(--resume); fi
  "$wingman" train --config configs/paper.toml --stage multi-pursuit --pursuit models/team-pursuit.pt \
    --bait models/experiments/bait-shielded-far.pt --set schedule.shield=true --set schedule.multi_steps=120000 \
    "$@" "${resume[@]}" --out "$dir" > "$dir.log" 2>&1 || { echo "roles_in_training: error: training $dir failed (see $dir.log)" >&2; return 1; }
}

evaluate() {  # evaluate NAME MODEL: the role-less team behind the shield on 2v2
  local dir=$out/eval/$1
  [ -f "$dir/winrates.json" ] && return 0
  "$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes "$episodes" --seed "$eval_seed" --blue matrix \
    --red "team-no-roles:$2+shield" --jobs 1 --out "$dir" > "$dir.log" 2>&1 ||
    { echo "roles_in_training: error: evaluating $2 failed (see $dir.log)" >&2; return 1; }
}

both() {  # both PID PID: wait for the two, fail if either failed
  local failed=0
  wait "$1" || failed=1
  wait "$2" || failed=1
  [ $failed -eq 0 ] || exit 1
}

roles=() noroles=()
for seed in ${seeds//,/ }; do
  train "$out/roles-s$seed" --set learner.seed="$seed" "$@" &
  a=$!
  train "$out/noroles-s$seed" --set learner.seed="$seed" --set schedule.multi_no_roles=true "$@" &
  b=$!
  both $a $b
  evaluate "roles-s$seed" "$out/roles-s$seed/model.pt" &
  a=$!
  evaluate "noroles-s$seed" "$out/noroles-s$seed/model.pt" &
  b=$!
  both $a $b
  roles+=("$out/eval/roles-s$seed") noroles+=("$out/eval/noroles-s$seed")
done
join() { local IFS=,; echo "$*"; }
python3 scripts/compare_setups.py --cell 2v2@60 "roles=$(join "${roles[@]}")" "no-roles=$(join "${noroles[@]}")" > "$out/compare.md.tmp"
mv "$out/compare.md.tmp" "$out/compare.md"
cat "$out/compare.md"
