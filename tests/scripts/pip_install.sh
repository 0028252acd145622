#!/usr/bin/env bash
# `pip install .` (pyproject.toml, setup.py) as the README gives it: offline, into a fresh
# virtual environment over Debian's packages, from the CMake build the tests ran on; then
# the installed package, imported away from the source tree, steps an engagement and
# evaluates the shipped team with the models it carries.
# Usage: pip_install.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
src=$1
build=$2
python=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/wingman_pip.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "pip_install.sh: $*" >&2; exit 1; }
"$python" -m venv --system-site-packages "$work/venv" || fail "no venv (expected python3-venv)"
(cd "$src" && WINGMAN_BUILD_DIR=$build "$work/venv/bin/pip" install -q --no-build-isolation --no-index \
  --no-cache-dir . > "$work/pip.log" 2>&1) || { tail -5 "$work/pip.log" >&2; fail "pip install failed"; }
cd "$work"
"$work/venv/bin/python" - "$work/venv" <<'PY' || fail "the installed package does not work"
import sys, wingman
assert wingman.__file__.startswith(sys.argv[1]), wingman.__file__  # the installed copy, not the tree's
env = wingman.ParallelEnv(scenario="2v1", blue="matrix")
obs, infos = env.reset(seed=3)
assert len(obs) == 2, obs
for _ in range(5):
    obs, rewards, terminations, truncations, infos = env.step({a: 0 for a in env.agents})
# the shipped team flies from any folder: its models travel with the package
import os
assert os.environ["WINGMAN_MODELS"].startswith(sys.argv[1]), os.environ["WINGMAN_MODELS"]
rows = wingman.evaluate(red="team+shield", scenarios=["2v1"], time_limits_s=[30], episodes=2, seed=5, jobs=1)
assert len(rows) == 1 and rows[0]["episodes"] == 2 and rows[0]["shield_overrides"] is not None, rows
PY
"$work/venv/bin/pip" uninstall -q -y wingman || fail "pip uninstall failed"
echo "pip_install.sh: installed, imported, stepped, uninstalled"
