#!/usr/bin/env bash
# Re-measures every figure of the README and docs/results.md on the current commit, with the
# shipped models, and rewrites both (docs/results.md whole, the README's block between its
# `results:` markers) and docs/winrate-vs-time.png. About 10 minutes on the 2-core machine.
#
#   scripts/results.sh [OUT]      # eval folders under OUT (default out/results)
#
# What it flies (red against the matrix-game blue team, 100 episodes per cell):
# - the main job (scripts/main.sh: report seeds 10001-10100, 2v1/2v2/3v2 at 60/180/300 s);
# - on the held-out seeds 880001-880100, which trained and chose nothing: the shipped team pure
#   and behind the shield, the paper's roles both ways, and the 1v1 pursuer.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/results}
# the figures must be the committed code's: nothing but the documents this script writes may differ
# (untracked files too: the build globs some folders)
outputs=(':!README.md' ':!docs/results.md' ':!docs/winrate-vs-time.png')
if ! git diff --quiet HEAD -- . "${outputs[@]}" || [ -n "$(git status --porcelain --untracked-files=normal -- . "${outputs[@]}")" ]; then
  echo "results: error: the working tree differs from HEAD (expected only README.md, docs/results.md and docs/winrate-vs-time.png changed): commit first" >&2
  exit 1
fi
start=$(date +%s)
scripts/setup.sh
WINGMAN_TARGETS=wingman scripts/build.sh
# how busy the machine is as the evals begin (the timings count only on an idle one)
load=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || true)
start_main=$(date +%s)
scripts/main.sh  # the main job into out/report* (its setup and build are done by now)
main_seconds=$(( $(date +%s) - start_main ))
mkdir -p "$out"
heldout() {
  build/wingman eval --time-limits 60,180,300 --episodes 100 --seed 880001 --blue matrix "$@"
}
heldout --scenarios 2v1,2v2,3v2 --red team+shield --out "$out/heldout-team-shielded"
heldout --scenarios 2v1,2v2,3v2 --red team --out "$out/heldout-team-pure"
heldout --scenarios 2v1,2v2,3v2 --red team-paper+shield --out "$out/heldout-roles-shielded"
heldout --scenarios 2v1,2v2,3v2 --red team-paper --out "$out/heldout-roles-pure"
heldout --scenarios 1v1 --red pursuit:models/pursuit.pt --out "$out/heldout-pursuit"
heldout --scenarios 1v1 --red pursuit:models/pursuit.pt+shield --out "$out/heldout-pursuit-shielded"
minutes=$(( ($(date +%s) - start + 59) / 60 ))
scripts/results_doc.py --minutes "$minutes" --main-seconds "$main_seconds" ${load:+--load "$load"} --main out --heldout "$out" \
  --results docs/results.md --readme README.md --plot docs/winrate-vs-time.png
echo "results: docs/results.md, the README's tables and docs/winrate-vs-time.png rewritten (${minutes} min)" >&2
