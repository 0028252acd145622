"""Wingman's engagements in the PettingZoo Parallel and Gymnasium APIs.

Every step runs in C++ (wingman._wingman) with the GIL released; these classes turn
its arrays into the dictionaries and tuples the two APIs specify."""

import os

import numpy as np

from . import _wingman
from . import spaces

# The APIs' own base classes when they are importable (neither is packaged in Debian
# 12): isinstance checks and their wrappers then accept these environments.
try:
    from pettingzoo import ParallelEnv as _ParallelBase
except ImportError:
    _ParallelBase = object
try:
    from gymnasium import Env as _GymnasiumBase
except ImportError:
    _GymnasiumBase = object

_OUTCOMES = np.array(_wingman.OUTCOMES, dtype=object)  # by the simulator's outcome code
_MAX_SEED = 2**64 - 1


def _setting_text(key, value):
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            raise ValueError(f"set: {key} = {value!r}, expected a finite number")
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"set: {key} = {value!r}, expected a number, a bool or a string")


def _settings_args(config, set):
    """config (a TOML file or None) and set (one 'section.key=value', a list of them, or a
    dict {"section.key": value}) as the command's --config and --set."""
    if config is None:
        config = ""
    if isinstance(set, str):
        set = [set]
    if isinstance(set, dict):
        if not all(isinstance(k, str) for k in set):
            raise TypeError("set: expected 'section.key' strings as the dict's keys")
        set = [f"{k}={_setting_text(k, v)}" for k, v in set.items()]
    overrides = list(set or [])
    if not all(isinstance(s, str) for s in overrides):
        raise TypeError("set: expected 'section.key=value' strings, or a dict {'section.key': value}")
    return os.fspath(config), overrides


def _check_observation(observation, presets=("paper", "extended", "proximity")):
    if observation not in presets:
        raise ValueError(f"observation {observation!r}: expected " + " or ".join(repr(p) for p in presets) +
                         " (a model's input width says which it was trained on)")
    return observation


def _check_seed(seed):
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed {seed!r}: expected an integer in [0, 2**64)")
    if not 0 <= int(seed) <= _MAX_SEED:
        raise ValueError(f"seed {seed}: expected an integer in [0, 2**64)")
    return int(seed)


class _Seeds:
    """reset(seed=K) plays seed K; reset() then plays the next seed (K + 1, ...), as
    `wingman eval` numbers its episodes. Unseeded, the first seed is drawn at random."""

    def __init__(self):
        self.next = None

    def take(self, seed):
        if seed is not None:
            self.next = _check_seed(seed)
        elif self.next is None:
            self.next = int(np.random.SeedSequence().generate_state(1, np.uint64)[0])
        seed = self.next
        self.next = (seed + 1) & _MAX_SEED
        return seed


def _check_action(agent, action):
    if isinstance(action, (bool, np.bool_)):
        raise TypeError(f"{agent}: action {action!r}, expected an integer in [0, 15)")
    if isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
        action = int(action)
    if not isinstance(action, (int, np.integer)):
        raise TypeError(f"{agent}: action {action!r}, expected an integer in [0, 15)")
    if not 0 <= int(action) < spaces.ACTION_COUNT:
        raise ValueError(f"{agent}: action {action}, expected an integer in [0, 15)")
    return int(action)


class _Engagement:
    """What ParallelEnv and DuelEnv share: one engagement (self._env) and its replay."""

    render_mode = None  # replays are written with write_replay, not rendered live

    @property
    def outcome(self):
        """"win", "standoff" or "lose" (red's side) once the episode ended, else "ongoing"."""
        return self._env.outcome

    def write_replay(self, directory, red_name="python"):
        """Writes summary.json, trajectory.csv, replay.acmi and replay.html of the
        episode so far (the environment must be made with record=True)."""
        self._env.write_replay(os.fspath(directory), str(red_name))

    def render(self):
        return None

    def close(self):
        pass


