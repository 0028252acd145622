"""Trained models as Python callables."""

import os

import numpy as np

from . import _wingman


class Policy:
    """A model file written by `wingman train` (a shipped one under models/, or your
    own): observations -> greedy actions, as the wingman command flies it."""

    def __init__(self, path):
        self._net = _wingman.Policy(os.fspath(path))
        self.path = os.fspath(path)

    @property
    def role(self):
        """"pursuit" or "bait": the reward the model was trained on."""
        return self._net.role

    @property
    def hidden(self):
        return list(self._net.hidden)

    def __call__(self, observations):
        """(n, 13) observations -> (n,) int64 actions; a single (13,) observation -> an int."""
        obs = np.asarray(observations, dtype=np.float32)
        if obs.ndim == 1:
            return int(self._net.act(obs.reshape(1, -1))[0])
        return self._net.act(obs)

    def q_values(self, observations):
        """(n, 13) observations -> (n, 15) Q-values."""
        obs = np.asarray(observations, dtype=np.float32)
        return self._net.q_values(obs.reshape(1, -1) if obs.ndim == 1 else obs)

    def __repr__(self):
        return f"Policy({self.path!r}, role={self.role!r}, hidden={self.hidden})"


def load_policy(path):
    """Loads a model file (e.g. "models/team-pursuit.pt") as a callable Policy."""
    return Policy(path)
