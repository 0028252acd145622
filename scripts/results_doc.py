#!/usr/bin/env python3
"""Writes docs/results.md, the README's results block and the win-rate plot from the eval
folders that scripts/results.sh fills (each with its winrates.json). Run by results.sh:

    scripts/results_doc.py --minutes N --main out --heldout out/results \
        --results docs/results.md --readme README.md --plot docs/winrate-vs-time.png
"""
import argparse
import os
import platform
import re
import subprocess
import sys
import tempfile

import winrates

README_BEGIN = "<!-- results:begin (scripts/results.sh writes this block) -->"
README_END = "<!-- results:end -->"


def fail(message):
    sys.exit(f"results_doc: error: {message}")


def load(folder):
    try:
        return winrates.load(folder)
    except winrates.Error as e:
        fail(str(e))


def paper_cell(evals, key):
    """The paper's figures for a cell, from the first eval that carries them."""
    for e in evals:
        row = e["rows"].get(key)
        if row is not None and winrates.paper(row) is not None:
            return winrates.paper(row)
    return None


def wsl(row):
    return f"{row['win']} / {row['standoff']} / {row['lose']}"


def override(row):
    rate = row.get("shield_override_rate")
    return "–" if rate is None else f"{100 * rate:.1f} %"


def cells(*evals):
    keys = set()
    for e in evals:
        keys |= set(e["rows"])
    return sorted(keys)


def table(columns, evals, with_paper=True, with_overrides=None):
    """A row per (scenario, time limit); a column per eval (`columns` their headers)."""
    head = ["scenario", "time limit"] + (["paper"] if with_paper else [])
    lines = []
    for name, e in zip(columns, evals):
        head.append(name)
        if with_overrides is e:
            head.append("shield overrides")
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---" * len(head) + "|")
    for key in cells(*evals):
        entries = [key[0], f"{key[1]} s"]
        if with_paper:
            paper = paper_cell(evals, key)
            entries.append(" / ".join(map(str, paper)) if paper else "–")
        for e in evals:
            row = e["rows"].get(key)
            entries.append(wsl(row) if row else "–")
            if with_overrides is e:
                entries.append(override(row) if row else "–")
        lines.append("| " + " | ".join(entries) + " |")
    return "\n".join(lines)


def span(values, unit=""):
    """'lo–hi' of numbers, or of strings given in order."""
    lo, hi = (values[0], values[-1]) if isinstance(values[0], str) else (min(values), max(values))
    return f"{lo}{unit}" if lo == hi else f"{lo}–{hi}{unit}"


def loses(rows):
    worst = max(r["lose"] for r in rows)
    return "loses none" if worst == 0 else f"loses up to {worst}"


def summary(shipped, pure, random_shielded, matrix_red):
    """The README's sentence on what each part adds, from the same evals."""
    rows = lambda e: list(e["rows"].values())
    rates = [100 * r["shield_override_rate"] for r in rows(shipped) if "shield_override_rate" in r]
    return (
        f"Behind the same shield, a network that never trained wins {span([r['win'] for r in rows(random_shielded)])} "
        f"of 100 and {loses(rows(random_shielded))}; the trained one wins "
        f"{span([r['win'] for r in rows(shipped)])} and {loses(rows(shipped))}, "
        f"the shield overriding {span([f'{r:.1f}' for r in sorted(rates)])} % of its decisions. The trained network "
        f"without the shield wins {span([r['win'] for r in rows(pure)])} and {loses(rows(pure))}; "
        f"the matrix game flying red {loses(rows(matrix_red))}."
    )


def pursuer_sentence(pursuit):
    """The README's line on the 1v1 pursuer, pure, on the held-out seeds."""
    longest = max(pursuit["rows"])
    row = pursuit["rows"][longest]
    return (f"The 1v1 pursuer (`models/pursuit.pt`), flown pure against the matrix game on held-out "
            f"seeds, wins {row['win']}, waits out {row['standoff']} and loses {row['lose']} of "
            f"{row['episodes']} duels at {longest[1]} s.")


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, no GPU used"


