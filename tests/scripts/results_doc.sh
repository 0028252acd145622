#!/usr/bin/env bash
# scripts/results_doc.py on hand-made winrates.json: the README's block replaced and nothing
# else, docs/results.md's tables and sentences from the figures, the plot, and its bad-input
# errors (one line, nothing written). Usage: results_doc.sh SOURCE_DIR
set -euo pipefail
cd "$1"
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_results_doc.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "results_doc.sh: $*"; exit 1; }
# eval FOLDER RED SCENARIOS WIN STANDOFF LOSE [OVERRIDE_RATE]: every cell at 60/180/300 s alike
eval_folder() {
  local folder=$1 red=$2 scenarios=$3 win=$4 standoff=$5 lose=$6 rate=${7:-}
  mkdir -p "$folder"
  python3 - "$folder" "$red" "$scenarios" "$win" "$standoff" "$lose" "$rate" <<'PY'
import json, sys
folder, red, scenarios, win, standoff, lose, rate = sys.argv[1:]
# eval writes the paper's Tables II-IV into the rows it has (against the matrix game)
paper = {("2v1", 60): (26, 74, 0), ("2v1", 180): (54, 46, 0), ("2v1", 300): (89, 11, 0),
         ("2v2", 60): (11, 89, 0), ("2v2", 180): (27, 73, 0), ("2v2", 300): (65, 35, 0),
         ("3v2", 60): (18, 82, 0), ("3v2", 180): (35, 65, 0), ("3v2", 300): (76, 24, 0)}
rows = []
for s in scenarios.split(","):
    for t in (60, 180, 300):
        row = {"scenario": s, "time_limit_s": float(t), "episodes": 100, "win": int(win) + t // 60,
               "standoff": int(standoff), "lose": int(lose)}
        if (s, t) in paper:
            row["paper"] = dict(zip(("win", "standoff", "lose"), paper[(s, t)]))
        if rate:
            row["shield_override_rate"] = float(rate)
        rows.append(row)
json.dump({"red": red, "blue": "matrix", "seed": 880001 if "heldout" in folder else 10001, "rows": rows},
          open(f"{folder}/winrates.json", "w"))
PY
}
teams=2v1,2v2,3v2
eval_folder "$work/main/report" team+shield $teams 90 5 0 0.031
eval_folder "$work/main/report-no-roles-pure" team $teams 80 3 12
eval_folder "$work/main/report-random-shielded" team:r.pt+shield $teams 20 70 4 0.2
eval_folder "$work/main/report-matrix-red" matrix $teams 40 10 45
eval_folder "$work/main/report-roles" team-paper+shield $teams 85 10 0 0.05
eval_folder "$work/main/report-pure" team-paper $teams 70 10 15
for n in team-shielded team-pure roles-shielded roles-pure; do eval_folder "$work/held/heldout-$n" "$n" $teams 88 2 1 0.04; done
eval_folder "$work/held/heldout-pursuit" pursuit:p.pt 1v1 90 3 0
eval_folder "$work/held/heldout-pursuit-shielded" pursuit:p.pt+shield 1v1 91 3 0 0.01
begin="<!-- results:begin (scripts/results.sh writes this block) -->"
end="<!-- results:end -->"
printf '# Title\n\nabove\n\n%s\nold figures\n%s\n\nbelow\n' "$begin" "$end" > "$work/README.md"
run() {
  python3 scripts/results_doc.py --minutes 7 --main-seconds 150 --main "$work/main" --heldout "$work/held" \
    --results "$work/results.md" --readme "$work/README.md" --plot "$work/plot.png" "$@"
}
run --load 3.2
readme=$(cat "$work/README.md")
grep -q '^above$' <<<"$readme" && grep -q '^below$' <<<"$readme" || fail "the README outside the block changed"
grep -q 'old figures' <<<"$readme" && fail "the README's old block stayed"
# 2v2 at 180 s: paper 27/73/0, shipped 93/5/0 (90 + 180 / 60) with 3.1 %, pure 83/3/12, ...
grep -qF '| 2v2 | 180 s | 27 / 73 / 0 | **93 / 5 / 0** | 3.1 % | 83 / 3 / 12 | 23 / 70 / 4 | 43 / 10 / 45 |' \
  <<<"$readme" || fail "the README's 2v2 180 s row is wrong: $readme"
grep -qF 'the trained one wins 91–95 and loses none, the shield overriding 3.1 %' <<<"$readme" \
  || fail "the README's summary is wrong: $readme"
grep -qF 'the main job took 2.5 min with the build done (load average 3.2 at the start)' <<<"$readme" \
  || fail "the README's main-job time or load is wrong: $readme"
grep -qF 'The load average was 3.2 when they began (the machine was shared' "$work/results.md" \
  || fail "results.md does not say the machine was shared"
grep -qF 'wins 95, waits out 3 and loses 0 of 100 duels at 300 s' <<<"$readme" || fail "the pursuer's sentence is wrong"
grep -qF '| 1v1 | 300 s | 95 / 3 / 0 | 96 / 3 / 0 | 1.0 % |' "$work/results.md" || fail "the pursuer's table is wrong"
grep -qF 'the seeds 880001–880100' "$work/results.md" || fail "the held-out seeds are not named"
[ -s "$work/plot.png" ] || fail "no plot"
# bad input: one line, nothing rewritten
cp "$work/README.md" "$work/README.before"
cp "$work/results.md" "$work/results.before"
expect_error() {
  local what=$1
  shift
  if err=$("$@" 2>&1); then fail "$what: accepted"; fi
  [ "$(echo "$err" | wc -l)" -eq 1 ] || fail "$what: more than one line: $err"
  echo "$err" | grep -q "^results_doc: error: " || fail "$what: $err"
  cmp -s "$work/README.md" "$work/README.before" || fail "$what: the README changed"
  cmp -s "$work/results.md" "$work/results.before" || fail "$what: results.md changed"
}
rm "$work/held/heldout-pursuit/winrates.json"
expect_error "a missing eval" run
eval_folder "$work/held/heldout-pursuit" pursuit:p.pt 1v1 90 3 0
echo '{"rows": [' > "$work/main/report-pure/winrates.json"
expect_error "a broken winrates.json" run
eval_folder "$work/main/report-pure" team-paper $teams 70 10 15
echo '{"rows": null, "red": "x", "seed": 1}' > "$work/main/report-pure/winrates.json"
expect_error "rows that are not a list" run
eval_folder "$work/main/report-pure" team-paper $teams 70 10 15
printf '# no block\n' > "$work/README.md"
cp "$work/README.md" "$work/README.before"
expect_error "a README without the block" run
echo "results_doc.sh: passed"
