#!/usr/bin/env bash
# Writes models/README.md from the shipped models themselves: what each is and who
# flies it (below), then each file's chain from random weights as `wingman model
# info` prints it from the provenance inside the file. Run it after replacing a
# model (scripts/build.sh first); SHA256SUMS is rewritten too.
#
#   scripts/models_readme.sh [WINGMAN]
set -euo pipefail
cd "$(dirname "$0")/.."
wingman=${1:-build/wingman}
[ -x "$wingman" ] || { echo "models_readme: $wingman not found (run scripts/build.sh)" >&2; exit 1; }
declare -A what=(
  [team.pt]="the shipped team's pursuer: the recipe's choice among the teacher turn's models, flown pure on validation seeds"
  [team-pursuit.pt]="the pursuer after the multi-UAV turn in the paper's roles"
  [team-bait.pt]="the bait after the multi-UAV turn in the paper's roles"
  [pursuit.pt]="the 1v1 pursuer after the matrix stages and the imitation turn (the shield as the expert)"
  [bait.pt]="the 1v1 bait after the matrix stages"
  [pursuit-basic.pt]="the 1v1 pursuer after basic training (pursuit-mixed)"
)
declare -A used=(
  [team.pt]='`team`, `team+shield` (the main job'"'"'s shipped team), `team-extend`'
  [team-pursuit.pt]='`team-paper` (the paper'"'"'s Table I roles)'
  [team-bait.pt]='`team-paper`'
  [pursuit.pt]='`pursuit:models/pursuit.pt`'
  [bait.pt]='`bait:models/bait.pt`'
  [pursuit-basic.pt]='`pursuit:models/pursuit-basic.pt`'
)
files=(team.pt team-pursuit.pt team-bait.pt pursuit.pt bait.pt pursuit-basic.pt)
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
{
  echo "# Shipped models"
  echo
  echo "Written by \`scripts/models_readme.sh\` from the files' own provenance; do not edit by hand."
  echo "Every model here comes out of one run of the recipe (\`docs/recipe.md\`):"
  echo
  echo '```sh'
  seed=$("$wingman" model info models/team.pt | sed -n 's/.*stage teacher, commit [^,]*, seed \([0-9]*\),.*/\1/p' | head -1)
  echo "build/wingman train --recipe team --config configs/paper.toml --seed ${seed:-?} --out runs/recipe-${seed:-?}"
  echo '```'
  echo
  echo "| file | what it is | flown by | digest |"
  echo "|---|---|---|---|"
  for f in "${files[@]}"; do
    [ -f "models/$f" ] || { echo "models_readme: models/$f is missing" >&2; exit 1; }
    digest=$("$wingman" model info "models/$f" | head -1 | sed -n 's/.*, digest \([0-9a-f]*\),.*/\1/p')
    echo "| \`$f\` | ${what[$f]} | ${used[$f]} | \`$digest\` |"
  done
  echo
  echo "Each chain below is \`wingman model info models/FILE\`: every stage from random weights,"
  echo "with its commit, training seed, settings digest, steps, wall time on the machine that ran it"
  echo "(the 2-core development machine) and the digest of the model it started from."
  for f in "${files[@]}"; do
    echo
    echo "## \`$f\`"
    echo
    echo '```'
    "$wingman" model info "models/$f"
    echo '```'
  done
} > "$tmp"
mv "$tmp" models/README.md
(cd models && sha256sum -- *.pt > SHA256SUMS)
echo "models_readme: wrote models/README.md and models/SHA256SUMS (${#files[@]} models)" >&2
