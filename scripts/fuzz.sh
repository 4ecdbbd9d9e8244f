#!/usr/bin/env bash
# Builds the scene loader's fuzz target (preset `fuzz`: clang, libFuzzer, ASan, UBSan) and runs
# it for SECONDS (default 60), starting from the seed corpus tests/fuzz/corpus:
#   scripts/fuzz.sh [SECONDS] [libFuzzer options...]
# New inputs go to build/fuzz/corpus; a finding (crash, hang over 10 s, more than 2 GiB,
# sanitizer report) is saved as build/fuzz/findings/<kind>-<hash> and exits non-zero. To keep
# one: copy it to tests/fuzz/regressions/, which the unit test fuzz.scene.replay re-runs.
# Installs missing Debian packages first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds="${1:-60}"
(($# > 0)) && shift

bash scripts/setup.sh

if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
fi

cmake --preset fuzz
cmake --build --preset fuzz

mkdir -p build/fuzz/corpus build/fuzz/findings
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
build/fuzz/scene_fuzz -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -dict=tests/fuzz/scene.dict -artifact_prefix=build/fuzz/findings/ -print_final_stats=1 "$@" \
  build/fuzz/corpus tests/fuzz/corpus
