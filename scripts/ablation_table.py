#!/usr/bin/env python3
"""One Markdown table of red's win / standoff / lose, a row per eval folder and a
column per (scenario, time limit) cell, from each folder's winrates.json:

    scripts/ablation_table.py EVAL_DIR [EVAL_DIR ...]
"""
import sys

import winrates


def main(folders):
    if not folders:
        sys.exit("ablation_table: expected one or more eval folders (each with a winrates.json)")
    tables = []
    for folder in folders:
        try:
            doc = winrates.load(folder)
        except winrates.Error as e:
            sys.exit(f"ablation_table: {e}")
        tables.append((doc["red"], doc["rows"]))
    cells = sorted({c for _, t in tables for c in t}, key=lambda c: (c[0], c[1]))
    print("| red | " + " | ".join(f"{s} {t:g} s" for s, t in cells) + " |")
    print("|---" * (len(cells) + 1) + "|")
    for red, table in tables:
        entries = []
        for c in cells:
            r = table.get(c)
            entries.append(f"{r['win']}/{r['standoff']}/{r['lose']}" if r else "–")
        print(f"| `{red}` | " + " | ".join(entries) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
