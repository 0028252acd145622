#!/usr/bin/env python3
"""bf16 against fp32 learning, from research/bf16_learning.sh's compare folders
(OUT/quick-fp32, OUT/quick-bf16, OUT/paper-fp32, OUT/paper-bf16, each with compare.json):
per preset, the greedy win rate at every snapshot, the mean over the training seeds, for both
precisions, and each run's wall time; the curves to OUT/bf16-greedy.png (gnuplot).

    research/bf16_table.py OUT
"""
import json
import os
import subprocess
import sys


def fail(message):
    sys.exit(f"bf16_table: error: {message}")


def curves(folder):
    """{env_steps: [win of each seed]}, [wall_s of each seed]: the k-th snapshot of every seed
    together (a snapshot lands on the first step past its period, which differs a little from
    run to run), named by the first seed's step count."""
    path = os.path.join(folder, "compare.json")
    try:
        with open(path) as f:
            rows = json.load(f)["rows"]
        by_index, steps, walls = {}, {}, []
        for r in rows:
            walls.append(r["wall_s"])
            for k, g in enumerate(r["greedy"]):
                by_index.setdefault(k, []).append(g["win"])
                steps.setdefault(k, g["env_steps"])
        if not walls:
            fail(f"{path}: no runs")
        return {steps[k]: wins for k, wins in by_index.items()}, walls
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"{path}: expected a compare.json with greedy curves ({e})")


def main(argv):
    if len(argv) != 1:
        fail("expected one argument, the folder research/bf16_learning.sh wrote")
    out = argv[0]
    data = []
    for preset in ("quick", "paper"):
        fp32, fp32_wall = curves(os.path.join(out, f"{preset}-fp32"))
        bf16, bf16_wall = curves(os.path.join(out, f"{preset}-bf16"))
        seeds = len(fp32_wall)
        print(f"{preset} preset, {seeds} training seed{'s' if seeds > 1 else ''}: greedy wins of 100 "
              "(the mean over seeds; each seed in brackets)\n")
        print("| env steps | fp32 | bf16 |")
        print("|---|---|---|")
        for steps in sorted(fp32):
            a, b = fp32[steps], bf16.get(steps, [])
            mean = lambda v: sum(v) / len(v) if v else float("nan")
            print(f"| {steps} | {mean(a):.1f} ({', '.join(map(str, a))}) | {mean(b):.1f} ({', '.join(map(str, b))}) |")
            data.append((preset, steps, mean(a), mean(b)))
        last = lambda c: [sum(c[s]) / len(c[s]) for s in sorted(c)[-3:]]
        avg = lambda v: sum(v) / len(v)
        print(f"\nthe last three points' mean: fp32 {avg(last(fp32)):.1f}, bf16 {avg(last(bf16)):.1f}; "
              f"training wall time per run: fp32 {sum(fp32_wall) / seeds:.0f} s, bf16 {sum(bf16_wall) / seeds:.0f} s\n")
    dat = os.path.join(out, "bf16-greedy.dat")
    with open(dat, "w") as f:
        for preset in ("quick", "paper"):
            f.write(f"# {preset}: env_steps fp32 bf16\n")
            for p, steps, a, b in data:
                if p == preset:
                    f.write(f"{steps} {a} {b}\n")
            f.write("\n\n")
    script = (
        "set terminal pngcairo noenhanced size 900,320 font 'sans,10'\n"
        f"set output '{os.path.join(out, 'bf16-greedy.png')}'\n"
        "set multiplot layout 1,2\nset xlabel 'thousands of env steps'; set ylabel 'greedy wins of 100'; set grid; set key top left\n"
        f"set title 'quick preset, mean of the seeds'; plot '{dat}' index 0 using ($1/1000):2 with linespoints title 'fp32', "
        "'' index 0 using ($1/1000):3 with linespoints title 'bf16'\n"
        f"set title 'paper preset'; plot '{dat}' index 1 using ($1/1000):2 with linespoints title 'fp32', "
        "'' index 1 using ($1/1000):3 with linespoints title 'bf16'\nunset multiplot\n"
    )
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=True, capture_output=True)
    except (OSError, subprocess.CalledProcessError) as e:
        fail(f"gnuplot could not draw {os.path.join(out, 'bf16-greedy.png')} ({e})")


if __name__ == "__main__":
    main(sys.argv[1:])
