#!/usr/bin/env python3
"""Two red teams flown on the same seeds, compared episode by episode (docs/MODEL.md §18).

    research/paired_cells.py A=OUT B=OUT

Each OUT is a `wingman eval --out` directory; both must have flown the same cells on the same
seeds. Per cell prints a markdown row: each team's win/standoff/lose and episodes with every
red alive, then the discordant pairs (the episodes that lose a red only under A against only
under B; lost only under A against only under B; won only under A against only under B), each
with the exact one-sided sign test p that A is worse (more red-losing, more lost, fewer won
episodes) than B by chance alone: P(X >= k) for X ~ Binomial(n, 1/2) over the n discordant
pairs, k of them against A.
"""
import argparse
import collections
import csv
import math
import os
import sys


def sign_p(against, other):
    """Exact one-sided sign test: P(X >= against) for X ~ Binomial(against + other, 1/2)."""
    n = against + other
    if n == 0:
        return 1.0
    return sum(math.comb(n, k) for k in range(against, n + 1)) / 2**n


def read_episodes(out_dir):
    """By (scenario, time limit): by seed, (outcome, red UAVs removed)."""
    cells = collections.defaultdict(dict)
    path = os.path.join(out_dir, "episodes.csv")
    try:
        with open(path) as f:
            for row in csv.DictReader(f):
                cell = cells[(row["scenario"], float(row["time_limit_s"]))]
                seed = int(row["seed"])
                outcome, reds = cell.get(seed, (row["outcome"], 0))
                cell[seed] = (outcome, reds + row["victim"].startswith("red"))
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"paired_cells.py: {path}: not a readable wingman episodes.csv ({e})")
    if not cells:
        sys.exit(f"paired_cells.py: {path}: no episodes")
    return cells


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("teams", nargs=2, metavar="NAME=OUT")
    args = parser.parse_args()
    named = []
    for item in args.teams:
        name, sep, out_dir = item.partition("=")
        if not sep or not name or not out_dir:
            sys.exit(f"paired_cells.py: '{item}': expected NAME=OUT")
        named.append((name, read_episodes(out_dir)))
    (a_name, a), (b_name, b) = named
    if set(a) != set(b):
        sys.exit(f"paired_cells.py: {a_name} and {b_name} flew different cells")
    print(f"| cell | {a_name} w/s/l | {b_name} w/s/l | every red alive | lose a red only {a_name} / only {b_name} (p) "
          f"| lost only {a_name} / only {b_name} (p) | won only {b_name} / only {a_name} (p) |")
    print("|---|---|---|---|---|---|---|")
    for key in sorted(a, key=lambda k: (k[0], k[1])):
        if set(a[key]) != set(b[key]):
            sys.exit(f"paired_cells.py: {a_name} and {b_name} flew different seeds in {key[0]}@{key[1]:g}")
        seeds = sorted(a[key])

        def count(team, test):
            return sum(1 for s in seeds if test(team[key][s]))

        def only(first, second, test):
            return sum(1 for s in seeds if test(first[key][s]) and not test(second[key][s]))

        def wsl(team):
            return "/".join(str(count(team, lambda e, o=o: e[0] == o)) for o in ("win", "standoff", "lose"))

        red_lost = lambda e: e[1] > 0
        lost = lambda e: e[0] == "lose"
        won = lambda e: e[0] == "win"
        pairs = []
        for first, second, test in ((a, b, red_lost), (a, b, lost), (b, a, won)):
            k, other = only(first, second, test), only(second, first, test)
            pairs.append(f"{k} / {other} ({sign_p(k, other):.3g})")
        alive = f"{count(a, lambda e: e[1] == 0)}, {count(b, lambda e: e[1] == 0)} of {len(seeds)}"
        print(f"| {key[0]}@{key[1]:g} | {wsl(a)} | {wsl(b)} | {alive} | " + " | ".join(pairs) + " |")


if __name__ == "__main__":
    main()
