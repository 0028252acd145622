#!/usr/bin/env bash
# wingman as the ranks of mpirun jobs, on loopback:
#  1. a distributed eval (2 and 3 ranks) writes winrates.json and episodes.csv
#     byte-identical to the one-process eval's, and a ladder of 3 ranks the
#     one-process ladder's ladder.json, ladder.md and pairings.json;
#  2. a data-parallel training stage (2 ranks) finishes with every update the
#     ratio allows over the whole job, one metrics row per episode, a model that
#     flies, and its --resume continues a stage the ranks checkpointed;
#  3. a rank that fails (a file only it cannot find) ends the job non-zero with
#     one line naming the rank and the error;
#  4. a rank killed with SIGKILL ends the job non-zero, the last checkpoint stays
#     valid, and --resume finishes the stage;
#  5. a tiny recipe (train --recipe team) of 2 ranks ends with its team and summary.
# Usage: mpi_cli.sh WINGMAN_BINARY SOURCE_DIR MPIEXEC
set -euo pipefail
wingman=$1
src=$2
mpiexec=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_mpi_cli.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "mpi_cli: $*" >&2; exit 1; }

# --- 1. distributed eval = one-process eval
eval_args=(eval --scenarios 2v2,1v1 --time-limits 40,90 --episodes 5 --seed 77 --jobs 1)
"$wingman" "${eval_args[@]}" --out "$work/eval1" >/dev/null 2>&1 || fail "the one-process eval failed"
for ranks in 2 3; do
  "$mpiexec" -np "$ranks" "$wingman" "${eval_args[@]}" --out "$work/eval$ranks" >/dev/null 2>"$work/eval$ranks.log" ||
    { tail -5 "$work/eval$ranks.log" >&2; fail "the eval of $ranks ranks failed"; }
  cmp "$work/eval1/winrates.json" "$work/eval$ranks/winrates.json" || fail "winrates.json of $ranks ranks differs"
  cmp "$work/eval1/episodes.csv" "$work/eval$ranks/episodes.csv" || fail "episodes.csv of $ranks ranks differs"
done
echo "mpi_cli: eval of 2 and 3 ranks = one process, byte for byte" >&2

# --- 1b. a distributed ladder = one-process ladder
ladder_args=(ladder --policy matrix --policy straight --policy orbit=circle --scenarios 1v1 --time-limits 40
  --episodes 5 --seed 91 --bootstrap 100 --jobs 1)
"$wingman" "${ladder_args[@]}" --out "$work/ladder1" >/dev/null 2>&1 || fail "the one-process ladder failed"
"$mpiexec" -np 3 "$wingman" "${ladder_args[@]}" --out "$work/ladder3" >/dev/null 2>"$work/ladder3.log" ||
  { tail -5 "$work/ladder3.log" >&2; fail "the ladder of 3 ranks failed"; }
for f in ladder.json ladder.md pairings.json; do
  cmp "$work/ladder1/$f" "$work/ladder3/$f" || fail "$f of 3 ranks differs"
done
echo "mpi_cli: ladder of 3 ranks = one process, byte for byte" >&2

# --- 2. data-parallel training
train=(train --config "$src/configs/quick.toml" --stage pursuit-straight --set learner.threads=1
       --set learner.environments=2 --set schedule.checkpoint_every_updates=100)
"$mpiexec" -np 2 "$wingman" "${train[@]}" --set schedule.basic_straight_steps=6000 --out "$work/train" \
  >/dev/null 2>"$work/train.log" || { tail -5 "$work/train.log" >&2; fail "2-rank training failed"; }
python3 - "$work/train" <<'PY' || fail "2-rank training's files disagree"
import json, sys
run = sys.argv[1]
s = json.load(open(f"{run}/summary.json"))
# quick.toml: 0.25 updates per step after 1000 warm-up steps, over the whole job's steps
assert s["ranks"] == 2 and s["env_steps"] == 6000, s
assert s["updates"] == int((6000 - 1000) * 0.25), s["updates"]
rows = open(f"{run}/metrics.csv").read().splitlines()[1:]
assert len(rows) == s["episodes"] > 0, (len(rows), s["episodes"])
envs = {int(r.split(",")[2]) for r in rows}
assert envs <= {0, 1, 2, 3} and max(envs) >= 2, envs  # rank 1's environments 2 and 3 reach rank 0's file
PY
"$wingman" eval --scenarios 1v1 --time-limits 5 --episodes 2 --red "pursuit:$work/train/model.pt" --blue straight \
  --out "$work/train-eval" >/dev/null 2>&1 || fail "the 2-rank model does not fly"
echo "mpi_cli: 2-rank training: every update, every episode, a model that flies" >&2

