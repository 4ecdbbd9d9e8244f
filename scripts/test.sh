#!/usr/bin/env bash
# Configures and builds the `ci` preset (warnings as errors, build/ci) and runs every test.
# Installs missing Debian packages first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh

cmake --preset ci
cmake --build --preset ci
ctest --preset ci -j2 --output-on-failure
