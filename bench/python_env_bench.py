"""Python step rates of the wingman package beside the C++ benchmark of the same step,
in one run (the machine is noisy: compare within a run).

    PYTHONPATH=build/python python3 bench/python_env_bench.py [--steps 200000]

Prints DuelEnv.step and VectorEnv(8).step rates against the straight target, the
C++ figure (build/bench/wingman_env_bench, BM_DuelStepStraight), the per-call
overhead of one DuelEnv step over the C++ step, and VectorEnv's rate over C++'s.
"""

import argparse
import json
import subprocess
import time

import numpy as np

import wingman

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--steps", type=int, default=200_000)
parser.add_argument("--bench", default="build/bench/wingman_env_bench")
parser.add_argument("--repeats", type=int, default=3)
args = parser.parse_args()


def duel_rate():
    env = wingman.DuelEnv(role="pursuit", opponent="straight", time_limit_s=300)
    env.reset(seed=1)
    step = env.step
    started = time.perf_counter()
    for _ in range(args.steps):
        _, _, terminated, truncated, _ = step(3)
        if terminated or truncated:
            env.reset()
    return args.steps / (time.perf_counter() - started)


def vector_rate(n=8):
    env = wingman.VectorEnv(n, role="pursuit", opponent="straight", time_limit_s=300)
    env.reset(seed=1)
    actions = np.full(n, 3, dtype=np.int32)
    calls = args.steps // n
    started = time.perf_counter()
    for _ in range(calls):
        env.step(actions)
    return calls * n / (time.perf_counter() - started)


def cpp_rate():
    out = subprocess.run([args.bench, "--benchmark_filter=BM_DuelStepStraight", "--benchmark_format=json",
                          "--benchmark_min_time=1"], check=True, capture_output=True, text=True).stdout
    bench = json.loads(out)["benchmarks"][0]
    return bench["items_per_second"]


rows = []
for r in range(args.repeats):  # interleaved, so that a noisy moment hits all three
    rows.append((cpp_rate(), duel_rate(), vector_rate()))
cpp, duel, vec = (float(np.median([row[k] for row in rows])) for k in range(3))
print(f"C++ step (BM_DuelStepStraight): {cpp:10.0f} steps/s  {1e6 / cpp:6.2f} us/step")
print(f"DuelEnv.step from Python:       {duel:10.0f} steps/s  {1e6 / duel:6.2f} us/step"
      f"  -> per-call overhead {1e6 / duel - 1e6 / cpp:5.2f} us")
print(f"VectorEnv(8).step from Python:  {vec:10.0f} env steps/s  {1e6 / vec:6.2f} us/env step"
      f"  -> C++ rate / VectorEnv rate = {cpp / vec:4.2f}")
print(f"(medians of {args.repeats} interleaved runs of {args.steps} steps each)")
