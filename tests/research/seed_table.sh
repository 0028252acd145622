#!/usr/bin/env bash
# research/seed_table.py on hand-made winrates.json of two seeds: the rows, the mean and
# spread of the pure losses, the pursuer's table, and its bad-input errors (one line each).
# Usage: seed_table.sh SOURCE_DIR
set -euo pipefail
cd "$1"
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_seed_table.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "seed_table.sh: $*"; exit 1; }
# FOLDER SCENARIO WIN STANDOFF LOSE [RATE]: one cell at 300 s
cell() {
  mkdir -p "$work/$1"
  local rate=${6:+, \"shield_override_rate\": $6}
  echo "{\"red\": \"r\", \"blue\": \"matrix\", \"seed\": 1, \"rows\": [{\"scenario\": \"$2\", \"time_limit_s\": 300.0, \"win\": $3, \"standoff\": $4, \"lose\": $5$rate}]}" \
    > "$work/$1/winrates.json"
}
cell s1-pure 2v2 80 2 18
cell s2-pure 2v2 90 3 7
cell s1-shielded 2v2 99 1 0 0.05
cell s2-shielded 2v2 98 0 2 0.031
cell s1-pursuit 1v1 93 7 0
cell s2-pursuit 1v1 80 0 20
out=$(python3 research/seed_table.py "$work" s1 s2)
grep -qF '| 2v2 | 300 s | 80 / 2 / 18 | 90 / 3 / 7 | 99 / 1 / 0 (5.0 %) | 98 / 0 / 2 (3.1 %) | 12.5 (7–18) | 2 |' <<<"$out" \
  || fail "the 2v2 row is wrong: $out"
grep -qF '| 1v1 | 300 s | 93 / 7 / 0 | 80 / 0 / 20 | 10.0 (0–20) |' <<<"$out" || fail "the pursuer's row is wrong: $out"
bad() {
  if err=$(python3 research/seed_table.py "$@" 2>&1); then fail "accepted '$*'"; fi
  [ "$(echo "$err" | wc -l)" -eq 1 ] || fail "'$*': more than one line: $err"
  echo "$err" | grep -q "^seed_table: error: " || fail "'$*': $err"
}
bad "$work"
bad "$work" s1 s3
cell s2-pure 3v2 90 3 7  # a cell the other seed lacks: one line, no half-written table before it
bad "$work" s1 s2
echo '{"rows": [' > "$work/s2-pure/winrates.json"
bad "$work" s1 s2
echo "seed_table.sh: passed"
