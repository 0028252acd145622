#!/usr/bin/env bash
# Kill-and-resume: trains one quick stage, kills it with SIGKILL at random points
# (KILLS times, widened checkpoint writes so that some kills land inside one),
# resumes it each time with --resume, and checks that the run finishes with a
# loadable model and a well-formed metrics.csv whose rows match the summary.
# Usage: kill_resume.sh WINGMAN_BINARY SOURCE_DIR [KILLS]
set -euo pipefail
wingman=$1
src=$2
kills=${3:-12}
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_kill_resume.XXXXXX")
trap 'rm -rf "$work"' EXIT
run=$work/run
args=(train --config "$src/configs/quick.toml" --stage pursuit-straight --out "$run"
      --set schedule.basic_straight_steps=12000 --set schedule.checkpoint_every_updates=40
      --set learner.threads=1 --set learner.environments=2)
export WINGMAN_FAULT_CHECKPOINT_DELAY_MS=60
RANDOM=${KILL_RESUME_SEED:-7}
in_write=0
for ((k = 1; k <= kills; ++k)); do
  # as a user would: --resume once the stage has a checkpoint (a kill during start-up leaves none)
  resume=()
  if [ -e "$run/checkpoint/state.json" ] || [ -e "$run/checkpoint.old/state.json" ]; then resume=(--resume); fi
  touch "$work/launched"
  "$wingman" "${args[@]}" "${resume[@]}" >>"$work/log" 2>&1 &
  pid=$!
  # past the start-up into training: wait for this run's first metrics row (start-up
  # takes about a second alone, several on a loaded machine: a fixed delay then lands
  # every kill in the start-up), then 0.3 to 2.3 s more
  for ((w = 0; w < 600; ++w)); do
    [ -n "$(find "$run" -maxdepth 1 -name metrics.csv -newer "$work/launched" 2>/dev/null)" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  sleep "$(printf '%d.%02d' $((RANDOM % 2)) $((RANDOM % 100)))"
  sleep 0.3
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid" || { echo "kill_resume: run $k failed on its own:" >&2; tail -5 "$work/log" >&2; exit 1; }
    echo "kill_resume: the stage finished before kill $k" >&2
    break
  fi
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  if [ -e "$run/checkpoint.tmp" ] || [ -e "$run/checkpoint.old" ]; then in_write=$((in_write + 1)); fi
done
echo "kill_resume: $((k - 1)) kills, $in_write of them during a checkpoint write" >&2
unset WINGMAN_FAULT_CHECKPOINT_DELAY_MS
resume=()
if [ -e "$run/checkpoint/state.json" ] || [ -e "$run/checkpoint.old/state.json" ]; then resume=(--resume); fi
"$wingman" "${args[@]}" "${resume[@]}" >>"$work/log" 2>&1 || { echo "kill_resume: the last resume failed:" >&2; tail -5 "$work/log" >&2; exit 1; }
((in_write >= 2)) || { echo "kill_resume: only $in_write kills landed in a checkpoint write (expected 2 or more)" >&2; exit 1; }

# a finished stage: a model that flies, a summary, and metrics that agree with it
test -f "$run/model.pt" && test -f "$run/summary.json"
"$wingman" eval --scenarios 1v1 --time-limits 5 --episodes 2 --red "pursuit:$run/model.pt" --blue straight \
  --out "$work/eval" >/dev/null 2>&1 || { echo "kill_resume: the model does not load" >&2; exit 1; }
episodes=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['episodes'])" "$run/summary.json")
python3 - "$run/metrics.csv" "$episodes" <<'PY'
import sys
path, episodes = sys.argv[1], int(sys.argv[2])
text = open(path).read()
assert text.endswith("\n"), "metrics.csv ends inside a row"
lines = text.splitlines()
assert lines[0] == "step,episode,env,episode_reward,outcome,epsilon,loss,wall_s", lines[0]
rows = [l.split(",") for l in lines[1:]]
assert len(rows) == episodes, f"{len(rows)} rows, summary counts {episodes}"
for i, r in enumerate(rows):
    assert len(r) == 8, f"row {i + 1}: {r}"
    assert int(r[1]) == i + 1, f"row {i + 1} numbers episode {r[1]}"
    assert r[4] in ("win", "lose", "standoff"), r
print(f"kill_resume: metrics.csv has {len(rows)} whole rows, episodes numbered 1..{len(rows)}")
PY
# --resume on the finished stage leaves it as it is
before=$(sha256sum "$run/summary.json" "$run/model.pt")
"$wingman" "${args[@]}" --resume >>"$work/log" 2>&1
[ "$before" = "$(sha256sum "$run/summary.json" "$run/model.pt")" ] || { echo "kill_resume: --resume retrained a finished stage" >&2; exit 1; }
grep -q "already complete" "$work/log"
echo "kill_resume: passed" >&2
