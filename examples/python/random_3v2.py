"""A 3v2 engagement with random red actions against the matrix-game blue team,
recorded and written as a replay (open replay.html in a browser).

    PYTHONPATH=build/python python3 examples/python/random_3v2.py [--seed 1] [--out out/python-random]
"""

import argparse

import wingman

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--out", default="out/python-random")
args = parser.parse_args()

env = wingman.ParallelEnv(scenario="3v2", blue="matrix", time_limit_s=300, record=True)
observations, infos = env.reset(seed=args.seed)
print("agents:", env.agents, "roles:", {a: (i["role"], i["target"]) for a, i in infos.items()})
for a in env.possible_agents:  # seeded samplers: the same --seed flies the same episode
    env.action_space(a).seed(args.seed + int(a[3:]))
returns = {a: 0.0 for a in env.possible_agents}
while env.agents:
    actions = {a: env.action_space(a).sample() for a in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
    for a, r in rewards.items():
        returns[a] += r
    for a in infos:
        for event in infos[a]["events"]:
            by = f" by {event['by']}" if event["by"] else ""
            print(f"t={event['t_s']:6.1f} s  {event['target']} {event['kind']}{by}")
        break
print(f"outcome: {env.outcome} after {env.time_s:.0f} s; returns:", {a: round(r, 1) for a, r in returns.items()})
env.write_replay(args.out, red_name="random (python)")
print(f"wrote {args.out}/replay.html, replay.acmi, trajectory.csv, summary.json")
