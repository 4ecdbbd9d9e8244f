#!/usr/bin/env bash
# The safety campaign: 1,000 safe-mode runs with the default profile (jackal), through
# `covsim sweep`: the paper scene (seeds 1-400), `crowded` (seeds 1-400) and
# `obstacle_course` (seeds 1-200), each to 180 s (crowded: its 120 s); then docs/comparison.md's
# table, one row a scene, summed over its runs.
#   scripts/safety_campaign.sh [JOBS]
#   scripts/safety_campaign.sh --table     # the table of the runs done so far, nothing run
# Runs go to output/sweeps/safety_<scene>/ (a re-run skips the complete ones).
# COVSIM_BIN picks the binary (default build/release/covsim).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v jq >/dev/null || { echo "safety_campaign.sh: needs jq (apt-get install jq)" >&2; exit 1; }
scenes=(panagou2015 crowded obstacle_course)
status=0
if [[ "${1:-}" != "--table" ]]; then
jobs="${1:-$(nproc)}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "safety_campaign.sh: JOBS: '$jobs' is not a positive whole number" >&2; exit 2; }
bin="${COVSIM_BIN:-build/release/covsim}"
[[ -x "$bin" ]] || { echo "safety_campaign.sh: $bin: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 1; }
# A copy, so that a rebuild during the campaign does not change the binary under it; the copy
# finds the assets through COVSIM_ASSET_PATH, as it is no longer in the build tree.
export COVSIM_ASSET_PATH="$PWD/assets"
bin_dir=$(mktemp -d)
trap 'rm -rf "$bin_dir"' EXIT
cp "$bin" "$bin_dir/covsim"
for scene in "${scenes[@]}"; do
  "$bin_dir/covsim" sweep "scenes/sweeps/safety_$scene.yaml" --jobs "$jobs" || status=1
done
fi

echo "| scene (safe mode, jackal, Bullet) | runs | complete | infeasible steps | runs with infeasible steps | capped steps | runs with capped steps | contacts | below r + margin | min pair distance [m] | min obstacle clearance [m] | simulated time [s] |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for scene in "${scenes[@]}"; do
  compgen -G "output/sweeps/safety_$scene/seed-*/summary.json" >/dev/null || continue
  jq -rs --arg scene "$scene" '
    def fmt: if . == null then "none" else (. * 1e6 | round / 1e6 | tostring) end;
    (.[0].safety.r + 0.05) as $keep |
    "| `\($scene)` | \(length) | \(map(select(.status == "complete")) | length) | \(map(.safety.infeasible_steps) | add) | \(map(select(.safety.infeasible_steps > 0)) | length) | \(map(.safety.capped_steps) | add) | \(map(select(.safety.capped_steps > 0)) | length) | \(map(.safety.contacts) | add) | \(map(select(.safety.min_pair_distance < $keep or ((.safety.min_obstacle_clearance // 1e9) < $keep))) | length) | \(map(.safety.min_pair_distance) | min | fmt) | \(map(.safety.min_obstacle_clearance // empty) | min | fmt) | \(map(.sim_time) | add | round) |"' \
    output/sweeps/safety_"$scene"/seed-*/summary.json
done
exit "$status"
