#!/usr/bin/env bash
# The roles in training (docs/MODEL.md §18): the shipped pursuer's last turn trained as the
# paper trains it (roles fixed, a bait beside it) and without roles (schedule.multi_roles = none),
# once per training seed, both behind the shield; each pursuer then flown as the role-less team
# behind the shield on 2v2 at 60 and 300 s, and the two set-ups compared by
# research/compare_setups.py (per-model table, exact one-sided rank-sum tests of the 60 s wins
# and of each cell's losses).
#   research/roles_in_training.sh OUT SEEDS EVAL_SEED EPISODES [--set KEY=VALUE ...]
# e.g. research/roles_in_training.sh runs/roles-in-training 1,2,3,4,5 12101 500
# Trains OUT/roles-sN and OUT/noroles-sN (the two of one seed side by side, sharing the cores;
# about 17 min a pair here), evaluates into OUT/eval/ (about 5 min a pair), writes
# OUT/compare.md. Run it again after a kill: finished runs and evals are kept (an eval older than
# its model is flown again), a killed run resumes from its checkpoint; killing the script stops
# its runs, which save their checkpoints. A rerun may add training seeds but must keep
# EVAL_SEED, EPISODES and the extra arguments (kept in OUT/args), or what is kept would stand
# for runs it is not. Extra arguments go to every `wingman train` (a test uses a tiny budget).
# WINGMAN names the binary (default build/wingman).
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "roles_in_training: error: expected OUT SEEDS EVAL_SEED EPISODES [--set KEY=VALUE ...], got $# arguments" >&2
  exit 2
fi
wingman=${WINGMAN:+$(realpath "$WINGMAN")}
out=$(realpath -m "$1")  # before the cd: OUT is the caller's
seeds=$2 eval_seed=$3 episodes=$4
shift 4
cd "$(dirname "$0")/.."
wingman=${wingman:-$PWD/build/wingman}
mkdir -p "$out/eval"
args="eval_seed=$eval_seed episodes=$episodes train_args=$*"
if [ ! -f "$out/args" ]; then
  printf '%s\n' "$args" > "$out/args"
elif [ "$(cat "$out/args")" != "$args" ]; then
  echo "roles_in_training: error: $out was begun with $(cat "$out/args"), not $args (expected the same, or another OUT)" >&2
  exit 2
fi

pids=() jobs_=()
# a killed script takes its runs with it (a rerun would otherwise resume a run still going)
trap 'if [ ${#pids[@]} -gt 0 ]; then kill "${pids[@]}" 2>/dev/null || true; wait || true; fi' EXIT
trap 'exit 130' INT TERM

start_train() {  # start_train DIR [ARGS...]: one multi-pursuit turn, resumed if it was killed
  local dir=$1
  shift
  [ -f "$dir/model.pt" ] && [ -f "$dir/summary.json" ] && return 0
  local resume=()
  if [ -f "$dir/checkpoint/state.json" ] || [ -f "$dir/checkpoint.old/state.json" ]; then resume=(--resume); fi
  "$wingman" train --config configs/paper.toml --stage multi-pursuit --pursuit models/team-pursuit.pt \
    --set schedule.shield=true --set schedule.multi_steps=120000 "$@" "${resume[@]}" --out "$dir" >> "$dir.log" 2>&1 &
  pids+=($!) jobs_+=("training $dir (see $dir.log)")
}

start_eval() {  # start_eval NAME MODEL: the role-less team behind the shield on 2v2
  local dir=$out/eval/$1
  [ "$dir/report.md" -nt "$2" ] && return 0  # eval writes report.md last
  "$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes "$episodes" --seed "$eval_seed" --blue matrix \
    --red "team:$2+shield" --jobs 1 --out "$dir" > "$dir.log" 2>&1 &
  pids+=($!) jobs_+=("evaluating $2 (see $dir.log)")
}

wait_all() {  # wait for the started runs; one error line for each that failed
  local failed=0 i
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" || { echo "roles_in_training: error: ${jobs_[$i]} failed" >&2; failed=1; }
  done
  pids=() jobs_=()
  [ $failed -eq 0 ] || exit 1
}

roles=() noroles=()
for seed in ${seeds//,/ }; do
  start_train "$out/roles-s$seed" --bait models/team-bait.pt --set learner.seed="$seed" "$@"
  start_train "$out/noroles-s$seed" --set learner.seed="$seed" --set schedule.multi_roles=none "$@"
  wait_all
  start_eval "roles-s$seed" "$out/roles-s$seed/model.pt"
  start_eval "noroles-s$seed" "$out/noroles-s$seed/model.pt"
  wait_all
  roles+=("$out/eval/roles-s$seed") noroles+=("$out/eval/noroles-s$seed")
done
join() { local IFS=,; echo "$*"; }
python3 research/compare_setups.py --cell 2v2@60 "roles=$(join "${roles[@]}")" "no-roles=$(join "${noroles[@]}")" > "$out/compare.md.tmp"
mv "$out/compare.md.tmp" "$out/compare.md"
cat "$out/compare.md"
