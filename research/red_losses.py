#!/usr/bin/env python3
"""Where a red team's UAVs are lost, read from an eval's episodes.csv (docs/MODEL.md §18).

    research/red_losses.py OUT_DIR                       # per cell: episodes with every red alive,
                                                        # mean time of the first blue's removal
    research/red_losses.py OUT_DIR --replay SPEC --cell 2v2@300
        # also flies again (build/wingman simulate) every episode of that cell that lost a
        # red, with SPEC as the red team against the matrix game, and counts the first red to
        # fall by its role and target at the last decision before its removal (from the
        # replay's decision labels), and by whether a blue had fallen before it

OUT_DIR is a `wingman eval --out` directory; --replay must name the red spec (and --set
options, after --) that eval flew. Needs a build.
"""
import argparse
import collections
import csv
import json
import os
import re
import subprocess
import sys
import tempfile


def read_cells(out_dir):
    """Per (scenario, time limit): its seeds, and by seed the first blue removal's time and the
    first red removal's (victim, time); a seed absent from "first_red" kept every red."""
    cells = collections.defaultdict(lambda: {"seeds": set(), "first_blue": {}, "first_red": {}})
    with open(os.path.join(out_dir, "episodes.csv")) as f:
        for row in csv.DictReader(f):
            cell = cells[(row["scenario"], float(row["time_limit_s"]))]
            seed = int(row["seed"])
            cell["seeds"].add(seed)
            victim = row["victim"]
            if victim.startswith("red"):
                t = float(row["removal_t_s"])
                if seed not in cell["first_red"] or t < cell["first_red"][seed][1]:
                    cell["first_red"][seed] = (victim, t)
            elif victim.startswith("blue"):
                t = float(row["removal_t_s"])
                cell["first_blue"][seed] = min(t, cell["first_blue"].get(seed, t))
    return cells


def replay_data(replay_html):
    """The replay's data (src/io/replay_html.cc): "uavs", "decisions" ({"t", "target", "role"}), ..."""
    page = open(replay_html).read()
    found = re.search(r'<script type="application/json" class="wingman-replay">(.*?)</script>', page, re.S)
    if found is None:
        sys.exit(f"red_losses: error: {replay_html} holds no wingman-replay data")
    return json.loads(found.group(1))


def first_red_to_fall(episode_dir, expected):
    """Classifies the first red removal of a simulated episode; `expected` is (victim, t) from the eval."""
    summary = json.load(open(os.path.join(episode_dir, "summary.json")))
    data = replay_data(os.path.join(episode_dir, "replay.html"))
    names = [u["name"] for u in data["uavs"]]
    labels = data["decisions"]
    removal = next((e for e in summary["events"] if e["target"].startswith("red")), None)
    replayed = (removal["target"], removal["t_s"]) if removal else None
    if replayed is None or replayed[0] != expected[0] or abs(replayed[1] - expected[1]) > 0.05:
        sys.exit(f"red_losses: error: the replay of {episode_dir} does not match the eval (eval: {expected[0]} at "
                 f"{expected[1]:g} s, replay: {replayed}); fly it with the eval's red spec and --set options")
    victim, t = replayed
    k = names.index(victim)
    last = max(n for n, td in enumerate(labels["t"]) if td < t - 1e-6)  # the decision before, not at, the removal
    role = labels["role"][last][k] or "none"
    target = labels["target"][last][k]
    by_target = target is not None and target >= 0 and names[target] == removal["by"]
    blue_fell_before = any(e["target"].startswith("blue") and e["t_s"] < t for e in summary["events"])
    return (
        "after a blue fell" if blue_fell_before else "while both blues fly",
        role,
        "by its own target" if by_target else "by another blue",
        removal["kind"],
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="options after -- (e.g. -- --set k=v) go to simulate, with --replay")
    ap.add_argument("out_dir")
    ap.add_argument("--replay", metavar="SPEC", help="the red spec the eval flew")
    ap.add_argument("--cell", default="2v2@300", help="SCENARIO@TIME_LIMIT to replay (default 2v2@300)")
    ap.add_argument("--wingman", default="build/wingman")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)  # argparse would take "--set" as its own option
    args = ap.parse_args(argv[:split])
    simulate_options = argv[split + 1:]

    cells = read_cells(args.out_dir)
    print("| cell | episodes | every red alive | mean time of the first blue's removal |")
    print("|---|---|---|---|")
    for (scenario, limit), c in sorted(cells.items()):
        fb = c["first_blue"].values()
        mean = f"{sum(fb) / len(fb):.1f} s over {len(fb)}" if fb else "–"
        print(f"| {scenario} at {limit:g} s | {len(c['seeds'])} | {len(c['seeds']) - len(c['first_red'])} | {mean} |")
    if not args.replay:
        return
    scenario, limit = args.cell.split("@")
    cell = cells.get((scenario, float(limit)))
    if cell is None:
        sys.exit(f"red_losses: error: no cell {args.cell} in {args.out_dir}/episodes.csv")
    counts = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        for seed in sorted(cell["first_red"]):
            out = os.path.join(tmp, str(seed))
            run = subprocess.run([args.wingman, "simulate", "--scenario", scenario, "--red", args.replay, "--blue",
                                  "matrix", "--seed", str(seed), "--time-limit", limit, "--out", out, *simulate_options],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                sys.exit(f"red_losses: error: simulate of seed {seed} failed: {run.stderr.strip()}")
            counts[first_red_to_fall(out, cell["first_red"][seed])] += 1
    print(f"\nfirst red to fall in the {len(cell['first_red'])} episodes of {args.cell} that lost one ({args.replay}):\n")
    print("| phase | role | interceptor | kind | episodes |")
    print("|---|---|---|---|---|")
    for key, n in sorted(counts.items()):
        print("| " + " | ".join(key) + f" | {n} |")


if __name__ == "__main__":
    main()