class ParallelEnv(_Engagement, _ParallelBase):
    """An N v M engagement with the PettingZoo Parallel API.

    Every live red UAV is an agent ("red0", "red1", ...). Each observes its assigned
    target (13 numbers, paper eq. 10), acts once per 1-s decision (15 actions) and is
    rewarded as its role (pursuit or bait) against that target, with the roles and
    targets from Wingman's allocation (paper Table I, re-allocated every 10 decisions
    and after each removal). The blue team flies `blue`, any policy spec of the
    wingman command: "matrix", "straight", "circle", "random", "pursuit:PATH",
    "team", ... An agent leaves `agents` once removed and takes no action after.

    Options: `roles=False` makes every red a pursuer of its nearest blue (as
    the shipped `team` flies); `observation` is "paper" (the paper's 13 numbers),
    "extended" (33) or "proximity" (37), the preset of the model that flies the agents; `time_limit_s`; `config` and `set` as the
    command's --config and --set; `record=True` keeps the episode for write_replay.
    """

    metadata = {"name": "wingman_parallel_v0", "render_modes": []}

    def __init__(self, scenario="2v2", blue="matrix", time_limit_s=300.0, roles=True, observation="paper",
                 record=False, config=None, set=None):
        _check_observation(observation)
        if not isinstance(roles, (bool, np.bool_)):
            raise TypeError(f"roles {roles!r}: expected True or False")
        config, overrides = _settings_args(config, set)
        self._blue = blue
        self._env = _wingman.Env(str(scenario), str(blue), float(time_limit_s), None, bool(roles), bool(record),
                                 config, overrides, observation)
        names = self._env.uav_names()
        self._names = names
        self.possible_agents = names[: self._env.red_count]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._observation_spaces = {a: spaces.observation_space(preset=observation) for a in self.possible_agents}
        self._action_spaces = {a: spaces.action_space() for a in self.possible_agents}
        n = len(names)
        self.state_space = spaces.Box(-np.inf, np.inf, shape=(n * 8,), dtype=np.float32)
        self._seeds = _Seeds()
        self.agents = []
        self._started = False

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        return self._observation_spaces[self._known(agent)]

    def action_space(self, agent):
        return self._action_spaces[self._known(agent)]

    def _known(self, agent):
        if agent not in self._index:
            raise KeyError(f"agent {agent!r}: expected one of {self.possible_agents}")
        return agent

    def _infos(self, agents, events):
        infos = {}
        for a in agents:
            i = self._index[a]
            t = self._env.target(i)
            infos[a] = {"role": self._env.role(i), "target": self._names[t] if t >= 0 else None, "events": events}
        return infos

    def _events(self):
        name = lambda i: self._names[i] if i >= 0 else None  # noqa: E731
        return [{"t_s": t, "kind": k, "by": name(b), "target": name(v)} for t, k, b, v in self._env.events()]

    def reset(self, seed=None, options=None):
        """Starts the episode of `seed` (the one `wingman simulate --seed` flies)."""
        if options:
            raise ValueError(f"options {options!r}: this environment takes none (pass settings to the constructor)")
        self._env.reset(self._seeds.take(seed))
        self._started = True
        self.agents = [self.possible_agents[i] for i in self._env.agents()]
        obs = self._env.observations()
        return {a: obs[self._index[a]] for a in self.agents}, self._infos(self.agents, [])

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step before reset")
        if not self.agents:
            raise RuntimeError("step after the episode ended: call reset")
        if not isinstance(actions, dict):
            raise TypeError(f"actions: expected a dict {{agent: action}}, got {type(actions).__name__}")
        batch = np.full(len(self.possible_agents), -1, dtype=np.int32)
        for agent, action in actions.items():
            if agent not in self._index:
                raise KeyError(f"agent {agent!r}: expected one of {self.possible_agents}")
            if agent not in self.agents:
                raise ValueError(f"agent {agent!r} was removed and takes no action")
            batch[self._index[agent]] = _check_action(agent, action)
        missing = [a for a in self.agents if batch[self._index[a]] < 0]
        if missing:
            raise ValueError(f"no action for {missing}: every agent in agents acts")
        acting = list(self.agents)
        reward, terminated, truncated, done = self._env.step(batch)
        events = self._events()
        obs = self._env.observations()
        observations, rewards, terms, truncs = {}, {}, {}, {}
        for a in acting:
            i = self._index[a]
            observations[a] = obs[i]
            rewards[a] = float(reward[i])
            terms[a] = bool(terminated[i])
            truncs[a] = bool(truncated[i])
        self.agents = [self.possible_agents[i] for i in self._env.agents()]
        # an agent that left this step: its last observation, role and target
        infos = self._infos(acting, events)
        if done:
            for a in acting:
                infos[a]["outcome"] = self._env.outcome
        return observations, rewards, terms, truncs, infos

    def state(self):
        """Every UAV (reds, then blues): x/10 km, y/10 km, then z, v, gamma, psi scaled
        as in the observation, team (0 red, 1 blue), alive; flattened, float32."""
        return self._env.state().reshape(-1)

    @property
    def time_s(self):
        return self._env.time_s



