"""wingman.DuelEnv: the Gymnasium API's contracts, and the duel equal to `wingman simulate`'s."""

import numpy as np
import pytest

import wingman
from conftest import read_trajectory


def test_reset_and_step_return_what_gymnasium_specifies():
    env = wingman.DuelEnv(role="pursuit", opponent="matrix", time_limit_s=60)
    obs, info = env.reset(seed=7)
    assert isinstance(info, dict) and info["seed"] == 7
    assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape == (13,)
    assert env.observation_space.contains(obs)
    assert env.action_space.n == 15 and env.action_space.contains(3) and not env.action_space.contains(15)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)
    assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
    assert isinstance(info, dict)


def test_episodes_end_terminated_or_truncated_and_reset_starts_afresh():
    env = wingman.DuelEnv(role="bait", opponent="straight", time_limit_s=4)
    env.reset(seed=1)
    done = [env.step(0)[2:4] for _ in range(4)]
    assert done[-1] == (False, True) and all(d == (False, False) for d in done[:-1])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)
    obs, info = env.reset(seed=1)
    first, _ = wingman.DuelEnv(role="bait", opponent="straight", time_limit_s=4).reset(seed=1)
    np.testing.assert_array_equal(obs, first)


def test_an_interception_terminates():
    env = wingman.DuelEnv(role="pursuit", opponent="matrix", time_limit_s=300)
    rng = np.random.default_rng(0)
    for seed in range(1, 20):
        env.reset(seed=seed)
        while True:
            obs, reward, terminated, truncated, info = env.step(int(rng.integers(15)))
            if terminated or truncated:
                break
        if terminated:
            assert info["outcome"] in ("win", "lose") and info["time_s"] < 300
            return
    pytest.fail("no duel of random red against the matrix game ended before 300 s")


def test_the_same_seed_gives_the_same_episode():
    def run():
        env = wingman.DuelEnv(opponent="random", time_limit_s=30)
        obs, _ = env.reset(seed=3)
        out = [obs.tolist()]
        for k in range(30):
            obs, r, te, tr, _ = env.step(k % 15)
            out.append((obs.tolist(), r, te, tr))
            if te or tr:
                break
        return out

    assert run() == run()


def test_the_duel_equals_wingman_simulate_with_the_shipped_pursuer(simulate, root, tmp_path):
    policy = wingman.load_policy(root / "models" / "pursuit.pt")
    env = wingman.DuelEnv(role="pursuit", opponent="matrix", time_limit_s=90, record=True)
    obs, _ = env.reset(seed=1001)
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        if terminated or truncated:
            break
    env.write_replay(tmp_path)
    ours = read_trajectory(tmp_path / "trajectory.csv")
    theirs = read_trajectory(simulate("1v1", "pursuit:models/pursuit.pt", "matrix", 1001, 90) / "trajectory.csv")
    assert ours == theirs and len(ours) > 20


def test_bad_input_raises():
    env = wingman.DuelEnv(time_limit_s=10)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=1)
    for bad, error in ((15, ValueError), (-3, ValueError), (2.0, TypeError), (None, TypeError), ("1", TypeError)):
        with pytest.raises(error, match="action"):
            env.step(bad)
    env.step(np.int64(4))  # numpy integers are actions too
    with pytest.raises(ValueError, match="role"):
        wingman.DuelEnv(role="wingman")
    with pytest.raises(ValueError, match="nothere.pt: model file not found"):
        wingman.DuelEnv(opponent="team-paper:nothere.pt,nothere.pt")
