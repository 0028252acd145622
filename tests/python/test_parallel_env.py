"""wingman.ParallelEnv: the PettingZoo Parallel API's contracts, and the episode
equal to `wingman simulate`'s."""

import subprocess
import threading
import time

import numpy as np
import pytest

import wingman
from conftest import read_trajectory


def random_actions(env, rng):
    return {a: int(rng.integers(15)) for a in env.agents}


def play(env, seed, action_seed, steps=10_000):
    rng = np.random.default_rng(action_seed)
    obs, infos = env.reset(seed=seed)
    history = [(sorted(obs), [obs[a].tolist() for a in sorted(obs)])]
    for _ in range(steps):
        if not env.agents:
            break
        obs, rewards, terms, truncs, infos = env.step(random_actions(env, rng))
        history.append((sorted(obs), [obs[a].tolist() for a in sorted(obs)], sorted(rewards.items()),
                        sorted(terms.items()), sorted(truncs.items())))
    return history


def test_agents_and_spaces_follow_the_parallel_api():
    env = wingman.ParallelEnv(scenario="3v2", blue="matrix", time_limit_s=60)
    assert env.possible_agents == ["red0", "red1", "red2"]
    assert env.observation_space("red1") is env.observation_space("red1")
    assert env.action_space("red2") is env.action_space("red2")
    assert env.action_space("red0").n == 15
    obs, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and set(obs) == set(infos) == set(env.agents)
    for a, o in obs.items():
        assert o.dtype == np.float32 and o.shape == (13,)
        assert env.observation_space(a).contains(o), (a, o)
        assert infos[a]["role"] in ("pursuit", "bait")
        assert infos[a]["target"] in ("blue0", "blue1")
    assert sum(i["role"] == "bait" for i in infos.values()) == 1  # Table I: min(m-1, n-1) baits
    state = env.state()
    assert state.dtype == np.float32 and state.shape == env.state_space.shape == (5 * 8,)


def test_observations_stay_inside_their_space_for_a_whole_episode():
    env = wingman.ParallelEnv(scenario="2v2", blue="random", time_limit_s=120)
    rng = np.random.default_rng(0)
    env.reset(seed=11)
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step(random_actions(env, rng))
        for a, o in obs.items():
            assert env.observation_space(a).contains(o), (a, o)
            assert isinstance(rewards[a], float) and isinstance(terms[a], bool) and isinstance(truncs[a], bool)


def test_the_same_seed_gives_the_same_episode_and_another_seed_another():
    a = play(wingman.ParallelEnv(scenario="2v2", blue="matrix", time_limit_s=40), seed=5, action_seed=1)
    b = play(wingman.ParallelEnv(scenario="2v2", blue="matrix", time_limit_s=40), seed=5, action_seed=1)
    c = play(wingman.ParallelEnv(scenario="2v2", blue="matrix", time_limit_s=40), seed=6, action_seed=1)
    assert a == b
    assert a != c


def test_reset_without_a_seed_plays_the_next_seed():
    env = wingman.ParallelEnv(scenario="2v1", blue="straight", time_limit_s=5)
    first, _ = env.reset(seed=41)
    env.step({a: 0 for a in env.agents})
    again, _ = env.reset()
    fresh = wingman.ParallelEnv(scenario="2v1", blue="straight", time_limit_s=5)
    expected, _ = fresh.reset(seed=42)
    for k in again:
        np.testing.assert_array_equal(again[k], expected[k])
    assert env.time_s == 0.0 and env.agents == env.possible_agents


def test_removed_agents_leave_agents_and_take_no_action():
    env = wingman.ParallelEnv(scenario="3v2", blue="matrix", time_limit_s=300)
    rng = np.random.default_rng(2)
    removed = None
    for seed in range(1, 30):
        env.reset(seed=seed)
        while env.agents and removed is None:
            acting = list(env.agents)
            obs, rewards, terms, truncs, infos = env.step(random_actions(env, rng))
            assert set(obs) == set(rewards) == set(terms) == set(truncs) == set(acting)
            gone = [a for a in acting if terms[a]]
            assert not set(gone) & set(env.agents)
            if gone and env.agents:
                removed = gone[0]
                assert env.observation_space(removed).contains(obs[removed])  # its last observation
        if removed is not None:
            break
    assert removed is not None, "no red was removed while the others flew on"
    with pytest.raises(ValueError, match=f"{removed}' was removed"):
        env.step({a: 0 for a in env.agents} | {removed: 0})
    env.step({a: 0 for a in env.agents})  # the others still act


def test_truncation_at_the_time_limit():
    env = wingman.ParallelEnv(scenario="2v2", blue="straight", time_limit_s=3)
    env.reset(seed=1)
    for k in range(3):
        obs, rewards, terms, truncs, infos = env.step({a: 0 for a in env.agents})
    assert all(truncs.values()) and not any(terms.values())
    assert env.agents == [] and infos["red0"]["outcome"] == "standoff"
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})


