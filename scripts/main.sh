#!/usr/bin/env bash
# Sets everything up, builds, and runs the main job: the paper's Tables II-IV.
# The shipped red team (`team+shield`: every red UAV flies models/team.pt, the
# pursuer the recipe (docs/recipe.md) chose on validation seeds, against its nearest live
# blue, behind the safety shield) against the
# matrix-game blue team in 2v1, 2v2 and 3v2, 100 episodes at each of 60, 180 and 300 s, on
# the report seeds 10001-10100 (never used to train or to choose anything), written to
# out/report/ (report.md with the tables, loss causes and plots, report.html with the
# tables and each scenario's first episode in the browser replay viewer, winrates.json/.md,
# episodes.csv, per scenario replay.html and a Tacview replay). Then the same table for the
# paper's design behind the same shield (`team-paper+shield`, Table I's roles flying
# models/team-pursuit.pt and models/team-bait.pt) into out/report-roles/, for the shipped
# team without its shield into out/report-no-roles-pure/, and for the paper's roles as the
# pure policy (no shield) into out/report-pure/; then the ablations (a random-weights network
# behind the shield, the matrix game flying red) and their table, out/ablations.md. Extra
# arguments go to every eval.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
WINGMAN_TARGETS=wingman scripts/build.sh  # only what the main job runs
# fly only the bytes that were shipped (their provenance is inside each file)
(cd models && sha256sum --check --quiet SHA256SUMS) || {
  echo "main: error: a shipped model differs from models/SHA256SUMS (expected the committed files)" >&2
  exit 1
}
main_table() {
  build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes 100 --seed 10001 \
    --blue matrix "$@"
}
main_table --red team+shield --out out/report "$@"
main_table --red team-paper+shield --out out/report-roles "$@"
main_table --red team --out out/report-no-roles-pure "$@"
main_table --red team-paper --out out/report-pure "$@"
# The ablations (docs/experiments/shield-teacher.md): what the network adds to the shield
# (a network with seeded random weights and no training, behind the same shield) and what
# both add to the matrix game (the matrix game flying red), then one table of the four
build/wingman model init --config configs/paper.toml --seed 1 --out out/random-weights.pt --force
main_table --red "team:out/random-weights.pt+shield" --out out/report-random-shielded "$@"
main_table --red matrix --out out/report-matrix-red "$@"
scripts/ablation_table.py out/report out/report-no-roles-pure out/report-random-shielded out/report-matrix-red \
  | tee out/ablations.md
