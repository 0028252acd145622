#!/usr/bin/env bash
# The shield-as-teacher screen (docs/experiments/shield-teacher.md): one multi-UAV
# pursuit turn without roles behind the training shield, from one shared starting
# model, once per lever set (each beside the control that only flies behind the
# shield), two runs at a time; then every resulting team flown pure and behind the
# shield on the validation seeds against the matrix game.
#
#   research/teacher_levers.sh OUT [START_MODEL] [STEPS] [VALIDATION_SEED] [EPISODES] [LEVERS...]
#
# LEVERS are names of the sets below (default: all of them). A finished run
# (OUT/NAME/model.pt) is not trained again; an interrupted one resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: teacher_levers.sh OUT [START_MODEL] [STEPS] [VALIDATION_SEED] [EPISODES] [LEVERS...]}
start=${2:-models/team-pursuit.pt}
steps=${3:-120000}
seed=${4:-5201}
episodes=${5:-100}
shift $(( $# < 5 ? $# : 5 ))
declare -A sets=(
  [control]=""
  [lesson]="--set teacher.lesson=true"
  [margin]="--set learner.margin_loss_weight=1"
  [lesson-margin]="--set teacher.lesson=true --set learner.margin_loss_weight=1"
  [anneal]="--set teacher.anneal_fraction=0.75"
  [lesson-anneal]="--set teacher.lesson=true --set teacher.anneal_fraction=0.75"
  [all]="--set teacher.lesson=true --set learner.margin_loss_weight=1 --set teacher.anneal_fraction=0.75"
  [dagger]="--set teacher.anneal_fraction=0.75 --set teacher.shadow=true --set learner.margin_loss_weight=1"
  [anneal-half]="--set teacher.anneal_fraction=0.5"
  [anneal-half-extended]="--set teacher.anneal_fraction=0.5 --set learner.observation=extended"
  [margin-small]="--set learner.margin_loss_weight=0.1"
  [dagger-small]="--set teacher.anneal_fraction=0.75 --set teacher.shadow=true --set learner.margin_loss_weight=0.1"
  [crash-lesson-extended]="--set teacher.lesson=true --set teacher.lesson_threats=crashes --set teacher.anneal_fraction=0.5 --set learner.observation=extended"
  [all-extended]="--set teacher.lesson=true --set learner.margin_loss_weight=1 --set teacher.anneal_fraction=0.75 --set learner.observation=extended"
)
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(control lesson margin lesson-margin anneal lesson-anneal all dagger all-extended)
for n in "${names[@]}"; do [ -n "${sets[$n]+x}" ] || { echo "teacher_levers: unknown lever set $n (expected one of ${!sets[*]})" >&2; exit 2; }; done
mkdir -p "$out"

train_one() {
  local n=$1 dir=$out/$1 resume=()
  [ -f "$dir/model.pt" ] && return 0
  [ -f "$dir/checkpoint/state.json" ] && resume=(--resume)
  # shellcheck disable=SC2086
  build/wingman train --config configs/paper.toml --stage multi-pursuit --pursuit "$start" \
    --set schedule.shield=true --set schedule.multi_roles=none --set schedule.multi_steps="$steps" \
    ${sets[$n]} "${resume[@]}" --out "$dir" > "$out/$n.train.log" 2>&1
}

eval_one() {
  local n=$1 dir=$out/$1
  for side in pure shielded; do
    local spec="team:$dir/model.pt"
    [ "$side" = shielded ] && spec+="+shield"
    [ -f "$dir/eval-$side/winrates.json" ] && continue
    build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 300 --episodes "$episodes" --seed "$seed" \
      --blue matrix --red "$spec" --jobs 1 --out "$dir/eval-$side" > "$out/$n.eval-$side.log" 2>&1
  done
}

# two at a time: each run is an actor thread (mostly the shield) and a learner thread
running=0
for n in "${names[@]}"; do
  (train_one "$n" && eval_one "$n" && echo "teacher_levers: $n done") &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n; running=$((running - 1)); fi
done
wait
python3 - "$out" "${names[@]}" <<'PY'
import json, sys, os
out, names = sys.argv[1], sys.argv[2:]
print("| lever set | " + " | ".join(f"{s} pure" for s in ("2v1", "2v2", "3v2")) + " | " +
      " | ".join(f"{s} shielded" for s in ("2v1", "2v2", "3v2")) + " | shield overrides |")
print("|---" * 8 + "|")
for n in names:
    cells, rates = [], []
    for side in ("pure", "shielded"):
        path = os.path.join(out, n, f"eval-{side}", "winrates.json")
        rows = json.load(open(path))["rows"] if os.path.exists(path) else []
        for r in rows:
            cells.append(f"{r['win']}/{r['standoff']}/{r['lose']}")
            if side == "shielded":
                rates.append(f"{100 * r.get('shield_override_rate', 0):.1f}%")
        cells += ["–"] * (3 - len(rows))
    print(f"| {n} | " + " | ".join(cells) + " | " + ", ".join(rates) + " |")
PY
