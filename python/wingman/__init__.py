"""Wingman for Python: multi-UAV pursuit-evasion engagements as PettingZoo- and
Gymnasium-style environments, vectorised in C++, with Wingman's matrix-game
opponents, role allocation, trained models and replay writers.

    import wingman
    env = wingman.ParallelEnv(scenario="3v2", blue="matrix")
    obs, infos = env.reset(seed=1)
    wingman.evaluate(red="team+shield", scenarios=["2v2"], episodes=20)  # eval's table

The bare specs' shipped models are read from $WINGMAN_MODELS, which importing the
package sets (when unset) to the models it carries or to its checkout's models/.
"""

import os as _os
from pathlib import Path as _Path


def _shipped_models():
    """The folder the bare specs ("team", "team-paper", ...) read their models from:
    $WINGMAN_MODELS if set; else the models an installed package carries; else the
    models/ of the checkout this package was built in (build/python/wingman)."""
    here = _Path(__file__).resolve().parent
    for folder in (here / "models", here.parents[2] / "models"):
        if (folder / "team.pt").is_file():
            return str(folder)
    return None


if not _os.environ.get("WINGMAN_MODELS"):
    _models = _shipped_models()
    if _models:
        _os.environ["WINGMAN_MODELS"] = _models

from ._wingman import ACTION_COUNT, OBSERVATION_SIZE, ConfigError, ModelError, UsageError  # noqa: F401
from .envs import DuelEnv, ParallelEnv, VectorEnv  # noqa: F401
from .evaluation import evaluate  # noqa: F401
from .policy import Policy, load_policy  # noqa: F401
from . import spaces  # noqa: F401

__all__ = ["ParallelEnv", "DuelEnv", "VectorEnv", "evaluate", "Policy", "load_policy", "spaces", "ACTION_COUNT",
           "OBSERVATION_SIZE", "ConfigError", "ModelError", "UsageError"]
