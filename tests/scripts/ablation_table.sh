#!/usr/bin/env bash
# scripts/ablation_table.py: two hand-made winrates.json (one missing a cell) into one
# table, and its bad-input errors. Usage: ablation_table.sh SOURCE_DIR
set -euo pipefail
cd "$1"
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_ablation.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "ablation_table.sh: $*"; exit 1; }
mkdir -p "$work/a" "$work/b" "$work/bad"
cat > "$work/a/winrates.json" <<'JSON'
{"red": "team+shield", "blue": "matrix", "seed": 1, "rows": [
 {"scenario": "2v2", "time_limit_s": 300, "win": 90, "standoff": 8, "lose": 2},
 {"scenario": "2v1", "time_limit_s": 60, "win": 30, "standoff": 70, "lose": 0}]}
JSON
cat > "$work/b/winrates.json" <<'JSON'
{"red": "matrix", "blue": "matrix", "seed": 1, "rows": [
 {"scenario": "2v1", "time_limit_s": 60, "win": 5, "standoff": 90, "lose": 5}]}
JSON
echo '{"rows": []' > "$work/bad/winrates.json"
out=$(python3 scripts/ablation_table.py "$work/a" "$work/b")
want='| red | 2v1 60 s | 2v2 300 s |
|---|---|---|
| `team+shield` | 30/70/0 | 90/8/2 |
| `matrix` | 5/90/5 | – |'
[ "$out" = "$want" ] || fail "expected
$want
got
$out"
for args in "" "$work/bad" "$work/none"; do
  # shellcheck disable=SC2086
  if err=$(python3 scripts/ablation_table.py $args 2>&1); then fail "accepted '$args'"; fi
  [ "$(echo "$err" | wc -l)" -eq 1 ] || fail "'$args': more than one line: $err"
  echo "$err" | grep -q "^ablation_table: " || fail "'$args': $err"
done
echo "ablation_table.sh: passed"
