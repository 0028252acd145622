"""A short Double DQN in PyTorch that learns to intercept the straight-flying target.

Collects from wingman.VectorEnv (8 duels stepped in C++), trains a 13-128-128-15
Q-network, then flies it greedily on 100 held-out seeds (never used for training)
and prints the win rate.

    PYTHONPATH=build/python python3 examples/python/dqn_straight.py [--steps 80000] [--seed 0]
"""

import argparse
import time

import numpy as np
import torch
from torch import nn

import wingman

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--steps", type=int, default=80_000, help="environment steps in all")
parser.add_argument("--seed", type=int, default=0, help="seeds the network, exploration and training episodes")
parser.add_argument("--time-limit", type=float, default=150.0)
parser.add_argument("--eval-episodes", type=int, default=100)
parser.add_argument("--eval-seed", type=int, default=30001, help="first held-out seed of the evaluation")
args = parser.parse_args()

torch.manual_seed(args.seed)
torch.set_num_threads(1)
rng = np.random.default_rng(args.seed)
# gamma as wingman's learner: the interception's +30 must outweigh the dense reward an
# endless chase would still collect (about 1 / (1 - gamma) per episode), or the greedy
# policy learns to trail the target at 800 m forever (docs/MODEL.md)
num_envs, batch_size, gamma = 8, 128, 0.95
capacity, learning_starts, target_every = 100_000, 2_000, 500
envs = wingman.VectorEnv(num_envs, role="pursuit", opponent="straight", time_limit_s=args.time_limit)


def network():
    return nn.Sequential(nn.Linear(13, 128), nn.ReLU(), nn.Linear(128, 128), nn.ReLU(), nn.Linear(128, 15))


q, target = network(), network()
target.load_state_dict(q.state_dict())
optimiser = torch.optim.Adam(q.parameters(), lr=5e-4)
obs_buf = np.zeros((capacity, 13), np.float32)
next_buf = np.zeros((capacity, 13), np.float32)
act_buf = np.zeros(capacity, np.int64)
rew_buf = np.zeros(capacity, np.float32)
end_buf = np.zeros(capacity, np.float32)
size = cursor = updates = 0

started = time.perf_counter()
obs, _ = envs.reset(seed=args.seed * 1_000_000 + 1)  # training seeds: far from the held-out ones
wins = finished = 0
for step in range(0, args.steps, num_envs):
    epsilon = max(0.05, 1.0 - step / (0.5 * args.steps))
    with torch.no_grad():
        greedy = q(torch.from_numpy(obs)).argmax(dim=1).numpy()
    explore = rng.random(num_envs) < epsilon
    actions = np.where(explore, rng.integers(15, size=num_envs), greedy)
    next_obs, reward, terminated, truncated, infos = envs.step(actions)
    ended = terminated | truncated
    real_next = np.where(ended[:, None], infos["final_observation"], next_obs)
    idx = (cursor + np.arange(num_envs)) % capacity
    obs_buf[idx], act_buf[idx], rew_buf[idx], next_buf[idx] = obs, actions, reward, real_next
    end_buf[idx] = terminated  # a truncated episode still bootstraps
    cursor, size = (cursor + num_envs) % capacity, min(size + num_envs, capacity)
    finished += int(ended.sum())
    wins += int((infos["outcome"] == "win").sum())
    obs = next_obs
    if size >= learning_starts:
        for _ in range(num_envs // 2):  # one update per two environment steps
            b = rng.integers(size, size=batch_size)
            o, a, r = torch.from_numpy(obs_buf[b]), torch.from_numpy(act_buf[b]), torch.from_numpy(rew_buf[b])
            n, done = torch.from_numpy(next_buf[b]), torch.from_numpy(end_buf[b])
            with torch.no_grad():  # Double DQN: the online network picks, the target network values
                best = q(n).argmax(dim=1, keepdim=True)
                y = r + gamma * (1 - done) * target(n).gather(1, best).squeeze(1)
            loss = nn.functional.smooth_l1_loss(q(o).gather(1, a[:, None]).squeeze(1), y)
            optimiser.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(q.parameters(), 10.0)
            optimiser.step()
            updates += 1
            if updates % target_every == 0:
                target.load_state_dict(q.state_dict())
    if (step // num_envs) % 2000 == 0 and step > 0:
        print(f"step {step:6d}  epsilon {epsilon:.2f}  training episodes {finished}  of them won {wins}  "
              f"{time.perf_counter() - started:.0f} s", flush=True)
train_s = time.perf_counter() - started

# greedy evaluation on held-out seeds, one episode each
env = wingman.DuelEnv(role="pursuit", opponent="straight", time_limit_s=args.time_limit)
outcomes = {"win": 0, "standoff": 0, "lose": 0}
for k in range(args.eval_episodes):
    o, _ = env.reset(seed=args.eval_seed + k)
    while True:
        with torch.no_grad():
            a = int(q(torch.from_numpy(o)[None]).argmax())
        o, r, te, tr, info = env.step(a)
        if te or tr:
            outcomes[info["outcome"]] += 1
            break
rate = outcomes["win"] / args.eval_episodes
print(f"trained {args.steps} steps, {updates} updates in {train_s:.0f} s; greedy on seeds "
      f"{args.eval_seed}..{args.eval_seed + args.eval_episodes - 1}: win {outcomes['win']} / standoff "
      f"{outcomes['standoff']} / lose {outcomes['lose']} ({100 * rate:.0f} % wins)")
