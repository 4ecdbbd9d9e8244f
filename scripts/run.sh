#!/usr/bin/env bash
# Builds covsim (release) and runs one scene:
#   scripts/run.sh [SCENE] [covsim run options...]
# SCENE defaults to $SCENE, then scenes/panagou2015.yaml. Installs missing Debian packages
# first (scripts/setup.sh). Example: scripts/run.sh scenes/panagou2015.yaml --duration 60
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh

scene="${SCENE:-scenes/panagou2015.yaml}"
if (($# > 0)) && [[ "$1" != -* ]]; then
  scene="$1"
  shift
fi

if [[ ! -f build/release/CMakeCache.txt ]]; then
  cmake --preset release
fi
cmake --build --preset release --target covsim

build/release/covsim run "$scene" "$@"
echo "run.sh: the run's outputs are in the folder named above (by default output/<scene name>/<seed>-<scene hash>/)."
