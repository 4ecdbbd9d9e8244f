#!/bin/bash
# Hashes the logs (timeseries.csv, global.csv, events.csv, modes.csv) of every shipped scene,
# run for a while without rendering, so that a change meant to keep the behaviour can be
# checked to keep it byte for byte:
#   scripts/log_identity.sh build/ci/covsim before.txt      # on the old build
#   scripts/log_identity.sh build/ci/covsim after.txt       # on the new one
#   diff before.txt after.txt
# DURATION (default 40 s) bounds each run; the swarms run a tenth of it.
set -euo pipefail
binary=$(realpath "${1:?usage: log_identity.sh COVSIM_BINARY OUT.txt}")
out=${2:?usage: log_identity.sh COVSIM_BINARY OUT.txt}
duration=${DURATION:-40}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: > "$work/hashes.txt"
for scene in "$root"/scenes/*.yaml "$root"/tests/scenes/*.yaml; do
  name=$(basename "$(dirname "$scene")")/$(basename "$scene" .yaml)
  d=$duration
  case "$name" in *swarm*) d=$(awk -v x="$duration" 'BEGIN { print x / 10 }') ;; esac
  folder="$work/${name//\//_}"
  COVSIM_ASSET_PATH="$root/assets" "$binary" run "$scene" --duration "$d" --seed 7 \
    --set render.enabled=false --set outputs.plots=false --out "$folder" --quiet > /dev/null
  for log in timeseries.csv global.csv events.csv modes.csv; do
    if [ -f "$folder/$log" ]; then
      echo "$name $log $(sha256sum < "$folder/$log" | cut -c1-16)" >> "$work/hashes.txt"
    fi
  done
done
mv "$work/hashes.txt" "$out"
