#!/usr/bin/env python3
"""The two-on-one endgames of a red team's 2v2 episodes, read from an eval's episodes.csv
(docs/MODEL.md §18, "The free fighter").

    research/endgames.py OUT_DIR [--cell 2v2@300] [--long 60]

The endgame of an episode starts when the first blue is removed with every red still alive and
lasts until the second blue's removal (or the episode's end). Prints, for the cell: the
episodes that lost a red, those that reach the endgame, those of them that lose a red in it,
the median endgame, the endgames longer than --long seconds and how many of them lose a red,
and the standoffs that end with a blue down and every red alive.
"""
import argparse
import collections
import csv
import os
import statistics
import sys


def read_cell(out_dir, scenario, limit):
    """By seed: (outcome, duration, [(t, victim)] sorted by time)."""
    episodes = {}
    path = os.path.join(out_dir, "episodes.csv")
    try:
        with open(path) as f:
            for row in csv.DictReader(f):
                if row["scenario"] != scenario or float(row["time_limit_s"]) != limit:
                    continue
                seed = int(row["seed"])
                outcome, duration, removals = episodes.setdefault(
                    seed, (row["outcome"], float(row["duration_s"]), []))
                if row["victim"]:
                    removals.append((float(row["removal_t_s"]), row["victim"]))
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"endgames.py: {path}: not a readable wingman episodes.csv ({e})")
    if not episodes:
        sys.exit(f"endgames.py: {path}: no episodes in {scenario}@{limit:g}")
    for _, _, removals in episodes.values():
        removals.sort()
    return episodes


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out_dir")
    parser.add_argument("--cell", default="2v2@300", help="SCENARIO@TIME_LIMIT, default 2v2@300")
    parser.add_argument("--long", type=float, default=60.0, help="an endgame longer than this is long, s")
    args = parser.parse_args()
    scenario, sep, limit = args.cell.partition("@")
    try:
        limit = float(limit)
    except ValueError:
        sep = ""
    if not sep:
        sys.exit(f"endgames.py: --cell '{args.cell}': expected SCENARIO@TIME_LIMIT, e.g. 2v2@300")
    episodes = read_cell(args.out_dir, scenario, limit)
    lost_a_red = reached = lost_in_it = long_ones = long_lost = stuck = 0
    lengths = []
    for outcome, duration, removals in episodes.values():
        reds = [t for t, v in removals if v.startswith("red")]
        blues = [t for t, v in removals if v.startswith("blue")]
        lost_a_red += bool(reds)
        if not blues or (reds and reds[0] < blues[0]):
            continue
        reached += 1
        end = blues[1] if len(blues) > 1 else duration
        lengths.append(end - blues[0])
        lost = any(blues[0] < t <= end for t in reds)
        lost_in_it += lost
        if end - blues[0] > args.long:
            long_ones += 1
            long_lost += lost
        if outcome == "standoff" and len(blues) == 1 and not reds:
            stuck += 1
    standoffs = sum(1 for o, _, _ in episodes.values() if o == "standoff")
    median = f"{statistics.median(lengths):.1f} s" if lengths else "-"
    print(f"{args.cell}: {len(episodes)} episodes, {lost_a_red} lost a red; {reached} reach the endgame with every "
          f"red alive, {lost_in_it} of them lose a red in it; median endgame {median}; {long_ones} endgames longer "
          f"than {args.long:g} s, {long_lost} of them lose a red; {stuck} of {standoffs} standoffs end with one blue "
          f"down and every red alive")


if __name__ == "__main__":
    main()
