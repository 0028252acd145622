"""The one reader of an eval folder's winrates.json (what `wingman eval --out DIR` writes),
shared by the product's scripts and the study scripts in research/.

    import winrates
    doc = winrates.load(folder)   # raises winrates.Error with a one-line reason
    doc["rows"][("2v2", 300)]["lose"], doc["rows"][("2v2", 300)].get("paper")

A row holds "paper" ({"win", "standoff", "lose"} in %, the paper's Tables II-IV) only where the
paper has that cell and the eval flew against the matrix game, as eval's own tables do.
"""
import json
import os


class Error(Exception):
    """A winrates.json that is missing or is not an eval's."""


def load(folder):
    """{"red", "blue", "seed", "rows": {(scenario, time limit in whole s): row}}."""
    path = os.path.join(folder, "winrates.json")
    try:
        with open(path) as f:
            doc = json.load(f)
        rows = {}
        for r in doc["rows"]:
            for key in ("win", "standoff", "lose"):
                if not isinstance(r[key], int):
                    raise TypeError(f"'{key}' is not a count")
            rows[(r["scenario"], round(r["time_limit_s"]))] = r
        return {"red": doc["red"], "blue": doc["blue"], "seed": doc["seed"], "rows": rows}
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise Error(f"{path}: expected an eval's winrates.json ({e})") from None


def paper(row):
    """The paper's (win, standoff, lose) for this row's cell, or None."""
    p = row.get("paper")
    return None if p is None else (p["win"], p["standoff"], p["lose"])
