#!/usr/bin/env bash
# Sets everything up, builds, and runs the main job: the paper's Tables II-IV.
# The shipped red team (the role and target allocator flying models/team-pursuit.pt
# and models/team-bait.pt) against the matrix-game blue team in 2v1, 2v2 and 3v2, 100
# episodes at each of 60, 180 and 300 s, written to out/report/ (report.md with
# the tables and plots, winrates.json/.md, one Tacview replay per scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/wingman eval --scenarios 2v1,2v2,3v2 --time-limits 60,180,300 --episodes 100 --seed 1 \
  --red team --blue matrix --out out/report "$@"
