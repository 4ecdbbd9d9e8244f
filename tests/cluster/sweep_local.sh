#!/usr/bin/env bash
# ctest cluster.sweep_local: `covsim sweep --jobs 2` runs four_runs.yaml's four runs in local
# processes; `covsim report` then must give one row per run, matching its summary.json.
#   sweep_local.sh COVSIM
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cluster_test_init sweep_local "${1:-}" 100

out="$work/sweep"
"$covsim" sweep "$cluster_dir/four_runs.yaml" --jobs 2 --out "$out" ||
  fail "covsim sweep --jobs 2 failed (exit $?)"
report_and_check "$out" "$work/report" "${four_runs_check[@]}"
