#!/usr/bin/env bash
# research/red_losses.py end to end: an eval of the pure role-less team (2v2, 300 s,
# a few episodes), its per-cell table, the replayed first red to fall in every
# episode that lost one, and a clear error when the replay is flown with another
# red spec than the eval (so does not reproduce it).
# Usage: red_losses.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
wingman=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_red_losses.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$src"  # the team's default models are relative to the repository root
"$wingman" eval --scenarios 2v2 --time-limits 300 --episodes 12 --seed 5201 --red team --blue matrix \
  --out "$work/eval" >/dev/null 2>&1
lost=$(awk -F, 'NR > 1 && $7 ~ /^red/ { print $3 }' "$work/eval/episodes.csv" | sort -u | wc -l)
[ "$lost" -gt 0 ] || { echo "red_losses.sh: expected some episode to lose a red UAV (seeds 5201-5212)"; exit 1; }

table=$(python3 research/red_losses.py "$work/eval")
echo "$table" | grep -q "^| 2v2 at 300 s | 12 | $((12 - lost)) | " || { echo "red_losses.sh: bad table:"; echo "$table"; exit 1; }

replay=$(python3 research/red_losses.py "$work/eval" --replay team --wingman "$wingman" -- --set allocation.period_decisions=10)
counted=$(echo "$replay" | awk -F'|' '/^\| (while|after)/ { n += $6 } END { print n + 0 }')
[ "$counted" -eq "$lost" ] || { echo "red_losses.sh: replay counted $counted of $lost episodes:"; echo "$replay"; exit 1; }
echo "$replay" | grep -q "| pursuit | " || { echo "red_losses.sh: no pursuit role in:"; echo "$replay"; exit 1; }

if err=$(python3 research/red_losses.py "$work/eval" --replay matrix --wingman "$wingman" 2>&1); then
  echo "red_losses.sh: a replay flown with another red spec was accepted:"; echo "$err"; exit 1
fi
echo "$err" | grep -q "does not match the eval" || { echo "red_losses.sh: unclear error: $err"; exit 1; }
echo "red_losses.sh: ok ($lost of 12 episodes lost a red)"
