#!/usr/bin/env bash
# A run owns its folder (docs/run-folders.md), end to end on tiny trainings:
#   1. two trainings into one folder: the second stops at once (exit 75, one line naming the
#      folder and the first's pid) and writes nothing; the first finishes with its model;
#   2. the same training again without --resume or --force is refused and the model kept;
#   3. an eval into the training's folder is refused; with --force the training moves aside;
#   4. an eval rerun replaces its own output as a whole; a folder of the user's files is refused;
#   5. a checkpoint write that fails ends the run with one line, the last checkpoint stays and
#      --resume finishes the stage;
#   6. SIGTERM and SIGINT checkpoint and exit 128 + signal; --resume continues; a SIGKILLed run
#      leaves no lock behind.
# Usage: run_folders.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
wingman=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_run_folders.XXXXXX")
[ -n "${RUN_FOLDERS_KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
fail() { echo "run_folders: $*" >&2; exit 1; }
lines() { wc -l < "$1" | tr -d ' '; }
train=(train --config "$src/configs/quick.toml" --stage pursuit-straight --set schedule.basic_straight_steps=3000
       --set learner.threads=1 --set learner.environments=2)
# runs wingman with its output in $work/NAME.log, its exit code in $code
run() {
  local name=$1
  shift
  set +e
  "$wingman" "$@" >"$work/$name.log" 2>&1
  code=$?
  set -e
}
wait_for() {  # wait_for FILE PID: until FILE exists (the run PID must still be going)
  for _ in $(seq 1 600); do
    [ -e "$1" ] && return 0
    kill -0 "$2" 2>/dev/null || fail "the run ended before $1 appeared"
    sleep 0.05
  done
  fail "$1 did not appear"
}

# --- 1. two trainings into one folder
d=$work/train
# each checkpoint write of the first run takes 3 s: it still holds the folder when the second starts
WINGMAN_FAULT_CHECKPOINT_DELAY_MS=1000 "$wingman" "${train[@]}" --out "$d" >"$work/first.log" 2>&1 &
first=$!
wait_for "$d/wingman-run.json" "$first"
run second "${train[@]}" --out "$d"
((code == 75)) || fail "the second training into a held folder exited $code, not 75: $(cat "$work/second.log")"
[ "$(lines "$work/second.log")" = 1 ] || fail "not one line: $(cat "$work/second.log")"
grep -q "wingman train: error: $d is in use by another Wingman run (pid $first," "$work/second.log" ||
  fail "the line does not name the folder and the holder: $(cat "$work/second.log")"
kill -0 "$first" 2>/dev/null || fail "the first training ended before the second was refused (the test proves nothing)"
[ "$(tr -d '\n' < "$d/.wingman.lock")" = "$first" ] || fail "the lock file no longer names the first run"
python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['pid'] == int(sys.argv[2])" "$d/wingman-run.json" "$first" ||
  fail "the second run rewrote the manifest"
wait "$first" || fail "the first training failed: $(tail -3 "$work/first.log")"
[ -f "$d/model.pt" ] && [ -f "$d/summary.json" ] || fail "the first training left no model"
python3 - "$d/wingman-run.json" <<'PY' || fail "the manifest does not record the finished training"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["command"] == "train" and m["outcome"] == "finished", m
assert m["arguments"][0] == "train" and "--stage" in m["arguments"], m["arguments"]
assert "model.pt" in m["files"] and "checkpoint/state.json" in m["files"], m["files"]
PY
echo "run_folders: a second training into a held folder stops with exit 75; the first finishes" >&2

# --- 2. the same training again: refused, the model kept
model=$(sha256sum < "$d/model.pt")
run rerun "${train[@]}" --out "$d"
((code == 2)) || fail "a rerun without --resume or --force exited $code: $(cat "$work/rerun.log")"
[ "$(lines "$work/rerun.log")" = 1 ] || fail "not one line: $(cat "$work/rerun.log")"
grep -q "holds a finished training .*continue it with --resume, or start over with --force" "$work/rerun.log" ||
  fail "the refusal does not name the flags: $(cat "$work/rerun.log")"
[ "$(sha256sum < "$d/model.pt")" = "$model" ] || fail "the rerun replaced model.pt"
run resumed "${train[@]}" --out "$d" --resume
((code == 0)) && grep -q "already complete" "$work/resumed.log" || fail "--resume on the finished stage: $(cat "$work/resumed.log")"
run both "${train[@]}" --out "$d" --resume --force
((code != 0)) && grep -q "excludes" "$work/both.log" || fail "--resume with --force: exit $code, $(cat "$work/both.log")"
echo "run_folders: a rerun is refused (exit 2, naming --resume and --force) and the model kept" >&2

# --- 3. an eval into the training's folder
config=$(sha256sum < "$d/config.toml")
eval=(eval --time-limits 5 --episodes 2 --red straight --blue straight)
run eval_in_train "${eval[@]}" --out "$d"
((code == 2)) || fail "an eval into a training folder exited $code: $(cat "$work/eval_in_train.log")"
grep -q "holds the output of another command, \`wingman train .*--force moves its files aside" "$work/eval_in_train.log" ||
  fail "bad refusal: $(cat "$work/eval_in_train.log")"
[ "$(sha256sum < "$d/config.toml")" = "$config" ] && [ ! -e "$d/winrates.json" ] || fail "the refused eval wrote into the training"
run eval_forced "${eval[@]}" --out "$d" --force
((code == 0)) || fail "eval --force failed: $(cat "$work/eval_forced.log")"
aside=$(ls -d "$d".old-* 2>/dev/null | head -1)
[ -n "$aside" ] && grep -q "moved the earlier run's files in $d aside to $aside" "$work/eval_forced.log" ||
  fail "--force did not say where the training went: $(cat "$work/eval_forced.log")"
[ "$(sha256sum < "$aside/model.pt")" = "$model" ] && [ -f "$aside/checkpoint/state.json" ] || fail "the training was not moved whole"
[ -f "$d/winrates.json" ] && [ ! -e "$d/model.pt" ] && [ ! -e "$d/metrics.csv" ] || fail "the forced eval's folder holds training files"
echo "run_folders: an eval into a training folder is refused; --force moves the training to $(basename "$aside")" >&2

# --- 4. an eval rerun replaces its output; the user's files are never written among
e=$work/eval
run eval_a "${eval[@]}" --scenarios 1v1,2v1 --out "$e"
((code == 0)) && [ -d "$e/2v1" ] || fail "the first eval failed: $(cat "$work/eval_a.log")"
echo mine > "$e/notes.txt"
run eval_b "${eval[@]}" --scenarios 1v1 --out "$e"
((code == 0)) || fail "the eval rerun failed: $(cat "$work/eval_b.log")"
[ ! -e "$e/2v1" ] || fail "the rerun left the earlier eval's 2v1 beside its own output"
[ "$(cat "$e/notes.txt")" = mine ] || fail "the rerun touched the user's file"
u=$work/mine
mkdir -p "$u" && echo mine > "$u/notes.txt"
run user "${eval[@]}" --out "$u" --force
((code == 2)) && grep -q "no Wingman run recorded" "$work/user.log" || fail "a folder of the user's files: exit $code, $(cat "$work/user.log")"
[ "$(ls -A "$u")" = notes.txt ] || fail "the refused run wrote into the user's folder: $(ls -A "$u")"
echo "run_folders: an eval rerun replaces its output as a whole; the user's folder is refused" >&2

# --- 5. a checkpoint write that fails
c=$work/fault
fault=("${train[@]}" --set schedule.checkpoint_every_updates=100)
set +e
WINGMAN_FAULT_CHECKPOINT_WRITE=3 "$wingman" "${fault[@]}" --out "$c" >"$work/fault.log" 2>&1
code=$?
set -e
((code == 1)) || fail "a failed checkpoint write exited $code: $(tail -3 "$work/fault.log")"
grep -c "error" "$work/fault.log" | grep -qx 1 || fail "not one error line: $(cat "$work/fault.log")"
grep -q "wingman train: error: checkpoint not saved (the previous one in $c/checkpoint is kept): cannot write .*No space left on device" \
  "$work/fault.log" || fail "bad error line: $(tail -1 "$work/fault.log")"
[ ! -e "$c/checkpoint.tmp" ] || fail "the failed write left checkpoint.tmp"
python3 -c "import json,sys; u = json.load(open(sys.argv[1]))['updates']; assert u == 100, u" "$c/checkpoint/state.json" ||
  fail "the last checkpoint (100 updates) is not the one kept"
run fault_resume "${fault[@]}" --out "$c" --resume
((code == 0)) || fail "--resume after the failed write: $(tail -3 "$work/fault_resume.log")"
grep -q "resuming at" "$work/fault_resume.log" && [ -f "$c/model.pt" ] || fail "the stage did not resume and finish"
echo "run_folders: a failed checkpoint write ends the run with one line; the last checkpoint resumes" >&2

# --- 6. SIGTERM, SIGINT (exit 128 + signal, checkpoint saved), SIGKILL (no lock left)
long=("${train[@]}" --set schedule.basic_straight_steps=200000)
for signal in TERM INT KILL; do
  s=$work/signal-$signal
  "$wingman" "${long[@]}" --out "$s" >"$work/$signal.log" 2>&1 &
  pid=$!
  wait_for "$s/metrics.csv" "$pid"
  sleep 0.5
  kill -"$signal" "$pid"
  set +e
  wait "$pid" 2>/dev/null
  code=$?
  set -e
  case $signal in
    TERM) expected=143 ;;
    INT) expected=130 ;;
    KILL) expected=137 ;;
  esac
  ((code == expected)) || fail "SIG$signal: exit $code, not $expected: $(tail -3 "$work/$signal.log")"
  [ -f "$s/checkpoint/state.json" ] || [ -f "$s/checkpoint.old/state.json" ] || fail "SIG$signal: no checkpoint"
  if [ "$signal" != KILL ]; then
    grep -q "interrupted at .* (continue with --resume)" "$work/$signal.log" || fail "SIG$signal: $(tail -3 "$work/$signal.log")"
    python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['outcome'] == 'interrupted'" "$s/wingman-run.json" ||
      fail "SIG$signal: the manifest does not say interrupted"
  fi
  # --resume continues at once: no lock is left behind (stopped again as soon as it resumed)
  "$wingman" "${long[@]}" --out "$s" --resume >"$work/$signal-resume.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    grep -q "resuming at" "$work/$signal-resume.log" && break
    kill -0 "$pid" 2>/dev/null || fail "SIG$signal: --resume ended: $(tail -3 "$work/$signal-resume.log")"
    sleep 0.05
  done
  kill -TERM "$pid"
  set +e
  wait "$pid"
  code=$?
  set -e
  ((code == 143)) || fail "SIG$signal: the resumed run exited $code: $(tail -3 "$work/$signal-resume.log")"
done
echo "run_folders: SIGTERM exits 143, SIGINT 130, after a checkpoint; --resume continues; SIGKILL leaves no lock" >&2
echo "run_folders: passed" >&2
