#!/usr/bin/env bash
# The recipe's teams over training seeds (issue 29, "reproduced, not lucky"): each seed's team
# flown pure and behind the shield, and its 1v1 pursuer pure, against the matrix game on the
# held-out seeds 880001-880100 (100 episodes per cell, 60/180/300 s), then one table per seed
# and the mean and spread over seeds (research/seed_table.py). About 3 minutes a seed on the
# 2-core machine.
#
#   research/recipe_seeds.sh OUT NAME=TEAM_MODEL,PURSUIT_MODEL [NAME=...]
#   research/recipe_seeds.sh out/seeds seed-1=runs/recipe-1/team.pt,runs/recipe-1/06-pursuit-matrix-2/model.pt ...
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { echo "recipe_seeds: $1 (usage: research/recipe_seeds.sh OUT NAME=TEAM_MODEL,PURSUIT_MODEL ...)" >&2; exit 2; }
[ $# -ge 2 ] || usage "expected an output folder and at least one seed"
out=$1
shift
wingman=${WINGMAN:-build/wingman}
[ -x "$wingman" ] || usage "$wingman not found (scripts/build.sh, or WINGMAN=PATH)"
mkdir -p "$out"
names=()
for arg in "$@"; do
  name=${arg%%=*} models=${arg#*=}
  team=${models%%,*} pursuit=${models#*,}
  [ "$name" != "$arg" ] && [ "$team" != "$models" ] || usage "'$arg': expected NAME=TEAM_MODEL,PURSUIT_MODEL"
  for f in "$team" "$pursuit"; do [ -f "$f" ] || usage "'$arg': no such model file $f"; done
  held() { "$wingman" eval --time-limits 60,180,300 --episodes 100 --seed 880001 --blue matrix "$@" >/dev/null; }
  held --scenarios 2v1,2v2,3v2 --red "team:$team" --out "$out/$name-pure"
  held --scenarios 2v1,2v2,3v2 --red "team:$team+shield" --out "$out/$name-shielded"
  held --scenarios 1v1 --red "pursuit:$pursuit" --out "$out/$name-pursuit"
  names+=("$name")
done
python3 research/seed_table.py "$out" "${names[@]}" | tee "$out/seeds.md"
