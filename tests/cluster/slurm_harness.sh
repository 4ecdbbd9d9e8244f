#!/usr/bin/env bash
# ctest cluster.slurm_harness: the private one-node cluster (slurm_cluster.sh) alone, without
# covsim: it starts, `sbatch --wait --array=0-3` runs four tasks, and it stops leaving no
# daemon behind. When this fails, sweep_slurm.sh's failure is the cluster's, not covsim's.
#   slurm_harness.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# No covsim here: the shell stands in for the binary lib.sh wants.
cluster_test_init slurm_harness "$BASH" 60 munged mungekey slurmctld slurmd sbatch squeue sinfo \
  scancel scontrol
need_root
source "$cluster_dir/slurm_cluster.sh"
on_cleanup slurm_cluster_stop
slurm_cluster_start "$work/cluster" || fail "the private Slurm cluster did not start"
[[ "$SLURM_CONF" == "$work/cluster/etc/slurm.conf" ]] || fail "SLURM_CONF is '$SLURM_CONF'"

sbatch --wait --array=0-3 --time=1 --output="$work/task_%a.txt" \
  --wrap 'echo "task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID"' ||
  fail "sbatch --wait --array=0-3 failed (exit $?)"
for i in 0 1 2 3; do
  grep -qx "task $i of job [0-9]*" "$work/task_$i.txt" 2>/dev/null ||
    fail "task $i: no output in $work/task_$i.txt"
done

pids="$slurm_cluster_munged_pid $slurm_cluster_slurmctld_pid $slurm_cluster_slurmd_pid"
slurm_cluster_stop
for p in $pids; do
  ! kill -0 "$p" 2>/dev/null || fail "pid $p ($(ps -o comm= -p "$p")) still runs after the stop"
done
note "four array tasks ran; the cluster stopped"
