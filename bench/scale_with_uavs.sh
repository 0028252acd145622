#!/usr/bin/env bash
# How the cost of an engagement grows with the number of UAVs (issue 32, item 5):
# the shipped team, pure and behind the shield, against the matrix game in each
# scenario, EPISODES episodes at one time limit on one worker thread. Prints per
# scenario the wall time, the decisions made (every live UAV decides once per
# decision period, both sides), the microseconds per decision, and the wall time
# per flown second of engagement (in ms), less the fixed cost of a run (start-up, loading the
# models: an eval of one 1 s episode, timed first); the shield's cost is the ratio of
# its rows to the pure ones. The machine is noisy: compare rows of one run.
#
#   bench/scale_with_uavs.sh [EPISODES] [TIME_LIMIT_S] [SCENARIOS]
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-10}
limit=${2:-60}
scenarios=${3:-1v2,2v3,2v2,4v4,8v8,16v16}
wingman=${WINGMAN:-build/wingman}
[ -x "$wingman" ] || { echo "scale_with_uavs: $wingman not found (run scripts/build.sh)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
period=$("$wingman" config | sed -n 's/^decision_period_s = \([0-9.]*\).*/\1/p')
echo "| scenario | red | episodes | wall s | decisions | µs per decision | ms per flown s |"
echo "|---|---|---|---|---|---|---|"
timed() {  # seconds one eval takes
  local start end
  start=$(date +%s.%N)
  "$wingman" eval "$@" > /dev/null 2>&1
  end=$(date +%s.%N)
  python3 -c "import sys; print(float(sys.argv[2]) - float(sys.argv[1]))" "$start" "$end"
}
declare -A fixed
for red in team team+shield; do
  fixed[$red]=$(timed --scenarios 1v1 --time-limits 1 --episodes 1 --seed 770001 --blue matrix --red "$red" --jobs 1 \
    --out "$work/fixed-$red")
done
IFS=, read -ra list <<< "$scenarios"
for s in "${list[@]}"; do
  for red in team team+shield; do
    out="$work/$s-$red"
    start=$(date +%s.%N)
    "$wingman" eval --scenarios "$s" --time-limits "$limit" --episodes "$episodes" --seed 770001 --blue matrix \
      --red "$red" --jobs 1 --out "$out" > /dev/null 2>&1
    end=$(date +%s.%N)
    python3 - "$out/episodes.csv" "$s" "$red" "$episodes" "$start" "$end" "$period" "${fixed[$red]}" <<'PY'
import csv, sys
path, scenario, red, episodes, start, end, period, fixed = sys.argv[1:]
wall, period = float(end) - float(start) - float(fixed), float(period)
n_red, n_blue = (int(x) for x in scenario.split("v"))
flown, decisions, seen = 0.0, 0, set()
removals = {}
for r in csv.DictReader(open(path)):
    key = r["seed"]
    if key not in seen:
        seen.add(key)
        flown += float(r["duration_s"])
        removals[key] = (float(r["duration_s"]), [])
    if r["removal_t_s"]:
        removals[key][1].append(float(r["removal_t_s"]))
for duration, times in removals.values():
    steps = int(round(duration / period))
    alive = n_red + n_blue
    # every UAV decides each period until it is removed
    decisions += alive * steps - sum(max(0, steps - int(round(t / period))) for t in times)
print(f"| {scenario} | {red} | {episodes} | {wall:.1f} | {decisions} | {1e6 * wall / max(decisions, 1):.0f} | "
      f"{1e3 * wall / max(flown, 1e-9):.3f} |")
PY
  done
done
