#!/usr/bin/env bash
# research/compare_setups.py: on hand-made eval records with known counts (two red removals in
# one episode, a blue's removal, tied wins), on two real small evals (the files wingman
# writes), its exact rank-sum test on known values, and one clear error line for each bad input
# (argparse's own errors included).
# Usage: compare_setups.sh WINGMAN_BINARY SOURCE_DIR
set -euo pipefail
wingman=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_compare_setups.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "compare_setups.sh: $*"; exit 1; }

# fixture NAME WIN60 WIN300 LOSE300 SEED: four episodes per cell; at 60 s seed 1 loses both reds
# and seed 2 one, at 300 s only a blue is removed
fixture() {
  mkdir -p "$work/$1"
  cat > "$work/$1/winrates.json" <<JSON
{"red": "x", "blue": "matrix", "seed": $5, "rows": [
 {"scenario": "2v2", "time_limit_s": 60.0, "episodes": 4, "win": $2, "standoff": $((4 - $2)), "lose": 0},
 {"scenario": "2v2", "time_limit_s": 300.0, "episodes": 4, "win": $3, "standoff": $((4 - $3 - $4)), "lose": $4}]}
JSON
  cat > "$work/$1/episodes.csv" <<CSV
scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause
2v2,60,1,standoff,60.0,20.0,red0,blue0,intercepted_by_target
2v2,60,1,standoff,60.0,30.0,red1,blue1,intercepted_by_target
2v2,60,2,standoff,60.0,40.0,red1,blue0,intercepted_by_other
2v2,60,3,win,50.0,45.0,blue0,red0,intercepted_by_target
2v2,300,4,win,50.0,45.0,blue1,red1,intercepted_by_target
CSV
}
fixture f1 3 4 0 7
fixture f2 2 3 1 7
fixture f3 2 4 0 7
fixture g1 1 3 1 7
fixture other-seed 1 3 1 8

out=$(python3 research/compare_setups.py --cell 2v2@60 a="$work/f1,$work/f2" b="$work/f3,$work/g1")
expect() { echo "$out" | grep -qxF -- "$1" || fail "expected the line '$1' in:
$out"; }
expect "| a | f1 | 3/1/0 | 4/0/0 | 2, 4 |"
expect "| a | f2 | 2/2/0 | 3/0/1 | 2, 4 |"
expect "| b | g1 | 1/3/0 | 3/0/1 | 2, 4 |"
# wins 3,2 against 2,1: mid-ranks 4, 2.5 against 2.5, 1; 2 of the 6 splits reach 6.5
expect "- 2v2@60 wins: a [3, 2] (mean 2.5), b [2, 1] (mean 1.5); one-sided exact rank-sum p that a wins more = 0.3333"
# losses 0,1 against 0,1: mid-ranks 1.5, 3.5 each side; 5 of the 6 splits reach 5
expect "- 2v2@300: losses a [0, 1] (1), b [0, 1] (1); one-sided exact rank-sum p that a loses more = 0.8333"

# the exact test: five above five is 1 of 252 splits; all tied is every split
python3 - <<'PY' || fail "permutation test gives wrong values"
import sys
sys.path.insert(0, "research")
from compare_setups import permutation_p, mid_ranks
assert abs(permutation_p([5, 6, 7, 8, 9], [0, 1, 2, 3, 4]) - 1 / 252) < 1e-12
assert permutation_p([0, 1, 2, 3, 4], [5, 6, 7, 8, 9]) == 1.0
assert permutation_p([3, 3], [3, 3]) == 1.0
assert abs(permutation_p([4, 2], [3, 1]) - 2 / 6) < 1e-12  # {4,3}, {4,2} of six pairs
assert abs(permutation_p([1, 1], [1, 0]) - 3 / 6) < 1e-12  # ranks 3, 3, 3, 1: the three pairs without the 0
assert mid_ranks([3, 1, 3, 2]) == [3.5, 1.0, 3.5, 2.0]
PY

# real evals: the files wingman writes are read
"$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes 3 --seed 5201 --blue matrix \
  --red team --out "$work/a" > /dev/null 2>&1
"$wingman" eval --scenarios 2v2 --time-limits 60,300 --episodes 3 --seed 5201 --blue matrix \
  --red team:models/pursuit.pt --out "$work/b" > /dev/null 2>&1
"$wingman" eval --scenarios 2v1 --time-limits 60 --episodes 2 --seed 5201 --blue matrix \
  --red team --out "$work/c" > /dev/null 2>&1
real=$(python3 research/compare_setups.py --cell 2v2@300 x="$work/a" y="$work/b")
[ "$(echo "$real" | grep -c '^| [xy] | [ab] | [0-9]*/[0-9]*/[0-9]* | [0-9]*/[0-9]*/[0-9]* | [0-9]*, [0-9]* |$')" -eq 2 ] ||
  fail "expected two model rows of the real evals:
$real"

bad() {  # bad EXPECTED ARGS...: refused with one line holding EXPECTED
  local err
  if err=$(python3 research/compare_setups.py "${@:2}" 2>&1); then fail "accepted ${*:2}"; fi
  echo "$err" | grep -qF -- "$1" || fail "bad error for ${*:2}: $err"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line for ${*:2}: $err"
}
bad "3v2@60: not flown (expected one of 2v2@60, 2v2@300)" --cell 3v2@60 x="$work/a" y="$work/b"
bad "cells 2v1@60, expected 2v2@60, 2v2@300" --cell 2v2@60 x="$work/a" y="$work/c"
bad "missing: not a readable wingman eval directory" --cell 2v2@60 x="$work/a" y="$work/missing"
bad "other-seed: flown from seed 8 against matrix" --cell 2v2@60 x="$work/f1" y="$work/other-seed"
bad "both set-ups are labelled x" --cell 2v2@60 x="$work/f1" x="$work/f2"
bad "expected LABEL=OUT[,OUT...]" --cell 2v2@60 x="$work/f1," y="$work/f2"
bad "the following arguments are required: --cell" x="$work/f1" y="$work/f2"
bad "listed twice (as $work/f1 too" --cell 2v2@60 x="$work/f1" y="$work/f2,$work/./f1"
mkdir -p "$work/not-object" && echo '[]' > "$work/not-object/winrates.json"
bad "not-object: not a readable wingman eval directory" --cell 2v2@60 x="$work/f1" y="$work/not-object"
echo "compare_setups.sh: ok"
