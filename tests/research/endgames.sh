#!/usr/bin/env bash
# research/endgames.py: on hand-made eval records with known endgames (one that loses a red,
# one long, one never reached, a standoff with one blue down), and its bad-input errors.
# Usage: endgames.sh SOURCE_DIR
set -euo pipefail
cd "$1"
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_endgames.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "endgames.sh: $*"; exit 1; }
cat > "$work/episodes.csv" <<CSV
scenario,time_limit_s,seed,outcome,duration_s,removal_t_s,victim,by,cause
2v2,300,1,win,40.0,20.0,blue0,red0,intercepted_by_target
2v2,300,1,win,40.0,30.0,red1,blue1,intercepted_by_target
2v2,300,1,win,40.0,40.0,blue1,red0,intercepted_by_target
2v2,300,2,win,110.0,10.0,blue1,red1,intercepted_by_target
2v2,300,2,win,110.0,110.0,blue0,red0,intercepted_by_target
2v2,300,3,win,50.0,5.0,red0,blue0,intercepted_by_target
2v2,300,3,win,50.0,20.0,blue0,red1,intercepted_by_target
2v2,300,3,win,50.0,50.0,blue1,red1,intercepted_by_target
2v2,300,4,standoff,300.0,250.0,blue0,red0,intercepted_by_target
2v2,60,1,standoff,60.0,,,,
CSV
# seed 1: endgame 20 s, loses a red; seed 2: 100 s, long; seed 3: a red fell first; seed 4: 50 s, a standoff
out=$(python3 research/endgames.py "$work" --cell 2v2@300)
want="2v2@300: 4 episodes, 2 lost a red; 3 reach the endgame with every red alive, 1 of them lose a red in it; median endgame 50.0 s; 1 endgames longer than 60 s, 0 of them lose a red; 1 of 1 standoffs end with one blue down and every red alive"
[ "$out" = "$want" ] || fail "expected '$want', got '$out'"
out=$(python3 research/endgames.py "$work" --cell 2v2@300 --long 15)
echo "$out" | grep -qF "3 endgames longer than 15 s, 1 of them lose a red" || fail "--long 15: $out"
bad() {
  local want=$1; shift
  if msg=$(python3 research/endgames.py "$@" 2>&1); then fail "accepted $*"; fi
  echo "$msg" | grep -qF -- "$want" || fail "for $*: expected '$want' in: $msg"
}
bad "expected SCENARIO@TIME_LIMIT" "$work" --cell 2v2
bad "no episodes in 3v2@300" "$work" --cell 3v2@300
bad "not a readable wingman episodes.csv" "$work/missing"
echo "endgames.sh: ok"
