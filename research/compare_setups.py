#!/usr/bin/env python3
"""Two training set-ups compared over several training seeds each (docs/MODEL.md §18).

    research/compare_setups.py --cell 2v2@60 roles=OUT,OUT,... no-roles=OUT,OUT,...

Each OUT is a `wingman eval --out` directory of one trained model, all flown on the same
seeds. Prints a markdown table (per model: w/s/l of every cell, and the episodes with every
red alive, from episodes.csv), then the set-ups' wins in --cell compared by an exact
one-sided permutation test of the rank sums (Wilcoxon-Mann-Whitney; ties take mid-ranks):
the share of the ways to split the models into two groups of these sizes whose first group's
rank sum is at least the one observed; and per cell, the losses by the same test (p that the
first set-up loses more). With five models a side the smallest p is 1/252.
"""
import argparse
import itertools
import os
import sys

from red_losses import read_cells

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import winrates  # noqa: E402  (scripts/winrates.py, the shared reader)


def cell_name(scenario, limit):
    return f"{scenario}@{limit:g}"


def read_model(out_dir):
    """What the eval flew (seed, blue, episodes per cell) and by cell name: (win, standoff,
    lose, episodes with every red alive)."""
    try:
        doc = winrates.load(out_dir)
        rows = list(doc["rows"].values())
        flown = (doc["seed"], doc["blue"], tuple(r["episodes"] for r in rows))
        # the seeds that lost a red, per cell, as red_losses.py reads them
        red_lost = {cell_name(*key): set(cell["first_red"]) for key, cell in read_cells(out_dir).items()}
    except (winrates.Error, OSError, KeyError, TypeError, ValueError) as e:
        sys.exit(f"compare_setups.py: {out_dir}: not a readable wingman eval directory ({e})")
    cells = {}
    for r in rows:
        cell = cell_name(r["scenario"], float(r["time_limit_s"]))
        alive = r["episodes"] - len(red_lost.get(cell, ()))
        cells[cell] = (r["win"], r["standoff"], r["lose"], alive)
    return flown, cells


def mid_ranks(values):
    """Ranks 1..n of `values`, tied values sharing their mean rank."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return ranks


def permutation_p(first, second):
    """Exact one-sided p that `first` ranks above `second`: the share of all splits of the
    pooled values into groups of len(first) and len(second) whose first group's rank sum is
    at least the observed one."""
    ranks = mid_ranks(list(first) + list(second))
    observed = sum(ranks[: len(first)])
    splits = list(itertools.combinations(range(len(ranks)), len(first)))
    at_least = sum(1 for s in splits if sum(ranks[i] for i in s) >= observed - 1e-9)
    return at_least / len(splits)


def parse_setup(text):
    label, sep, dirs = text.partition("=")
    if not sep or not label or not dirs or "" in dirs.split(","):
        raise argparse.ArgumentTypeError(f"{text}: expected LABEL=OUT[,OUT...]")
    return label, dirs.split(",")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cell", required=True, help="the cell whose wins are compared, e.g. 2v2@60")
    parser.add_argument("setups", nargs=2, type=parse_setup, metavar="LABEL=OUT,...")
    # one line, as every other error here (argparse's own prints its usage first)
    parser.error = lambda message: sys.exit(f"compare_setups.py: error: {message}")
    args = parser.parse_args()

    if args.setups[0][0] == args.setups[1][0]:
        sys.exit(f"compare_setups.py: both set-ups are labelled {args.setups[0][0]} (expected two labels)")
    seen = {}
    for label, dirs in args.setups:
        for d in dirs:
            real = os.path.realpath(d)
            if real in seen:
                sys.exit(f"compare_setups.py: {d}: listed twice (as {seen[real]} too; expected each model once)")
            seen[real] = d
    read = [(label, d, *read_model(d)) for label, dirs in args.setups for d in dirs]
    first = read[0]
    for label, d, flown, m in read:
        if list(m) != list(first[3]):
            sys.exit(f"compare_setups.py: {d}: cells {', '.join(m)}, expected {', '.join(first[3])} as in {first[1]}")
        if flown != first[2]:
            sys.exit(f"compare_setups.py: {d}: flown from seed {flown[0]} against {flown[1]}, {flown[2]} episodes per "
                     f"cell; expected seed {first[2][0]} against {first[2][1]}, {first[2][2]} as in {first[1]}")
    models = [(label, d, m) for label, d, _, m in read]
    cells = list(models[0][2])
    if args.cell not in cells:
        sys.exit(f"compare_setups.py: --cell {args.cell}: not flown (expected one of {', '.join(cells)})")

    print("| set-up | eval | " + " | ".join(f"{c} w/s/l" for c in cells) + " | every red alive |")
    print("|---" * (len(cells) + 3) + "|")
    for label, d, m in models:
        wsl = " | ".join(f"{w}/{s}/{l}" for w, s, l, _ in m.values())
        alive = ", ".join(str(a) for *_, a in m.values())
        print(f"| {label} | {os.path.basename(os.path.normpath(d))} | {wsl} | {alive} |")
    print()
    (label_a, _), (label_b, _) = args.setups
    wins = {label: [m[args.cell][0] for l, _, m in models if l == label] for label in (label_a, label_b)}
    for cell in cells:
        losses = {label: [m[cell][2] for l, _, m in models if l == label] for label in (label_a, label_b)}
        p_lose = permutation_p(losses[label_a], losses[label_b])
        print(f"- {cell}: losses {label_a} {losses[label_a]} ({sum(losses[label_a])}), {label_b} {losses[label_b]} "
              f"({sum(losses[label_b])}); one-sided exact rank-sum p that {label_a} loses more = {p_lose:.4f}")
    mean = {label: sum(v) / len(v) for label, v in wins.items()}
    p = permutation_p(wins[label_a], wins[label_b])
    print(f"- {args.cell} wins: {label_a} {wins[label_a]} (mean {mean[label_a]:.1f}), {label_b} {wins[label_b]} "
          f"(mean {mean[label_b]:.1f}); one-sided exact rank-sum p that {label_a} wins more = {p:.4f}")


if __name__ == "__main__":
    main()
