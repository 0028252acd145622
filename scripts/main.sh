#!/usr/bin/env bash
# Sets everything up, builds, and runs the main job: the paper's Tables II-IV.
# The shipped red team (the role and target allocator flying models/team-pursuit.pt
# and models/team-bait.pt, behind the safety shield) against the matrix-game blue
# team in 2v1, 2v2 and 3v2, 100 episodes at each of 60, 180 and 300 s, on the report
# seeds 9001-9100 (never used to train or to choose anything), written to out/report/
# (report.md with the tables, loss causes and plots, report.html with the tables and
# each scenario's first episode in the browser replay viewer, winrates.json/.md,
# episodes.csv, per scenario replay.html and a Tacview replay). Then the same table for the pure policy (no
# shield) into out/report-pure/. Extra arguments go to both evals.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# a model file is code to LibTorch's loader: fly only the bytes that were shipped
(cd models && sha256sum --check --quiet SHA256SUMS) || {
  echo "main: error: a shipped model differs from models/SHA256SUMS (expected the committed files)" >&2
  exit 1
}
build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes 100 --seed 9001 \
  --red team+shield --blue matrix --out out/report "$@"
build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes 100 --seed 9001 \
  --red team --blue matrix --out out/report-pure "$@"
