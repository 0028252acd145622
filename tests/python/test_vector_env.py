"""wingman.VectorEnv: equal to N single duels, automatic reset, the GIL released."""

import threading
import time

import numpy as np
import pytest

import wingman


def test_vector_env_equals_n_single_envs_through_automatic_resets():
    n, base, steps = 4, 100, 40
    vec = wingman.VectorEnv(n, role="pursuit", opponent="random", time_limit_s=12)
    obs, info = vec.reset(seed=base)
    assert obs.shape == (n, 13) and obs.dtype == np.float32
    assert vec.observation_space.contains(obs)
    np.testing.assert_array_equal(info["seed"], base + np.arange(n))
    singles = [wingman.DuelEnv(role="pursuit", opponent="random", time_limit_s=12) for _ in range(n)]
    episode = [0] * n
    single_obs = [s.reset(seed=base + i)[0] for i, s in enumerate(singles)]
    rng = np.random.default_rng(5)
    resets = 0
    for _ in range(steps):
        actions = rng.integers(15, size=n)
        obs, reward, terminated, truncated, infos = vec.step(actions)
        for i, s in enumerate(singles):
            o, r, te, tr, inf = s.step(int(actions[i]))
            assert (te, tr) == (bool(terminated[i]), bool(truncated[i]))
            assert np.float32(r) == reward[i]
            assert infos["seed"][i] == base + i + n * episode[i]
            if te or tr:
                np.testing.assert_array_equal(infos["final_observation"][i], o)
                assert infos["_final_observation"][i] and infos["outcome"][i] == inf["outcome"]
                episode[i] += 1
                o, _ = s.reset(seed=base + i + n * episode[i])
                resets += 1
            else:
                assert infos["outcome"][i] == "ongoing" and not infos["_final_observation"][i]
            np.testing.assert_array_equal(obs[i], o)
    assert resets >= n * 3  # every environment went through automatic resets


def test_another_python_thread_runs_while_step_runs():
    """With the GIL held, a counting thread would stand still during the C++ step."""
    n = 2000  # a step of ~0.1 s, far longer than Python's 5-ms thread switch interval
    vec = wingman.VectorEnv(n, opponent="matrix", time_limit_s=300)
    vec.reset(seed=1)
    actions = np.zeros(n, dtype=np.int64)
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    try:
        time.sleep(0.2)
        before = counter[0]
        started = time.perf_counter()
        time.sleep(0.2)
        solo_rate = (counter[0] - before) / (time.perf_counter() - started)
        during = []
        for _ in range(3):
            before = counter[0]
            started = time.perf_counter()
            vec.step(actions)
            elapsed = time.perf_counter() - started
            during.append((counter[0] - before) / elapsed)
    finally:
        stop.set()
        worker.join()
    if elapsed < 0.03:
        pytest.skip(f"one step took {elapsed * 1e3:.2f} ms: too short to tell on this machine")
    assert max(during) > 0.4 * solo_rate, f"counting at {max(during) / solo_rate:.0%} of its own rate during step"


def test_an_unseeded_reset_continues_past_every_seed_played():
    vec = wingman.VectorEnv(3, opponent="straight", time_limit_s=2)
    vec.reset(seed=10)
    seen = set()
    for _ in range(5):  # 2-s episodes: every environment restarts twice
        seen.update(int(s) for s in vec.step([0, 0, 0])[4]["seed"])
    _, info = vec.reset()
    assert not seen & set(int(s) for s in info["seed"]), (seen, info["seed"])


def test_bad_input_raises():
    with pytest.raises(ValueError, match="num_envs 0"):
        wingman.VectorEnv(0)
    with pytest.raises(TypeError, match="num_envs"):
        wingman.VectorEnv(2.5)
    vec = wingman.VectorEnv(3, opponent="straight", time_limit_s=10)
    with pytest.raises(RuntimeError, match="reset"):
        vec.step([0, 0, 0])
    vec.reset(seed=1)
    with pytest.raises(ValueError, match="expected 3 integers"):
        vec.step([0, 0])
    with pytest.raises(ValueError, match="expected 3 integers"):
        vec.step([0.5, 0, 0])
    with pytest.raises(ValueError, match=r"environment 1: action 15"):
        vec.step([0, 15, 0])
    with pytest.raises(ValueError, match=r"environment 2: action 4294967299"):
        vec.step(np.array([0, 0, 2**32 + 3], dtype=np.int64))
