#!/usr/bin/env bash
# scripts/compare_setups.py end to end: two small evals (2v2 at 60 and 300 s, a few
# episodes) compared as two set-ups; its table against the evals' own records, its exact
# rank-sum test on known values, and one clear error for a cell not flown and for evals
# of different cells.
# Usage: compare_setups.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
wingman=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_compare_setups.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "compare_setups.sh: $*"; exit 1; }

"$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes 4 --seed 5201 --blue matrix \
  --red team-no-roles --out "$work/a" > /dev/null
"$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes 4 --seed 5201 --blue matrix \
  --red team-no-roles:models/pursuit.pt --out "$work/b" > /dev/null
"$wingman" eval --scenarios 2v1 --time-limits 60 --episodes 2 --seed 5201 --blue matrix \
  --red team-no-roles --out "$work/c" > /dev/null

out=$(python3 scripts/compare_setups.py --cell 2v2@60 x="$work/a" y="$work/b")
# one row per model, and the every-red-alive count read from episodes.csv
alive=$(python3 -c '
import csv, sys
lost = {(r["time_limit_s"], r["seed"]) for r in csv.DictReader(open(sys.argv[1])) if r["victim"].startswith("red")}
print(", ".join(str(4 - sum(1 for t, _ in lost if float(t) == limit)) for limit in (60, 300)))' "$work/a/episodes.csv")
echo "$out" | grep -q "^| x | a | .* | $alive |$" || fail "row of a (every red alive $alive) missing:
$out"
[ "$(echo "$out" | grep -c '^| [xy] |')" -eq 2 ] || fail "expected two model rows:
$out"
echo "$out" | grep -q "^- 2v2@300: losses x \[[0-9]*\] ([0-9]*), y \[[0-9]*\] ([0-9]*); .* p that x loses more = " || fail "no loss line:
$out"
echo "$out" | grep -q "^- 2v2@60 wins: x \[[0-9]*\] (mean .*), y \[[0-9]*\] .* p that x wins more = " || fail "no test line:
$out"

# the exact test: five above five is 1 of 252 splits; all tied is every split
python3 - <<'PY' || fail "permutation test gives wrong values"
import sys
sys.path.insert(0, "scripts")
from compare_setups import permutation_p, mid_ranks
assert abs(permutation_p([5, 6, 7, 8, 9], [0, 1, 2, 3, 4]) - 1 / 252) < 1e-12
assert permutation_p([0, 1, 2, 3, 4], [5, 6, 7, 8, 9]) == 1.0
assert permutation_p([3, 3], [3, 3]) == 1.0
assert abs(permutation_p([4, 2], [3, 1]) - 2 / 6) < 1e-12  # {4,3}, {4,2} of six pairs
assert mid_ranks([3, 1, 3, 2]) == [3.5, 1.0, 3.5, 2.0]
PY

if err=$(python3 scripts/compare_setups.py --cell 3v2@60 x="$work/a" y="$work/b" 2>&1); then fail "accepted a cell not flown"; fi
echo "$err" | grep -q "3v2@60: not flown (expected one of 2v2@60, 2v2@300)" || fail "bad error: $err"
if err=$(python3 scripts/compare_setups.py --cell 2v2@60 x="$work/a" y="$work/c" 2>&1); then fail "accepted evals of other cells"; fi
echo "$err" | grep -q "cells 2v1@60, expected 2v2@60, 2v2@300" || fail "bad error: $err"
if err=$(python3 scripts/compare_setups.py --cell 2v2@60 x="$work/a" y="$work/missing" 2>&1); then fail "accepted a missing eval"; fi
echo "$err" | grep -q "missing: not a readable wingman eval directory" || fail "bad error: $err"
echo "compare_setups.sh: ok"
