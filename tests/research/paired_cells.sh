#!/usr/bin/env bash
# research/paired_cells.py: on hand-made eval records with known pairs (a red lost in one
# team's episode only, an episode lost only by one, wins that differ), its exact sign test on
# known values, and one clear error line for each bad input.
# Usage: paired_cells.sh SOURCE_DIR
set -euo pipefail
src=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_paired_cells.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "paired_cells.sh: $*"; exit 1; }

mkdir -p "$work/a" "$work/b" "$work/c"
cat > "$work/a/episodes.csv" <<CSV
scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause
2v2,60,1,lose,40.0,20.0,red0,blue0,intercepted_by_target
2v2,60,1,lose,40.0,40.0,red1,blue1,intercepted_by_target
2v2,60,2,standoff,60.0,30.0,red1,blue0,intercepted_by_other
2v2,60,3,standoff,60.0,,,,
2v2,60,4,win,50.0,45.0,blue0,red0,intercepted_by_target
2v2,60,4,win,50.0,50.0,blue1,red0,intercepted_by_target
CSV
cat > "$work/b/episodes.csv" <<CSV
scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause
2v2,60,1,standoff,60.0,20.0,red0,blue0,intercepted_by_target
2v2,60,2,win,55.0,30.0,blue1,red0,intercepted_by_target
2v2,60,2,win,55.0,55.0,blue0,red0,intercepted_by_target
2v2,60,3,win,58.0,50.0,blue1,red0,intercepted_by_target
2v2,60,3,win,58.0,58.0,blue0,red1,intercepted_by_target
2v2,60,4,win,50.0,45.0,blue0,red0,intercepted_by_target
2v2,60,4,win,50.0,50.0,blue1,red0,intercepted_by_target
CSV
# seed 1: both lose a red, only a loses the episode; seed 2: only a loses a red; seeds 2, 3 won only by b
out=$(python3 research/paired_cells.py a="$work/a" b="$work/b")
expect() { echo "$out" | grep -qxF -- "$1" || fail "expected the line '$1' in:
$out"; }
expect "| 2v2@60 | 1/2/1 | 3/1/0 | 2, 3 of 4 | 1 / 0 (0.5) | 1 / 0 (0.5) | 2 / 0 (0.25) |"

python3 - <<'PY' || fail "the sign test gives wrong values"
import sys
sys.path.insert(0, "research")
from paired_cells import sign_p
assert sign_p(0, 0) == 1.0
assert sign_p(11, 0) == 1 / 2048
assert abs(sign_p(8, 2) - 56 / 1024) < 1e-12  # C(10,8)+C(10,9)+C(10,10) = 45+10+1
assert sign_p(0, 5) == 1.0
PY

# bad input: one clear line, non-zero exit
bad() {
  local want=$1; shift
  if msg=$(python3 research/paired_cells.py "$@" 2>&1); then fail "accepted $*"; fi
  echo "$msg" | grep -qF -- "$want" || fail "for $*: expected '$want' in: $msg"
}
bad "expected NAME=OUT" a="$work/a" "$work/b"
bad "not a readable wingman episodes.csv" a="$work/a" b="$work/missing"
head -4 "$work/b/episodes.csv" > "$work/c/episodes.csv"   # seeds 1 and 2 only
bad "flew different seeds in 2v2@60" a="$work/a" b="$work/c"
sed 's/^2v2,60/2v2,300/' "$work/b/episodes.csv" > "$work/c/episodes.csv"
bad "flew different cells" a="$work/a" b="$work/c"
echo "paired_cells.sh: ok"
