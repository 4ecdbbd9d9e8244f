#!/usr/bin/env bash
# ctest cluster.sweep_slurm: on a private one-node Slurm cluster (slurm_cluster.sh) that this
# test starts and stops,
#   1. `covsim sweep --emit slurm` writes four_runs.yaml as a job array; sbatch runs it; each
#      task must end COMPLETED with exit 0 under the sweep file's limits, and `covsim report`
#      must match the runs' summary.json files (as in sweep_local.sh);
#   2. long_run.yaml's one run gets SIGTERM while it runs, as a time limit would send it
#      (scancel --signal=TERM --full: the batch step is the run, exec'd); its folder must be
#      marked interrupted, the task's exit code 143, and the report must list it so.
#   sweep_slurm.sh COVSIM
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cluster_test_init sweep_slurm "${1:-}" 110 munged mungekey slurmctld slurmd sbatch squeue sinfo \
  scancel scontrol
need_root
source "$cluster_dir/slurm_cluster.sh"
on_cleanup slurm_cluster_stop
slurm_cluster_start "$work/cluster" || fail "the private Slurm cluster did not start"

# The field KEY of `scontrol show job -o` for the job or array task ID.
job_field() {
  local word
  for word in $(scontrol show job -o "$1" 2>/dev/null); do
    if [[ "$word" == "$2="* ]]; then
      echo "${word#*=}"
      return 0
    fi
  done
}

# Waits until no task of job $1 is pending, running or completing, at most $2 seconds.
wait_job() {
  local i left
  for ((i = 0; i < $2 * 5; i++)); do
    if left="$(squeue -h -j "$1" -t pending,running,completing -o %i 2>/dev/null)" && [[ -z "$left" ]]; then
      return 0
    fi
    sleep 0.2
  done
  squeue -j "$1" >&2 || true
  slurm_cluster_dump_logs
  fail "job $1 still queued or running after $2 s"
}

cd "$work"

# 1. Four runs, one array task each. Submitted from another folder: the script must not
# depend on where sbatch runs it.
"$covsim" sweep "$cluster_dir/four_runs.yaml" --emit slurm four.sbatch --out sweep ||
  fail "covsim sweep --emit slurm failed (exit $?)"
[[ -f four.sbatch ]] || fail "covsim sweep --emit slurm wrote no four.sbatch"
mkdir elsewhere
job="$(cd elsewhere && sbatch --parsable "$work/four.sbatch")" || fail "sbatch four.sbatch failed"
job="${job%%;*}"
note "four_runs: job array $job"
wait_job "$job" 60
for task in 0 1 2 3; do
  id="${job}_$task"
  state="$(job_field "$id" JobState)"
  code="$(job_field "$id" ExitCode)"
  if [[ "$state" != COMPLETED || "$code" != 0:0 ]]; then
    scontrol show job "$id" >&2 || true
    cat sweep/slurm/* sweep/logs/* >&2 2>/dev/null || true
    fail "array task $id: $state, exit code $code (expected COMPLETED, 0:0)"
  fi
  # The limits Slurm applied are the sweep file's (00:05:00, 1 CPU, 1G).
  limits="$(job_field "$id" TimeLimit) $(job_field "$id" CPUs/Task) $(job_field "$id" MinMemoryNode)"
  [[ "$limits" == "00:05:00 1 1G" ]] ||
    fail "array task $id ran with time, CPUs, memory '$limits', expected '00:05:00 1 1G'"
  # Slurm's own output goes into the sweep folder's slurm/.
  log="$(job_field "$id" StdOut)"
  [[ "$log" == "$work/sweep/slurm/"* && -f "$log" ]] ||
    fail "array task $id: Slurm's output '$log' is not a file in $work/sweep/slurm/"
done
[[ -z "$(ls -A elsewhere)" ]] || fail "the tasks wrote into the folder sbatch ran in: $(ls -A elsewhere)"
report_and_check "$work/sweep" "$work/report" "${four_runs_check[@]}"

# 2. A run stopped by SIGTERM.
"$covsim" sweep "$cluster_dir/long_run.yaml" --emit slurm long.sbatch --out long ||
  fail "covsim sweep --emit slurm long_run.yaml failed (exit $?)"
job="$(sbatch --parsable long.sbatch)" || fail "sbatch long.sbatch failed"
job="${job%%;*}"
id="${job}_0"
note "long_run: job $id"
# Signalled only once the run writes its staging folder: by then covsim catches SIGTERM.
started=0
for ((i = 0; i < 150; i++)); do
  if [[ "$(job_field "$id" JobState)" == RUNNING ]] &&
    [[ -n "$(find long -mindepth 1 -maxdepth 1 -name '.*partial*' 2>/dev/null)" ]]; then
    started=1
    break
  fi
  sleep 0.2
done
((started)) || fail "job $id did not start its run within 30 s (state $(job_field "$id" JobState))"
sleep 1
scancel --signal=TERM --full "$id" || fail "scancel --signal=TERM --full $id failed"
wait_job "$job" 40
state="$(job_field "$id" JobState)"
code="$(job_field "$id" ExitCode)"
run="long/seed-7"
if [[ "$code" != 143:0 ]]; then
  scontrol show job "$id" >&2 || true
  cat long/logs/* long/slurm/* >&2 2>/dev/null || true
  fail "job $id: exit code $code (state $state), expected 143:0: the run's exit status on SIGTERM"
fi
[[ -f "$run/.covsim-run" ]] || fail "no run folder $work/$run after SIGTERM: $(ls -A long)"
grep -qx 'status: interrupted' "$run/.covsim-run" ||
  fail "$run/.covsim-run does not say 'status: interrupted': $(cat "$run/.covsim-run")"
"$python" - "$run/summary.json" <<'EOF' || fail "$run/summary.json is not that of an interrupted run"
import json, sys
s = json.load(open(sys.argv[1]))
problems = []
if s.get("status") != "interrupted":
    problems.append(f"status {s.get('status')!r}")
if s.get("interrupted_by") != "SIGTERM":
    problems.append(f"interrupted_by {s.get('interrupted_by')!r}, expected 'SIGTERM'")
if not (0 < s.get("sim_time", 0) < 20000):
    problems.append(f"sim_time {s.get('sim_time')!r} (expected between 0 and 20000)")
for p in problems:
    print(f"summary.json: {p}", file=sys.stderr)
sys.exit(1 if problems else 0)
EOF
note "long_run: task $id ended $state, exit code $code, its run marked interrupted"
report_and_check "$work/long" "$work/long_report" --axis seed=7 --fixed time.duration=20000 \
  --fixed render.enabled=false --status interrupted
