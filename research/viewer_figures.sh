#!/usr/bin/env bash
# The replay viewer's figures in the README: the size of replay.html for 300-s 3v2
# engagements and their time to first frame in headless Chromium (median of 5 loads).
# Needs a build (scripts/build.sh). Writes into out/viewer-figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/viewer-figures
# every UAV flies the whole 300 s (the largest page a 3v2 can give) ...
build/wingman simulate --scenario 3v2 --red straight --blue straight --seed 9009 --time-limit 300 --out "$out/straight" > /dev/null
# ... and a matrix-game 3v2 that ends in a standoff at 300 s, with removals
build/wingman simulate --scenario 3v2 --red matrix --blue matrix --seed 9009 --time-limit 300 --out "$out/matrix" > /dev/null
# ... and the shipped team's first report episode
build/wingman simulate --scenario 3v2 --red team+shield --blue matrix --seed 9001 --time-limit 300 --out "$out/team" > /dev/null
for d in straight matrix team; do
  python3 -c "import json,sys; s=json.load(open('$out/$d/summary.json')); print('$d:', s['outcome'], 'after', s['duration_s'], 's')"
done
(cd web && node measure.mjs "../$out/straight/replay.html" "../$out/matrix/replay.html" "../$out/team/replay.html")
