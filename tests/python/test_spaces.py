"""wingman.spaces: the fallback Box/Discrete/MultiDiscrete (always defined, used when
Gymnasium is absent), and the package's spaces whichever classes they are."""

import numpy as np

from wingman import spaces


def test_the_observation_and_action_spaces():
    box = spaces.observation_space(seed=3)
    assert box.shape == (13,) and box.dtype == np.float32
    assert box.low[10] == -1 and box.high[10] == 3 and box.high[0] == 1
    x = box.sample()
    assert box.contains(x)
    assert not box.contains(np.full(13, 1.5, dtype=np.float32))
    np.testing.assert_array_equal(spaces.observation_space(seed=3).sample(), x)
    d = spaces.action_space(seed=1)
    assert d.n == 15 and d.contains(0) and d.contains(np.int64(14)) and not d.contains(15)


def test_fallback_box_contains_samples_and_seeds():
    box = spaces.FallbackBox(spaces.OBSERVATION_LOW, spaces.OBSERVATION_HIGH, seed=3)
    x = box.sample()
    assert box.contains(x) and x in box
    assert not box.contains(np.full(13, 1.5, dtype=np.float32))
    assert not box.contains(np.zeros(12, dtype=np.float32))
    assert not box.contains(np.zeros(13, dtype=np.float64))  # float64 does not cast safely to float32
    np.testing.assert_array_equal(spaces.FallbackBox(spaces.OBSERVATION_LOW, spaces.OBSERVATION_HIGH, seed=3).sample(), x)


def test_fallback_discrete_contains_integers_only():
    d = spaces.FallbackDiscrete(15, seed=1)
    assert d.n == 15 and d.contains(0) and d.contains(np.int64(14))
    assert not d.contains(15) and not d.contains(-1) and not d.contains(1.0) and not d.contains(True)
    assert all(d.contains(d.sample()) for _ in range(100))
    assert d.seed(7) == [7]


def test_fallback_multidiscrete():
    m = spaces.FallbackMultiDiscrete([15, 15, 15], seed=0)
    assert m.shape == (3,) and m.contains(m.sample())
    assert not m.contains(np.array([0, 15, 0]))