def load_note(load):
    """How busy the machine was when the evals began (the timings count only on an idle one)."""
    if load is None:
        return ""
    return (f" The load average was {load:.1f} when they began"
            + (" (the machine was shared, so the wall times are upper bounds)." if load > 0.5 else "."))


def git(*args):
    return subprocess.run(["git", *args], check=True, capture_output=True, text=True).stdout.strip()


def write_atomically(path, text, mode="w"):
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".results-")
    try:
        with os.fdopen(fd, mode) as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def plot(path, shipped, pure, data_dir):
    """Red's win rate against the time limit, per scenario, beside the paper's."""
    scenarios = sorted({k[0] for k in shipped["rows"]})
    data = os.path.join(data_dir, "winrate-vs-time.dat")
    with open(data, "w") as f:
        for s in scenarios:
            f.write(f"# {s}: time_s paper shipped_shielded pure\n")
            for t in sorted(k[1] for k in shipped["rows"] if k[0] == s):
                paper = paper_cell([shipped], (s, t))
                f.write(f"{t} {paper[0] if paper else 'NaN'} {shipped['rows'][(s, t)]['win']} {pure['rows'][(s, t)]['win']}\n")
            f.write("\n\n")
    panels = []
    for i, s in enumerate(scenarios):
        key = "set key bottom right" if i == 0 else "unset key"
        panels.append(
            f"{key}; set title '{s}'; plot '{data}' index {i} using 1:2 with linespoints title 'paper', "
            f"'' index {i} using 1:3 with linespoints title 'shipped, behind the shield', "
            f"'' index {i} using 1:4 with linespoints title 'the same network, pure'"
        )
    script = (
        f"set terminal pngcairo noenhanced size {360 * len(scenarios)},320 font 'sans,10'\n"
        f"set output '{path}.tmp.png'\n"
        "set xlabel 'time limit (s)'; set ylabel 'red wins of 100'; set yrange [0:105]; set xrange [40:320]\n"
        "set xtics (60, 180, 300); set grid\n"
        f"set multiplot layout 1,{len(scenarios)}\n" + "\n".join(panels) + "\nunset multiplot\n"
    )
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=True, capture_output=True)
        os.replace(f"{path}.tmp.png", path)
    except (OSError, subprocess.CalledProcessError) as e:
        if os.path.exists(f"{path}.tmp.png"):
            os.unlink(f"{path}.tmp.png")
        fail(f"gnuplot could not draw {path} ({e})")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--minutes", type=int, required=True, help="results.sh's wall time")
    p.add_argument("--main-seconds", type=int, required=True, help="scripts/main.sh's wall time, built")
    p.add_argument("--main", required=True, help="the folder holding scripts/main.sh's report* folders")
    p.add_argument("--heldout", required=True, help="the folder holding results.sh's heldout-* folders")
    p.add_argument("--results", required=True)
    p.add_argument("--readme", required=True)
    p.add_argument("--plot", required=True)
    p.add_argument("--load", type=float, help="the one-minute load average when results.sh began")
    a = p.parse_args()
    m = lambda name: load(os.path.join(a.main, name))
    h = lambda name: load(os.path.join(a.heldout, name))
    shipped, pure = m("report"), m("report-no-roles-pure")
    random_shielded, matrix_red = m("report-random-shielded"), m("report-matrix-red")
    roles, roles_pure = m("report-roles"), m("report-pure")
    held = {n: h(f"heldout-{n}") for n in ("team-shielded", "team-pure", "roles-shielded", "roles-pure",
                                           "pursuit", "pursuit-shielded")}
    commit = git("rev-parse", "--short=12", "HEAD")
    main_columns = ["**shipped, behind the shield**", "the same network, pure",
                    "a random-weights network, behind the shield", "the matrix game as red"]
    main_table = table(main_columns, [shipped, pure, random_shielded, matrix_red], with_overrides=shipped)
    main_table = re.sub(r"\| (\d+ / \d+ / \d+) \| (\S+ %|–) \|", r"| **\1** | \2 |", main_table)

    readme_block = "\n".join([
        README_BEGIN,
        main_table,
        "",
        f"{summary(shipped, pure, random_shielded, matrix_red)} Measured by `scripts/results.sh` on "
        f"{machine()}: the main job took {a.main_seconds / 60:.1f} min with the build done"
        f"{'' if a.load is None else f' (load average {a.load:.1f} at the start)'}; every figure of the "
        "job, and the held-out seeds' tables, in [`docs/results.md`](docs/results.md), with the plot "
        f"below. {pursuer_sentence(held['pursuit'])}",
        "",
        "![Red's wins against the time limit, beside the paper's](docs/winrate-vs-time.png)",
        README_END,
    ])
    try:
        with open(a.readme) as f:
            readme = f.read()
    except OSError as e:
        fail(f"{a.readme}: {e.strerror}")
    pattern = re.compile(re.escape(README_BEGIN) + ".*?" + re.escape(README_END), re.S)
    if not pattern.search(readme):
        fail(f"{a.readme}: expected a block between '{README_BEGIN}' and '{README_END}'")
    readme = pattern.sub(lambda _: readme_block, readme)

    seeds = lambda e: f"{e['seed']}–{e['seed'] + 99}"
    doc = "\n".join([
        "# Results",
        "",
        "Written by `scripts/results.sh` from the evals it ran; do not edit by hand. Every figure here",
        f"was measured on the source tree of commit `{commit}` (the commit that carries this page",
        "changes only the documents it writes) with the shipped models (`models/`, checked against",
        f"`models/SHA256SUMS`), on {machine()}, in {a.minutes} minutes, builds included; the main",
        f"job alone (`scripts/main.sh`, built) took {a.main_seconds / 60:.1f} min.{load_note(a.load)}",
        "Red's win / standoff / lose of 100 episodes per cell against the matrix-game blue team.",
        "",
        "## The main job",
        "",
        f"`scripts/main.sh`, on the report seeds {seeds(shipped)}, which trained and chose nothing. The",
        "shipped team is `team+shield` (every red flies `models/team.pt` against its nearest live blue,",
        "behind the safety shield); `team` is the same network pure. The ablations",
        "(`docs/experiments/shield-teacher.md`): a network with seeded random weights and no training",
        "behind the same shield (`team:out/random-weights.pt+shield`), and the matrix game flying red.",
        "",
        main_table,
        "",
        summary(shipped, pure, random_shielded, matrix_red),
        "",
        "The paper's design, Table I's roles (`team-paper`: `models/team-pursuit.pt` and",
        "`models/team-bait.pt`), behind the shield and pure, on the same seeds:",
        "",
        table(["`team-paper+shield`", "`team-paper`"], [roles, roles_pure], with_overrides=roles),
        "",
        "## Held-out seeds",
        "",
        f"`build/wingman eval --seed 880001 --episodes 100 --time-limits 60,180,300 --blue matrix ...`:",
        f"the seeds {seeds(held['team-pure'])}, used by nothing else (`scripts/results.sh`).",
        "",
        table(["`team+shield`", "`team`", "`team-paper+shield`", "`team-paper`"],
              [held["team-shielded"], held["team-pure"], held["roles-shielded"], held["roles-pure"]],
              with_overrides=held["team-shielded"]),
        "",
        "The 1v1 pursuer (`models/pursuit.pt`, the recipe's imitation turn), pure and behind the shield:",
        "",
        table(["`pursuit:models/pursuit.pt`", "`pursuit:models/pursuit.pt+shield`"],
              [held["pursuit"], held["pursuit-shielded"]], with_paper=False,
              with_overrides=held["pursuit-shielded"]),
        "",
        "![Red's wins against the time limit, beside the paper's](winrate-vs-time.png)",
        "",
    ])
    with tempfile.TemporaryDirectory() as tmp:
        plot(a.plot, shipped, pure, tmp)
    write_atomically(a.results, doc)
    write_atomically(a.readme, readme)


if __name__ == "__main__":
    main()
