#!/usr/bin/env bash
# Installs the Debian packages covsim builds and runs with, only if any is missing (a re-run
# when all are installed takes well under a second); ccache and clang (libFuzzer and its
# runtime) serve scripts/test.sh and scripts/fuzz.sh, parallel, slurm-wlm and munge the
# cluster tests, python3-numpy the check that NumPy loads the .npy maps, python3-pip,
# python3-venv, python3-setuptools and python3-wheel `pip install .` offline. Used by
# scripts/run.sh, test.sh and fuzz.sh; set COVSIM_SKIP_SETUP=1 to skip it (e.g. on a
# non-Debian system where you installed the equivalents yourself).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libeigen3-dev libopencv-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libboost-math-dev gnuplot-nox
  libbullet-dev libassimp-dev
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libegl-dev libopengl-dev libgl1-mesa-dri libegl-mesa0
  ccache clang libclang-rt-dev clang-format
  parallel slurm-wlm munge python3 python3-dev python3-numpy pybind11-dev python3-pytest python3-matplotlib
  python3-pip python3-venv python3-setuptools python3-wheel
  chromium python3-pil
)

if [[ "${COVSIM_SKIP_SETUP:-0}" == 1 ]]; then
  exit 0
fi

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "setup.sh: dpkg-query not found: this is not a Debian-like system." >&2
  echo "setup.sh: install the equivalents of: ${packages[*]}" >&2
  echo "setup.sh: then re-run with COVSIM_SKIP_SETUP=1." >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  status="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup.sh: installing missing packages: ${missing[*]}"
if [[ "$(id -u)" -eq 0 ]]; then
  as_root=(env DEBIAN_FRONTEND=noninteractive)
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo env DEBIAN_FRONTEND=noninteractive)
else
  echo "setup.sh: missing packages: ${missing[*]}" >&2
  echo "setup.sh: installing them needs root: run as root, install sudo, or install them by hand." >&2
  exit 1
fi
"${as_root[@]}" apt-get -o DPkg::Lock::Timeout=120 update
"${as_root[@]}" apt-get -o DPkg::Lock::Timeout=120 install -y --no-install-recommends "${missing[@]}"
