#!/usr/bin/env bash
# One table of red teams against the matrix game, every cell of the main job
# (2v1, 2v2, 3v2 at 60, 180, 300 s): red's win/standoff/lose per cell and the
# worst cell's losses. How the levers of docs/MODEL.md §18 and §20 are compared.
#   research/lever_table.sh SEED EPISODES OUT NAME=SPEC [NAME=SPEC ...]
# e.g. research/lever_table.sh 5001 200 out/levers shipped=team shipped+shield=team+shield
# evaluates each SPEC (a --red spec) on seeds SEED.. into OUT/NAME/ and writes OUT/table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 4 ]; then
  echo "lever_table: error: expected SEED EPISODES OUT NAME=SPEC..., got $# arguments" >&2
  exit 2
fi
seed=$1 episodes=$2 out=$3
shift 3
mkdir -p "$out"
table="$out/table.md.tmp"
{
  echo "| red | 2v1 60 s | 2v1 180 s | 2v1 300 s | 2v2 60 s | 2v2 180 s | 2v2 300 s | 3v2 60 s | 3v2 180 s | 3v2 300 s | worst losses |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} > "$table"
for pair in "$@"; do
  name=${pair%%=*} spec=${pair#*=}
  if [ "$name" = "$pair" ] || [ -z "$name" ]; then
    echo "lever_table: error: '$pair' is not NAME=SPEC" >&2
    exit 2
  fi
  build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes "$episodes" --seed "$seed" \
    --red "$spec" --blue matrix --out "$out/$name" >/dev/null
  printf '| %s (`%s`) |' "$name" "$spec" >> "$table"
  grep -E '^\| [0-9]+v[0-9]+ \|' "$out/$name/winrates.md" |
    awk -F'|' '{gsub(/ /,""); printf " %s/%s/%s |", $5, $6, $7; if ($7 > worst) worst = $7} END {printf " %d |\n", worst}' >> "$table"
done
mv "$table" "$out/table.md"
cat "$out/table.md"
