"""Wingman for Python: multi-UAV pursuit-evasion engagements as PettingZoo- and
Gymnasium-style environments, vectorised in C++, with Wingman's matrix-game
opponents, role allocation, trained models and replay writers.

    import wingman
    env = wingman.ParallelEnv(scenario="3v2", blue="matrix")
    obs, infos = env.reset(seed=1)
"""

from ._wingman import ACTION_COUNT, OBSERVATION_SIZE, ConfigError, ModelError, UsageError  # noqa: F401
from .envs import DuelEnv, ParallelEnv, VectorEnv  # noqa: F401
from .policy import Policy, load_policy  # noqa: F401
from . import spaces  # noqa: F401

__all__ = ["ParallelEnv", "DuelEnv", "VectorEnv", "Policy", "load_policy", "spaces", "ACTION_COUNT",
           "OBSERVATION_SIZE", "ConfigError", "ModelError", "UsageError"]
