#!/usr/bin/env bash
# What CI runs (.ci/run): first that every C++ file is clang-formatted (scripts/format.sh), then
#   1. the `ci` preset (warnings as errors, build/ci) and every test;
#   2. the `asan` preset (ASan + UBSan, build/asan) and its unit and scenario tests, the smoke
#      runs of every shipped scene included (render and install tests only in the ci preset);
#   3. a fuzz run of the scene loader, COVSIM_FUZZ_SECONDS (default 60) s (scripts/fuzz.sh).
# With ccache installed, compilations are cached in ~/.cache/ccache (or $CCACHE_DIR) and hit
# from any clone (CCACHE_BASEDIR), so a rebuild costs little. Installs missing Debian packages
# first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
bash scripts/format.sh --check

if command -v ccache >/dev/null 2>&1; then
  # NOHASHDIR: -g builds (asan, fuzz) would otherwise hash the build folder's absolute path.
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
fi

cmake --preset ci
cmake --build --preset ci
ctest --preset ci -j2 --output-on-failure

cmake --preset asan
cmake --build --preset asan --target covsim covsim_unit_tests covsim_scenario_tests covsim_scene_replay \
  covsim_keep_loaded
ctest --preset asan -L 'unit|scenario' -j2 --output-on-failure

# A fixed seed keeps the CI run reproducible; by hand, leave it out to explore.
COVSIM_SKIP_SETUP=1 bash scripts/fuzz.sh "${COVSIM_FUZZ_SECONDS:-60}" -seed="${COVSIM_FUZZ_SEED:-1}"
