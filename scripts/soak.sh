#!/usr/bin/env bash
# Soak (not in CI; docs/run-folders.md): a paper-preset multi-UAV training turn behind the shield
# for MINUTES (default 60), stopped by SIGTERM as a batch scheduler stops it, then EPISODES
# (default 10000) evaluation episodes of the team behind the shield on 2v2, each process's
# resident memory sampled every 10 s. Reports the growth after warm-up (the first WARMUP_MIN
# minutes, default 5, or a fifth of the run if shorter) as a percentage and per hour from a
# least-squares line, and the files each run wrote (from its manifest).
#   scripts/soak.sh OUT [MINUTES] [EPISODES] [TIME_LIMIT_S]
# e.g. scripts/soak.sh runs/soak            (an hour and 10 000 episodes at 60 s)
#      scripts/soak.sh runs/soak-10 10 2000  (ten minutes)
# Writes OUT/train (the training), OUT/eval, OUT/train-rss.csv, OUT/eval-rss.csv, OUT/soak.md.
# WINGMAN names the binary (default build/wingman).
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "soak: error: expected OUT [MINUTES] [EPISODES] [TIME_LIMIT_S]" >&2
  exit 2
fi
wingman=${WINGMAN:+$(realpath "$WINGMAN")}
out=$(realpath -m "$1")
minutes=${2:-60} episodes=${3:-10000} time_limit=${4:-60}
warmup_min=${WARMUP_MIN:-5}
cd "$(dirname "$0")/.."
wingman=${wingman:-$PWD/build/wingman}
[ -x "$wingman" ] || { echo "soak: error: $wingman is not built" >&2; exit 2; }
report() {  # the table from OUT's samples and manifests
  python3 - "$out" "$minutes" "$episodes" "$1" "$warmup_min" <<'PY' | tee "$out/soak.md"
import csv, json, os, sys
out, minutes, episodes, eval_s, warmup_min = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5])

def growth(name, csv_path, until=float("inf")):
    # (until: the SIGTERM; samples after it are the shutdown, not the run)
    rows = [(float(r["t_s"]), float(r["rss_kib"])) for r in csv.DictReader(open(csv_path)) if float(r["t_s"]) < until]
    if len(rows) < 3:
        return f"| {name} | {len(rows)} samples: too few |  |  |  |  |"
    end = rows[-1][0]
    warm = min(warmup_min * 60, end / 5)
    after = [r for r in rows if r[0] >= warm] or rows[-2:]
    n = len(after)
    mt = sum(t for t, _ in after) / n
    mr = sum(r for _, r in after) / n
    var = sum((t - mt) ** 2 for t, _ in after)
    slope = sum((t - mt) * (r - mr) for t, r in after) / var if var > 0 else 0.0  # KiB per s
    first, last = after[0][1], after[-1][1]
    peak = max(r for _, r in rows)
    low, high = min(r for _, r in after), max(r for _, r in after)
    return (f"| {name} | {len(rows)} over {end:.0f} s | {first / 1024:.1f} MiB at {after[0][0]:.0f} s | "
            f"{last / 1024:.1f} MiB (peak {peak / 1024:.1f}; {low / 1024:.1f}-{high / 1024:.1f} after warm-up) | "
            f"{100 * (last - first) / first:+.2f} % | "
            f"{100 * slope * 3600 / mr:+.2f} %/h |")

def files(run):
    m = json.load(open(os.path.join(out, run, "wingman-run.json")))
    listed = m.get("files") or []
    size = sum(os.path.getsize(os.path.join(out, run, f)) for f in listed if os.path.exists(os.path.join(out, run, f)))
    return f"`{run}`: {len(listed)} files, {size / 2**20:.1f} MiB ({m.get('outcome')})"

if eval_s < 0:  # (a report again: the eval's own wall time, from its report.md)
    import re
    found = re.search(r"episodes in (\d+) s of wall time", open(os.path.join(out, "eval", "report.md")).read())
    eval_s = int(found.group(1)) if found else -1
state = json.load(open(os.path.join(out, "train", "checkpoint", "state.json")))
print(f"# Soak: {minutes:g} min of paper-preset multi-pursuit training behind the shield, "
      f"then {episodes} eval episodes\n")
print(f"Training: {state['env_steps']} env steps, {state['updates']} updates, {state['episodes']} episodes "
      f"(stopped by SIGTERM, exit 143). Eval: {episodes} episodes in {eval_s} s.\n")
print("| process | samples (every 10 s) | RSS after warm-up | RSS at the end | growth after warm-up | trend (least squares) |")
print("|---|---|---|---|---|---|")
print(growth("train", os.path.join(out, "train-rss.csv"), minutes * 60))
print(growth("eval", os.path.join(out, "eval-rss.csv")))
print(f"\nFiles written: {files('train')}; {files('eval')}.")
PY
}
if [ -n "${SOAK_REPORT_ONLY:-}" ]; then  # the table again from a finished soak (eval time unknown: -1)
  report -1
  exit 0
fi
mkdir -p "$out"
[ ! -e "$out/train" ] && [ ! -e "$out/eval" ] || { echo "soak: error: $out already holds a soak (expected a new OUT)" >&2; exit 2; }

pid=""
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null || true' EXIT
# sample PID's VmRSS (KiB) every 10 s into CSV until it ends
sample() {
  local p=$1 csv=$2 t0=$SECONDS
  echo "t_s,rss_kib" > "$csv"
  while kill -0 "$p" 2>/dev/null; do
    local rss
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$p/status" 2>/dev/null || true)
    [ -n "$rss" ] && echo "$((SECONDS - t0)),$rss" >> "$csv"
    sleep 10
  done
}

echo "soak: training for $minutes min into $out/train" >&2
"$wingman" train --config configs/paper.toml --stage multi-pursuit --pursuit models/team-pursuit.pt \
  --bait models/team-bait.pt --set schedule.shield=true --set schedule.multi_steps=1000000000 \
  --out "$out/train" > "$out/train.log" 2>&1 &
pid=$!
sample "$pid" "$out/train-rss.csv" &
sampler=$!
deadline=$((SECONDS + minutes * 60))
while ((SECONDS < deadline)) && kill -0 "$pid" 2>/dev/null; do sleep 5; done
kill -TERM "$pid" 2>/dev/null || true
set +e
wait "$pid"
train_code=$?
set -e
pid=""
wait "$sampler" || true
((train_code == 143)) || { echo "soak: error: the training exited $train_code, not 143 (SIGTERM): $(tail -3 "$out/train.log")" >&2; exit 1; }

echo "soak: $episodes eval episodes (2v2 at $time_limit s, team+shield) into $out/eval" >&2
start=$SECONDS
"$wingman" eval --scenarios 2v2 --time-limits "$time_limit" --episodes "$episodes" --seed 50001 --red team+shield \
  --blue matrix --out "$out/eval" > "$out/eval.log" 2>&1 &
pid=$!
sample "$pid" "$out/eval-rss.csv" &
sampler=$!
set +e
wait "$pid"
eval_code=$?
set -e
pid=""
wait "$sampler" || true
eval_s=$((SECONDS - start))
((eval_code == 0)) || { echo "soak: error: the eval exited $eval_code: $(tail -3 "$out/eval.log")" >&2; exit 1; }

report "$eval_s"
