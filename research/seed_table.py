#!/usr/bin/env python3
"""The recipe's seeds side by side, from research/recipe_seeds.sh's eval folders
(OUT/NAME-pure, OUT/NAME-shielded, OUT/NAME-pursuit, each with a winrates.json): a row per
cell with each seed's pure and shielded win / standoff / lose and the shield's override rate,
then the pure losses' mean and spread (min-max) over the seeds, and the 1v1 pursuer's table.

    research/seed_table.py OUT NAME [NAME ...]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import winrates  # noqa: E402  (scripts/winrates.py, the shared reader)


def fail(message):
    sys.exit(f"seed_table: error: {message}")


def load(path):
    try:
        return winrates.load(path)["rows"]
    except winrates.Error as e:
        fail(str(e))


def wsl(r):
    return f"{r['win']} / {r['standoff']} / {r['lose']}"


def spread(values):
    mean = sum(values) / len(values)
    return f"{mean:.1f} ({min(values)}–{max(values)})"


def main(argv):
    if len(argv) < 2:
        fail("expected OUT and at least one seed's NAME")
    out, names = argv[0], argv[1:]
    pure = {n: load(os.path.join(out, f"{n}-pure")) for n in names}
    shielded = {n: load(os.path.join(out, f"{n}-shielded")) for n in names}
    pursuit = {n: load(os.path.join(out, f"{n}-pursuit")) for n in names}
    lines = []
    print_ = lines.append
    cells = sorted(set().union(*(set(t) for t in pure.values())))
    head = ["scenario", "time limit"] + [f"{n} pure" for n in names] + [f"{n} shielded (overrides)" for n in names]
    head += ["pure lost: mean (min–max)", "shielded lost: max"]
    print_("| " + " | ".join(head) + " |")
    print_("|---" * len(head) + "|")
    for c in cells:
        rows = [c[0], f"{c[1]} s"]
        for n in names:
            if c not in pure[n]:
                fail(f"{out}/{n}-pure: no {c[0]} at {c[1]} s")
            rows.append(wsl(pure[n][c]))
        for n in names:
            r = shielded[n].get(c)
            if r is None:
                fail(f"{out}/{n}-shielded: no {c[0]} at {c[1]} s")
            rate = r.get("shield_override_rate")
            rows.append(wsl(r) + (f" ({100 * rate:.1f} %)" if rate is not None else ""))
        rows.append(spread([pure[n][c]["lose"] for n in names]))
        rows.append(str(max(shielded[n][c]["lose"] for n in names)))
        print_("| " + " | ".join(rows) + " |")
    print_("")
    cells = sorted(set().union(*(set(t) for t in pursuit.values())))
    head = ["1v1 pursuer", "time limit"] + names + ["lost: mean (min–max)"]
    print_("| " + " | ".join(head) + " |")
    print_("|---" * len(head) + "|")
    for c in cells:
        rows = [c[0], f"{c[1]} s"] + [wsl(pursuit[n][c]) if c in pursuit[n] else "–" for n in names]
        rows.append(spread([pursuit[n][c]["lose"] for n in names if c in pursuit[n]]))
        print_("| " + " | ".join(rows) + " |")

    print("\n".join(lines))  # only once every cell was found: no partial table before an error


if __name__ == "__main__":
    main(sys.argv[1:])