class DuelEnv(_Engagement, _GymnasiumBase):
    """One red UAV (the agent) against one blue with the Gymnasium API.

    `role` "pursuit" or "bait" sets the reward; `opponent` is any policy spec of the
    wingman command ("matrix", "straight", "circle", "random", "pursuit:PATH", ...).
    `terminated` when either UAV is removed, `truncated` at the time limit.
    """

    metadata = {"render_modes": []}

    def __init__(self, role="pursuit", opponent="matrix", time_limit_s=300.0, observation="paper", record=False,
                 config=None, set=None):
        _check_observation(observation)
        config, overrides = _settings_args(config, set)
        self._env = _wingman.Env("1v1", str(opponent), float(time_limit_s), str(role), True, bool(record), config,
                                 overrides, observation)
        self.role = role
        self.observation_space = spaces.observation_space(preset=observation)
        self.action_space = spaces.action_space()
        self._seeds = _Seeds()
        self._started = False
        self._over = False

    def reset(self, seed=None, options=None):
        if options:
            raise ValueError(f"options {options!r}: this environment takes none (pass settings to the constructor)")
        self._env.reset(self._seeds.take(seed))
        self._started = True
        self._over = False
        return self._env.observation(0), {"seed": self._env.seed}

    def step(self, action):
        if not self._started or self._over:
            raise RuntimeError("step before reset, or after the episode ended: call reset")
        obs, reward, terminated, truncated = self._env.duel_step(_check_action("red0", action))
        if terminated or truncated:
            self._over = True
            return obs, reward, terminated, truncated, {"outcome": self._env.outcome, "time_s": self._env.time_s}
        return obs, reward, terminated, truncated, {}



class VectorEnv:
    """`num_envs` duels stepped together in C++ with the GIL released.

    reset(seed=K) starts environment i on seed K + i; each later episode of
    environment i takes seed K + i + num_envs * k, so the batch plays every seed
    from K on exactly once (an unseeded reset() continues past the seeds played).
    Automatic reset in the same step (Gymnasium's "same-step" autoreset mode): where
    an episode ended, `obs` is the next episode's first
    observation and infos["final_observation"] the last one of the ended episode
    (rows valid where infos["_final_observation"]); infos["outcome"] holds "win",
    "standoff" or "lose" there and "ongoing" elsewhere, infos["seed"] the seed of the
    episode each step belonged to.
    """

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}
    render_mode = None

    def __init__(self, num_envs, role="pursuit", opponent="matrix", time_limit_s=300.0, observation="paper",
                 config=None, set=None):
        _check_observation(observation, presets=("paper",))  # a duel's wider blocks are empty
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs {num_envs!r}: expected an integer")
        config, overrides = _settings_args(config, set)
        self._env = _wingman.VectorDuel(int(num_envs), str(role), str(opponent), float(time_limit_s), config,
                                        overrides)
        self.num_envs = int(num_envs)
        self.single_observation_space = spaces.observation_space()
        self.single_action_space = spaces.action_space()
        self.observation_space = spaces.Box(
            np.broadcast_to(spaces.OBSERVATION_LOW, (self.num_envs, 13)),
            np.broadcast_to(spaces.OBSERVATION_HIGH, (self.num_envs, 13)),
            dtype=np.float32,
        )
        self.action_space = spaces.MultiDiscrete(np.full(self.num_envs, spaces.ACTION_COUNT))
        self._seeds = _Seeds()
        self._started = False

    def reset(self, seed=None, options=None):
        if options:
            raise ValueError(f"options {options!r}: this environment takes none")
        if seed is None and self._started:
            seed = self._env.next_base_seed
        base = self._seeds.take(seed)
        self._started = True
        return self._env.reset(base), {"seed": base + np.arange(self.num_envs, dtype=np.uint64)}

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step before reset")
        a = np.asarray(actions)
        if a.shape != (self.num_envs,) or not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"actions: expected {self.num_envs} integers in [0, 15), got {a.dtype} of shape {a.shape}")
        bad = np.flatnonzero((a < 0) | (a >= spaces.ACTION_COUNT))
        if bad.size:  # before the cast to int32, which would wrap 2**32 + 3 to 3
            raise ValueError(f"environment {bad[0]}: action {a[bad[0]]}, expected an integer in [0, 15)")
        obs, reward, terminated, truncated, final_obs, outcome, seeds = self._env.step(a.astype(np.int32, copy=False))
        ended = terminated | truncated
        infos = {
            "final_observation": final_obs,
            "_final_observation": ended,
            "outcome": _OUTCOMES[outcome],
            "seed": seeds,
        }
        return obs, reward, terminated, truncated, infos

    def close(self):
        pass
