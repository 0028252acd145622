#!/usr/bin/env bash
# Installs every Debian package Wingman needs to build, test, benchmark and plot,
# then the replay viewer's npm packages (web/, exactly as web/package-lock.json pins them).
# Idempotent: packages already present are left alone.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  libtorch-dev libopenblas0-openmp
  libdnnl-dev               # oneDNN: the learner's GEMMs (LibTorch links the same library)
  clang libclang-rt-14-dev  # the libFuzzer targets (scripts/fuzz.sh)
  clang-format git          # the house style's check (scripts/check_format.sh)
  python3                   # the kill-and-resume test's checks
  chromium                  # the replay viewer's browser tests (headless, software WebGL)
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python package and its tests
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install . (pyproject.toml)
  python3-torch             # the Python examples' DQN
  openmpi-bin libopenmpi-dev  # mpirun: data-parallel train and distributed eval, their tests
)
# Node.js and npm bundle the viewer at build time; a machine that has them already
# (e.g. from NodeSource, whose nodejs package includes npm) keeps its own.
command -v node > /dev/null || packages+=(nodejs)
command -v npm > /dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present" >&2
fi

# the viewer's bundler (esbuild), libraries (three.js, uPlot) and browser driver (playwright-core)
web="$(dirname "$0")/../web"
if [ ! -f "$web/node_modules/.package-lock.json" ] || ! cmp -s "$web/package-lock.json" "$web/node_modules/.wingman-lock"; then
  echo "setup: npm ci in web/" >&2
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.wingman-lock)
fi
