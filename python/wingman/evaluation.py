"""`wingman eval`'s table from Python."""

from . import _wingman
from .envs import _check_seed, _settings_args


def evaluate(red="team+shield", blue="matrix", scenarios=("2v1", "2v2", "3v2"), time_limits_s=(60, 180, 300),
             episodes=100, seed=1, jobs=0, config=None, set=None):
    """Plays `episodes` fixed-seed episodes (episode k flies seed + k) in every
    (scenario, time limit) cell, red flying `red` and blue `blue` (any policy spec of
    the wingman command; the default red is the shipped team behind its shield, as
    the main job flies it), and returns the cells as `wingman eval` tabulates them:
    one dict each, with "scenario", "time_limit_s", "episodes", "win", "standoff",
    "lose" (red's side), "mean_win_time_s", "mean_lose_time_s", "red_survival",
    "mean_distance_m" and "shield_overrides" (a fraction; None without a red shield).
    Runs in C++ over `jobs` threads (0: one per core) with the GIL released; the same
    numbers as `wingman eval` with the same arguments."""
    if isinstance(scenarios, str):
        scenarios = [scenarios]
    if isinstance(time_limits_s, (int, float)):
        time_limits_s = [time_limits_s]
    config, overrides = _settings_args(config, set)
    return _wingman.evaluate([str(s) for s in scenarios], str(red), str(blue), [float(t) for t in time_limits_s],
                             int(episodes), _check_seed(seed), int(jobs), config, overrides)