# --- 3. a failing rank: rank 1 alone is given a missing --init
set +e
"$mpiexec" -np 1 "$wingman" "${train[@]}" --out "$work/fail" : \
           -np 1 "$wingman" "${train[@]}" --out "$work/fail" --init "$work/missing.pt" >/dev/null 2>"$work/fail.log"
code=$?
set -e
((code != 0)) || fail "a failing rank left the job's exit code 0"
lines=$(grep -c "wingman train: error: rank 1 of 2: --init .*missing.pt: model file not found" "$work/fail.log" || true)
((lines == 1)) || { cat "$work/fail.log" >&2; fail "expected one error line naming rank 1, got $lines"; }
echo "mpi_cli: a failing rank ends the job (exit $code) with one line naming it" >&2

# --- 4. a killed rank, then --resume
run=$work/killed
long=("${train[@]}" --set schedule.basic_straight_steps=40000 --set schedule.checkpoint_every_updates=200)
"$mpiexec" -np 2 "$wingman" "${long[@]}" --out "$run" >/dev/null 2>"$work/killed.log" &
job=$!
for _ in $(seq 1 600); do  # until the ranks checkpointed past their first one
  if [ -f "$run/checkpoint/state.json" ] &&
     python3 -c "import json,sys; sys.exit(json.load(open(sys.argv[1]))['updates'] < 200)" "$run/checkpoint/state.json" 2>/dev/null; then
    break
  fi
  kill -0 "$job" 2>/dev/null || fail "the 2-rank run ended before it could be killed"
  sleep 0.1
done
victim=""
for pid in $(pgrep -f -- "--out $run" || true); do
  if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$pid; fi
done
[ -n "$victim" ] || fail "rank 1's process not found"
kill -KILL "$victim"
set +e
wait "$job"
code=$?
set -e
((code != 0)) || fail "killing rank 1 left the job's exit code 0"
python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$run/checkpoint/state.json" || fail "the checkpoint is not valid after the kill"
before=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['updates'])" "$run/checkpoint/state.json")
"$mpiexec" -np 2 "$wingman" "${long[@]}" --out "$run" --resume \
  >/dev/null 2>"$work/resume.log" || { tail -5 "$work/resume.log" >&2; fail "--resume after the kill failed"; }
grep -q "resuming at" "$work/resume.log" || fail "the run did not resume from its checkpoint"
python3 - "$run" "$before" <<'PY' || fail "the resumed run's files disagree"
import json, sys
run, before = sys.argv[1], int(sys.argv[2])
s = json.load(open(f"{run}/summary.json"))
assert s["env_steps"] == 40000 and s["updates"] > before, (s, before)
rows = open(f"{run}/metrics.csv").read().splitlines()[1:]
assert len(rows) == s["episodes"], (len(rows), s["episodes"])
PY
echo "mpi_cli: a killed rank ends the job (exit $code); --resume finishes the stage" >&2

# --- 5. a tiny recipe of 2 ranks: every step data-parallel, the choice's episodes shared
recipe=(train --recipe team --config "$src/configs/quick.toml" --set learner.threads=1 --set learner.environments=2
        --set schedule.basic_straight_steps=1500 --set schedule.basic_circle_steps=1500
        --set schedule.basic_random_steps=1500 --set schedule.basic_mixed_steps=1500 --set schedule.matrix_steps=1500
        --set schedule.multi_steps=1500 --set recipe.imitation_steps=1500 --set recipe.teacher_steps=2000
        --set recipe.candidate_every_steps=500 --set recipe.validation_episodes=2 --set recipe.validation_time_limit_s=30
        --set learner.learning_starts=500 --set schedule.episode_time_limit_s=60 --seed 3)
"$mpiexec" -np 2 "$wingman" "${recipe[@]}" --out "$work/recipe" >/dev/null 2>"$work/recipe.log" ||
  { tail -5 "$work/recipe.log" >&2; fail "the 2-rank recipe failed"; }
python3 - "$work/recipe" <<'PY' || fail "the 2-rank recipe's files disagree"
import json, sys
run = sys.argv[1]
s = json.load(open(f"{run}/summary.json"))
assert len(s["steps"]) == 16, s["steps"]
assert open(f"{run}/team.pt", "rb").read() == open(s["chosen"]["file"], "rb").read()
for step in s["steps"]:
    assert json.load(open(f"{run}/{step['folder']}/summary.json"))["ranks"] == 2, step
c = json.load(open(f"{run}/choice.json"))["candidates"]
assert len(c) >= 3 and all(x["win"] + x["standoff"] + x["lose"] == 6 for x in c), c  # 2 episodes x 3 scenarios
PY
echo "mpi_cli: a 2-rank recipe ends with its team" >&2
