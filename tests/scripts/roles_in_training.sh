#!/usr/bin/env bash
# scripts/roles_in_training.sh end to end on a tiny budget: both set-ups for two training
# seeds (the role-less runs fly no bait), their evals, the comparison table; run again it
# keeps what is finished; too few arguments is one clear error.
# Usage: roles_in_training.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
export WINGMAN=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_roles_in_training.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "roles_in_training.sh: $*"; exit 1; }

scripts/roles_in_training.sh "$work/r" 1,2 5201 3 --set schedule.multi_steps=1200 > "$work/first.txt"
for s in 1 2; do
  python3 - "$work/r" "$s" <<'PY' || fail "summaries of seed $s wrong"
import json, sys
out, seed = sys.argv[1], int(sys.argv[2])
roles = json.load(open(f"{out}/roles-s{seed}/summary.json"))
noroles = json.load(open(f"{out}/noroles-s{seed}/summary.json"))
assert roles["partner_model"] == "models/experiments/bait-shielded-far.pt", roles["partner_model"]
assert noroles["partner_model"] == "", noroles["partner_model"]
for summary in (roles, noroles):
    assert summary["env_steps"] >= 1200, summary["env_steps"]
PY
done
[ "$(grep -c '^| roles | roles-s[12] |' "$work/r/compare.md")" -eq 2 ] || fail "expected two roles rows: $(cat "$work/r/compare.md")"
[ "$(grep -c '^| no-roles | noroles-s[12] |' "$work/r/compare.md")" -eq 2 ] || fail "expected two no-roles rows: $(cat "$work/r/compare.md")"
grep -q "^- 2v2@60 wins: roles \[.*\] (mean .*), no-roles \[.*\] (mean .*); .* p that roles wins more = " "$work/r/compare.md" || fail "no test line"
cmp -s "$work/first.txt" "$work/r/compare.md" || fail "printed table differs from compare.md"

stamp=$(stat -c %Y "$work/r/roles-s1/model.pt")
sleep 1
scripts/roles_in_training.sh "$work/r" 1,2 5201 3 --set schedule.multi_steps=1200 > "$work/second.txt"
[ "$(stat -c %Y "$work/r/roles-s1/model.pt")" = "$stamp" ] || fail "a finished run was trained again"
cmp -s "$work/first.txt" "$work/second.txt" || fail "the rerun's table differs"

if err=$(scripts/roles_in_training.sh "$work/x" 1 2>&1); then fail "accepted two arguments"; fi
echo "$err" | grep -q "expected OUT SEEDS EVAL_SEED EPISODES" || fail "bad error: $err"
echo "roles_in_training.sh: ok"
