#!/usr/bin/env bash
# The gap to the paper's Tables II-IV, by measurement (docs/MODEL.md §19): the
# shipped pure team evaluated under each switch that moves our game toward the
# literal paper, on the report seeds, into out/gap/<switch>/; then one summary
# table, out/gap/gap.md. Extra arguments go to every eval (e.g. --red SPEC).
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/gap
mkdir -p "$out"
declare -A sets=(
  [ours]=""
  [decisions_only]="--set interception.at_decisions_only=true"
  [interceptions_only]="--set outcome.interceptions_only=true"
  [plain_matrix]="--set matrix_game.plain=true"
  [all_three]="--set interception.at_decisions_only=true --set outcome.interceptions_only=true --set matrix_game.plain=true"
)
order=(ours decisions_only interceptions_only plain_matrix all_three)
for name in "${order[@]}"; do
  # shellcheck disable=SC2086
  build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes 100 --seed 9001 \
    --red team-paper --blue matrix ${sets[$name]} "$@" --out "$out/$name" >/dev/null
done
{
  echo "| switch | 2v1 60 s | 2v1 180 s | 2v1 300 s | 2v2 60 s | 2v2 180 s | 2v2 300 s | 3v2 60 s | 3v2 180 s | 3v2 300 s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  echo "| paper | 26/74/0 | 54/46/0 | 89/11/0 | 11/89/0 | 27/73/0 | 65/35/0 | 18/82/0 | 35/65/0 | 76/24/0 |"
  for name in "${order[@]}"; do
    printf '| %s |' "$name"
    grep -E '^\| [0-9]+v[0-9]+ \|' "$out/$name/winrates.md" | awk -F'|' '{gsub(/ /,""); printf " %s/%s/%s |", $5, $6, $7}'
    echo
  done
} > "$out/gap.md"
cat "$out/gap.md"
