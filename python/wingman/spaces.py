"""Observation and action spaces: Gymnasium's when it is importable, otherwise small
classes with the same attributes and methods (shape, dtype, low, high, n, sample,
contains, seed), so that code written against Gymnasium's spaces runs either way.
The fallbacks are always defined (FallbackBox, FallbackDiscrete, FallbackMultiDiscrete)."""

import numpy as np


class Space:
    """What the fallback spaces share: a shape, a dtype and a seedable sampler."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds the space's sampler; returns [seed] as Gymnasium does."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)

class FallbackBox(Space):
    """Real vectors with per-element bounds low <= x <= high."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")
        super().__init__(shape, dtype, seed)

    def sample(self):
        return self.np_random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (
            x.shape == self.shape
            and np.can_cast(x.dtype, self.dtype)
            and bool(np.all(x >= self.low))
            and bool(np.all(x <= self.high))
        )

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, FallbackBox)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )

class FallbackDiscrete(Space):
    """The integers start, ..., start + n - 1."""

    def __init__(self, n, seed=None, start=0):
        if int(n) <= 0:
            raise ValueError("Discrete: n must be positive")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self):
        return np.int64(self.start + self.np_random.integers(self.n))

    def contains(self, x):
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return int(self.start) <= v < int(self.start + self.n)

    def __repr__(self):
        return f"Discrete({self.n})"

    def __eq__(self, other):
        return isinstance(other, FallbackDiscrete) and self.n == other.n and self.start == other.start

class FallbackMultiDiscrete(Space):
    """A vector of integers, element i in [0, nvec[i])."""

    def __init__(self, nvec, dtype=np.int64, seed=None):
        self.nvec = np.asarray(nvec, dtype=dtype)
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self):
        return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (
            x.shape == self.shape
            and np.issubdtype(x.dtype, np.integer)
            and bool(np.all(x >= 0))
            and bool(np.all(x < self.nvec))
        )

    def __repr__(self):
        return f"MultiDiscrete({self.nvec})"

    def __eq__(self, other):
        return isinstance(other, FallbackMultiDiscrete) and np.array_equal(self.nvec, other.nvec)


try:  # pragma: no cover - depends on what is installed
    from gymnasium.spaces import Box, Discrete, MultiDiscrete  # noqa: F401

    GYMNASIUM = True
except ImportError:
    Box, Discrete, MultiDiscrete = FallbackBox, FallbackDiscrete, FallbackMultiDiscrete
    GYMNASIUM = False


# The observation (paper eq. 10, as scaled by wingman): every number in [-1, 1]
# except the distance, d / 10 km - 1, clipped to [-1, 3].
OBSERVATION_LOW = np.full(13, -1.0, dtype=np.float32)
OBSERVATION_HIGH = np.ones(13, dtype=np.float32)
OBSERVATION_HIGH[10] = 3.0
ACTION_COUNT = 15


# A watched UAV's block of the wider presets (docs/MODEL.md §20): present (0 or 1), then the
# paper's last nine numbers for it; the proximity preset adds two numbers in [-1, 1] per block.
_BLOCK_LOW = np.concatenate([[0.0], OBSERVATION_LOW[4:]]).astype(np.float32)
_BLOCK_HIGH = np.concatenate([[1.0], OBSERVATION_HIGH[4:]]).astype(np.float32)
OBSERVATION_BOUNDS = {
    "paper": (OBSERVATION_LOW, OBSERVATION_HIGH),
    "extended": (np.concatenate([OBSERVATION_LOW, _BLOCK_LOW, _BLOCK_LOW]),
                 np.concatenate([OBSERVATION_HIGH, _BLOCK_HIGH, _BLOCK_HIGH])),
}
OBSERVATION_BOUNDS["proximity"] = (
    np.concatenate([OBSERVATION_BOUNDS["extended"][0], np.full(4, -1.0, dtype=np.float32)]),
    np.concatenate([OBSERVATION_BOUNDS["extended"][1], np.ones(4, dtype=np.float32)]),
)


def observation_space(seed=None, preset="paper"):
    low, high = OBSERVATION_BOUNDS[preset]
    return Box(low, high, dtype=np.float32, seed=seed)


def action_space(seed=None):
    return Discrete(ACTION_COUNT, seed=seed)