@pytest.mark.parametrize("scenario,seed", [("2v2", 9001), ("3v2", 9002)])
def test_the_python_episode_equals_wingman_simulate(scenario, seed, simulate, root, tmp_path):
    """The paper's Table I team flown from Python (allocation from the environment,
    actions from load_policy) gives simulate's trajectory, value by value."""
    pursuit = wingman.load_policy(root / "models" / "team-pursuit.pt")
    bait = wingman.load_policy(root / "models" / "team-bait.pt")
    env = wingman.ParallelEnv(scenario=scenario, blue="matrix", time_limit_s=120, record=True)
    obs, infos = env.reset(seed=seed)
    while env.agents:
        actions = {}
        for role, policy in (("pursuit", pursuit), ("bait", bait)):
            agents = [a for a in env.agents if infos[a]["role"] == role]  # in id order, as the team flies them
            if agents:
                for a, act in zip(agents, policy(np.stack([obs[a] for a in agents]))):
                    actions[a] = int(act)
        obs, rewards, terms, truncs, infos = env.step(actions)
    env.write_replay(tmp_path, red_name="team-paper")
    ours = read_trajectory(tmp_path / "trajectory.csv")
    theirs = read_trajectory(simulate(scenario, "team-paper", "matrix", seed, 120) / "trajectory.csv")
    assert len(ours) == len(theirs) > 100
    for a, b in zip(ours, theirs):
        assert a.keys() == b.keys()
        for key in a:
            if key in ("uav", "team"):
                assert a[key] == b[key]
            else:
                assert float(a[key]) == float(b[key]), (key, a, b)
    assert (tmp_path / "replay.html").stat().st_size > 100_000
    assert (tmp_path / "replay.acmi").exists() and (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("preset,width", [("extended", 33), ("proximity", 37)])
def test_a_wider_model_flies_from_python_as_the_command_flies_it(preset, width, simulate, wingman_binary, root,
                                                                  tmp_path):
    """A model trained on a wider preset (seeded random weights here), flown from Python on that
    preset's observations, gives simulate's trajectory of `team:FILE`, value by value."""
    model = tmp_path / f"{preset}.pt"
    subprocess.run([wingman_binary, "model", "init", "--config", str(root / "configs" / "quick.toml"), "--set",
                    f"learner.observation={preset}", "--out", str(model)], check=True, cwd=root,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    policy = wingman.load_policy(model)
    env = wingman.ParallelEnv(scenario="3v2", blue="matrix", time_limit_s=60, roles=False, observation=preset,
                              record=True)
    obs, infos = env.reset(seed=9003)
    steps = 0
    while env.agents:
        for a in env.agents:
            assert obs[a].shape == (width,) and env.observation_space(a).contains(obs[a]), (a, obs[a])
        agents = list(env.agents)  # in id order, as the team flies them
        actions = dict(zip(agents, map(int, policy(np.stack([obs[a] for a in agents])))))
        obs, rewards, terms, truncs, infos = env.step(actions)
        steps += 1
    env.write_replay(tmp_path / "ours", red_name="team")
    ours = read_trajectory(tmp_path / "ours" / "trajectory.csv")
    theirs = read_trajectory(simulate("3v2", f"team:{model}", "matrix", 9003, 60) / "trajectory.csv")
    assert steps > 5 and len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert a == b


def test_bad_input_raises_with_a_clear_message(root, tmp_path):
    env = wingman.ParallelEnv(scenario="2v2", blue="matrix", time_limit_s=30)
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"red0: action 15, expected an integer in \[0, 15\)"):
        env.step({"red0": 15, "red1": 0})
    with pytest.raises(ValueError, match="red1: action -1"):
        env.step({"red0": 0, "red1": -1})
    with pytest.raises(TypeError, match="red0: action 1.5"):
        env.step({"red0": 1.5, "red1": 0})
    with pytest.raises(TypeError, match="red0: action 'a'"):
        env.step({"red0": "a", "red1": 0})
    with pytest.raises(TypeError, match="red0: action True"):
        env.step({"red0": True, "red1": 0})
    with pytest.raises(KeyError, match="agent 'red7'"):
        env.step({"red0": 0, "red1": 0, "red7": 0})
    with pytest.raises(ValueError, match=r"no action for \['red1'\]"):
        env.step({"red0": 0})
    with pytest.raises(TypeError, match="expected a dict"):
        env.step([0, 0])
    with pytest.raises(KeyError):
        env.observation_space("blue0")
    env.step({"red0": 0, "red1": 0})  # the refused steps changed nothing
    assert env.time_s == 1.0
    with pytest.raises(ValueError, match="scenario"):
        wingman.ParallelEnv(scenario="2x2")
    with pytest.raises(ValueError, match="scenario"):
        wingman.ParallelEnv(scenario="17v1")
    with pytest.raises(ValueError, match="unknown policy 'nonsense' for blue"):
        wingman.ParallelEnv(blue="nonsense")
    with pytest.raises(ValueError, match="time limit"):
        wingman.ParallelEnv(time_limit_s=-1)
    with pytest.raises(ValueError, match="time limit"):
        wingman.ParallelEnv(time_limit_s=float("nan"))
    with pytest.raises(ValueError, match="observation 'full'"):
        wingman.ParallelEnv(observation="full")
    with pytest.raises(ValueError, match="observation 'proximity'"):
        wingman.VectorEnv(2, observation="proximity")
    with pytest.raises(ValueError, match="foo"):
        wingman.ParallelEnv(set=["foo.bar=1"])
    with pytest.raises(ValueError, match="options"):
        env.reset(seed=1, options={"x": 1})
    with pytest.raises(ValueError, match=r"seed -1: expected an integer in \[0, 2\*\*64\)"):
        env.reset(seed=-1)
    with pytest.raises(TypeError, match="seed"):
        env.reset(seed=1.5)
    missing = tmp_path / "missing.toml"
    with pytest.raises(ValueError, match="missing.toml"):
        wingman.ParallelEnv(config=missing)
    with pytest.raises(ValueError, match="nothere.pt"):
        wingman.ParallelEnv(blue="pursuit:nothere.pt")


def test_settings_apply_as_the_command_applies_them():
    fast = wingman.ParallelEnv(scenario="1v1", blue="straight", time_limit_s=10, set=["flight.decision_period_s=2"])
    fast.reset(seed=1)
    fast.step({"red0": 0})
    assert fast.time_s == 2.0
