"""Shared fixtures of the Python package's tests. ctest runs them with PYTHONPATH
set to build/python, WINGMAN_BINARY to the built command and the repository root as
the working directory (the shipped models are found under models/)."""

import csv
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def wingman_binary():
    path = os.environ.get("WINGMAN_BINARY", str(ROOT / "build" / "wingman"))
    if not Path(path).exists():
        pytest.fail(f"{path}: the wingman command is not built (set WINGMAN_BINARY)")
    return path


@pytest.fixture(scope="session")
def simulate(wingman_binary, tmp_path_factory):
    """Runs `wingman simulate` and returns the folder it wrote."""

    def run(scenario, red, blue, seed, time_limit_s):
        out = tmp_path_factory.mktemp("simulate")
        subprocess.run([wingman_binary, "simulate", "--scenario", scenario, "--red", red, "--blue", blue,
                        "--seed", str(seed), "--time-limit", str(time_limit_s), "--out", str(out)],
                       check=True, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return out

    return run


def read_trajectory(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
