"""The examples under examples/python run as the README documents them (the DQN on
a small budget: it checks the script, not the learning)."""

import os
import subprocess
import sys

import pytest


def run(root, *args):
    env = dict(os.environ)
    return subprocess.run([sys.executable, *args], cwd=root, env=env, check=True, capture_output=True, text=True,
                          timeout=300).stdout


def test_random_3v2_writes_a_replay(root, tmp_path):
    out = run(root, "examples/python/random_3v2.py", "--seed", "3", "--out", str(tmp_path))
    assert "outcome:" in out
    for name in ("replay.html", "replay.acmi", "trajectory.csv", "summary.json"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("extra,red", [((), "team"), (("--paper",), "team-paper")])
def test_eval_team_gives_wingman_evals_table(root, wingman_binary, tmp_path, extra, red):
    out = run(root, "examples/python/eval_team.py", "--scenario", "2v2", "--episodes", "4", "--time-limit", "120", *extra)
    subprocess.run([wingman_binary, "eval", "--scenarios", "2v2", "--time-limits", "120", "--episodes", "4",
                    "--seed", "9001", "--red", red, "--blue", "matrix", "--out", str(tmp_path)],
                   cwd=root, check=True, capture_output=True)
    import json

    row = json.loads((tmp_path / "winrates.json").read_text())["rows"][0]
    assert f"win {row['win']} / standoff {row['standoff']} / lose {row['lose']}" in out


def test_dqn_example_runs(root):
    pytest.importorskip("torch")
    out = run(root, "examples/python/dqn_straight.py", "--steps", "3200", "--eval-episodes", "3",
              "--time-limit", "30")
    assert "greedy on seeds 30001..30003" in out
