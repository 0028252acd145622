"""wingman.evaluate gives `wingman eval`'s table; `set=` takes a dict too."""

import json
import subprocess

import pytest

import wingman


def test_evaluate_gives_wingman_evals_table(root, wingman_binary, tmp_path):
    rows = wingman.evaluate(red="team+shield", blue="matrix", scenarios=["2v1", "2v2"], time_limits_s=[40],
                            episodes=3, seed=61, jobs=2)
    subprocess.run([wingman_binary, "eval", "--scenarios", "2v1,2v2", "--time-limits", "40", "--episodes", "3",
                    "--seed", "61", "--red", "team+shield", "--blue", "matrix", "--out", str(tmp_path)],
                   cwd=root, check=True, capture_output=True)
    theirs = json.loads((tmp_path / "winrates.json").read_text())["rows"]
    assert [(r["scenario"], r["win"], r["standoff"], r["lose"]) for r in rows] == \
        [(r["scenario"], r["win"], r["standoff"], r["lose"]) for r in theirs]
    assert all(0.0 <= r["shield_overrides"] <= 1.0 for r in rows)
    assert wingman.evaluate(red="matrix", scenarios="1v1", time_limits_s=20, episodes=1)[0]["shield_overrides"] is None


def test_evaluate_refuses_bad_input_with_one_clear_error():
    with pytest.raises(ValueError, match="unknown policy 'sprial'"):
        wingman.evaluate(red="sprial", episodes=1)
    with pytest.raises(ValueError, match="--episodes 0"):
        wingman.evaluate(red="matrix", episodes=0)


def test_set_takes_a_dict(root):
    as_dict = wingman.ParallelEnv(scenario="1v1", set={"flight.substep_s": 0.05, "outcome.interceptions_only": True,
                                                       "allocation.period_decisions": 5})
    as_list = wingman.ParallelEnv(scenario="1v1", set=["flight.substep_s=0.05", "outcome.interceptions_only=true",
                                                      "allocation.period_decisions=5"])
    a, _ = as_dict.reset(seed=4)
    b, _ = as_list.reset(seed=4)
    for _ in range(10):
        a, *_ = as_dict.step({k: 3 for k in as_dict.agents})
        b, *_ = as_list.step({k: 3 for k in as_list.agents})
    assert all((a[k] == b[k]).all() for k in a)
    with pytest.raises(ValueError, match="flight.substep_s = nan"):
        wingman.ParallelEnv(scenario="1v1", set={"flight.substep_s": float("nan")})
    with pytest.raises(TypeError, match="expected a number, a bool or a string"):
        wingman.ParallelEnv(scenario="1v1", set={"flight.substep_s": [1]})
    with pytest.raises(ValueError, match="unknown"):
        wingman.ParallelEnv(scenario="1v1", set={"flight.nothing": 1})


def test_the_apis_base_classes_when_they_are_importable(root, tmp_path):
    """Stand-ins for pettingzoo and gymnasium (neither is packaged here): the
    environments subclass their base classes when they import, and still work."""
    (tmp_path / "pettingzoo").mkdir()
    (tmp_path / "pettingzoo" / "__init__.py").write_text("class ParallelEnv:\n    stand_in = 'pettingzoo'\n")
    (tmp_path / "gymnasium").mkdir()
    (tmp_path / "gymnasium" / "__init__.py").write_text("class Env:\n    stand_in = 'gymnasium'\n")
    script = (
        "import pettingzoo, gymnasium, wingman\n"
        "assert issubclass(wingman.ParallelEnv, pettingzoo.ParallelEnv)\n"
        "assert issubclass(wingman.DuelEnv, gymnasium.Env)\n"
        "env = wingman.ParallelEnv(scenario='2v1')\n"
        "obs, infos = env.reset(seed=2)\n"
        "env.step({a: 0 for a in env.agents})\n"
        "duel = wingman.DuelEnv()\n"
        "duel.reset(seed=2)\n"
        "duel.step(0)\n"
        "print('ok', env.stand_in, duel.stand_in)\n")
    import os
    import sys
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", script], cwd=root, env=env, check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "ok pettingzoo gymnasium"
    # without them the bases are plain objects
    assert wingman.ParallelEnv.__mro__[-1] is object
