#!/usr/bin/env bash
# research/roles_in_training.sh end to end on a tiny budget, called from another directory with
# a relative OUT: both set-ups for two training seeds (the role-less runs name and fly no bait),
# their evals, the comparison table; run again it keeps what is finished, resumes a run whose
# model is gone from its checkpoint, and flies again an eval older than its model; a rerun with
# other eval or training arguments, and too few arguments, are one clear error each.
# Usage: roles_in_training.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
export WINGMAN=$1
src=$(realpath "$2")
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_roles_in_training.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "roles_in_training.sh: $*"; exit 1; }
run() { "$src/research/roles_in_training.sh" r 1,2 5201 3 --set schedule.multi_steps=1200; }

run > first.txt
[ -f "$work/r/compare.md" ] || fail "OUT r was not made in the caller's directory"
for s in 1 2; do
  python3 - r "$s" <<'PY' || fail "summaries of seed $s wrong"
import json, sys
out, seed = sys.argv[1], int(sys.argv[2])
roles = json.load(open(f"{out}/roles-s{seed}/summary.json"))
noroles = json.load(open(f"{out}/noroles-s{seed}/summary.json"))
assert roles["partner_model"] == "models/team-bait.pt", roles["partner_model"]
assert noroles["partner_model"] == "", noroles["partner_model"]
for summary in (roles, noroles):
    assert 1200 <= summary["env_steps"] < 2400, summary["env_steps"]  # the extra --set reached train
PY
done
[ "$(grep -c '^| roles | roles-s[12] |' r/compare.md)" -eq 2 ] || fail "expected two roles rows: $(cat r/compare.md)"
[ "$(grep -c '^| no-roles | noroles-s[12] |' r/compare.md)" -eq 2 ] || fail "expected two no-roles rows: $(cat r/compare.md)"
grep -q "^- 2v2@60 wins: roles \[.*\] (mean .*), no-roles \[.*\] (mean .*); .* p that roles wins more = " r/compare.md || fail "no test line"
cmp -s first.txt r/compare.md || fail "printed table differs from compare.md"

# run again: nothing finished is redone
model=$(stat -c %Y r/roles-s1/model.pt) evaluated=$(stat -c %Y r/eval/noroles-s2/report.md)
sleep 1
run > second.txt
[ "$(stat -c %Y r/roles-s1/model.pt)" = "$model" ] || fail "a finished run was trained again"
[ "$(stat -c %Y r/eval/noroles-s2/report.md)" = "$evaluated" ] || fail "a finished eval was flown again"
cmp -s first.txt second.txt || fail "the rerun's table differs"

# a run whose model is gone resumes from its checkpoint (no second "starting from"), and its
# eval, now older than the model, is flown again
rm r/roles-s1/model.pt r/roles-s1/summary.json
sleep 1
run > third.txt
[ -f r/roles-s1/model.pt ] || fail "the resumed run wrote no model"
[ "$(grep -c 'multi-pursuit: starting from' r/roles-s1.log)" -eq 1 ] || fail "the run started afresh: $(cat r/roles-s1.log)"
[ "$(grep -c 'multi-pursuit: done' r/roles-s1.log)" -eq 2 ] || fail "the resumed run did not finish: $(cat r/roles-s1.log)"
[ r/eval/roles-s1/report.md -nt r/roles-s1/model.pt ] || fail "the eval of the resumed model was not flown again"

# a rerun that would fly other episodes (or train with other arguments) is refused, not mixed in
if err=$("$src/research/roles_in_training.sh" r 1,2 5201 4 --set schedule.multi_steps=1200 2>&1); then fail "accepted other episodes"; fi
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line: $err"
echo "$err" | grep -q "was begun with eval_seed=5201 episodes=3 .*, not eval_seed=5201 episodes=4" || fail "bad error: $err"
if err=$("$src/research/roles_in_training.sh" r 1,2 5201 3 2>&1); then fail "accepted other training arguments"; fi
echo "$err" | grep -q "was begun with" || fail "bad error: $err"

if err=$("$src/research/roles_in_training.sh" x 1 2>&1); then fail "accepted two arguments"; fi
echo "$err" | grep -q "expected OUT SEEDS EVAL_SEED EPISODES" || fail "bad error: $err"
[ ! -e x ] || fail "made OUT before refusing the arguments"
echo "roles_in_training.sh: ok"
