"""The shipped red team (every red pursues its nearest live blue, the environment's
targets with roles=False, flying models/team.pt from load_policy) against
the matrix game, evaluated from Python; the same episodes as
`wingman eval --red team --blue matrix --seed 9001`. `--paper` flies the paper's Table I
roles instead (models/team-pursuit.pt and models/team-bait.pt; `--red team-paper`).

    PYTHONPATH=build/python python3 examples/python/eval_team.py [--scenario 2v2] [--episodes 20]
"""

import argparse
import collections
import time

import numpy as np

import wingman

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--scenario", default="2v2")
parser.add_argument("--episodes", type=int, default=20)
parser.add_argument("--seed", type=int, default=9001)
parser.add_argument("--time-limit", type=float, default=300)
parser.add_argument("--paper", action="store_true", help="the paper's Table I roles (team-paper)")
args = parser.parse_args()

if args.paper:
    policies = {"pursuit": wingman.load_policy("models/team-pursuit.pt"),
                "bait": wingman.load_policy("models/team-bait.pt")}
else:
    policies = {"pursuit": wingman.load_policy("models/team.pt")}
env = wingman.ParallelEnv(scenario=args.scenario, blue="matrix", time_limit_s=args.time_limit, roles=args.paper)
outcomes = collections.Counter()
started = time.perf_counter()
for k in range(args.episodes):
    observations, infos = env.reset(seed=args.seed + k)
    while env.agents:
        actions = {}
        for role, policy in policies.items():
            agents = [a for a in env.agents if infos[a]["role"] == role]  # in id order, as the team flies them
            if agents:
                actions.update(zip(agents, map(int, policy(np.stack([observations[a] for a in agents])))))
        observations, rewards, terminations, truncations, infos = env.step(actions)
    outcomes[env.outcome] += 1
elapsed = time.perf_counter() - started
print(f"{args.scenario}, {args.time_limit:g} s, seeds {args.seed}..{args.seed + args.episodes - 1}: "
      f"win {outcomes['win']} / standoff {outcomes['standoff']} / lose {outcomes['lose']} "
      f"({elapsed:.1f} s)")
