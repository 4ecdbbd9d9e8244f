#!/usr/bin/env bash
# ctest cluster.sweep_parallel: `covsim sweep --emit parallel` writes a job list, GNU parallel
# runs it two at a time from another folder (the list must not depend on where it was
# written: --sshlogin runs it in a remote home), then `covsim report` as in sweep_local.sh.
#   sweep_parallel.sh COVSIM
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cluster_test_init sweep_parallel "${1:-}" 100 parallel

# A relative --out, from the work folder: the job list must carry it resolved.
cd "$work"
"$covsim" sweep "$cluster_dir/four_runs.yaml" --emit parallel jobs.txt --out sweep ||
  fail "covsim sweep --emit parallel failed (exit $?)"
[[ -f jobs.txt ]] || fail "covsim sweep --emit parallel wrote no jobs.txt"
jobs="$(grep -cv '^[[:space:]]*\(#.*\)\?$' jobs.txt || true)"
((jobs == 4)) || fail "jobs.txt has $jobs commands, expected 4:$(printf '\n%s' "$(cat jobs.txt)")"
[[ -z "$(find . -name .covsim-run)" ]] || fail "--emit parallel ran something: $(find . -name .covsim-run)"

mkdir elsewhere
rc=0
(cd elsewhere && parallel --will-cite --jobs 2 --joblog "$work/joblog.tsv" <"$work/jobs.txt") || rc=$?
if ((rc != 0)); then
  cat "$work/joblog.tsv" >&2 || true
  fail "parallel: $rc of 4 jobs failed"
fi
[[ -z "$(ls -A elsewhere)" ]] || fail "the jobs wrote into the folder they ran in: $(ls -A elsewhere)"
# Seq, Host, Starttime, JobRuntime, Send, Receive, Exitval, Signal, Command
lines="$(grep -c '[^[:space:]]' jobs.txt || true)"
ran="$(awk -F'\t' 'NR > 1' "$work/joblog.tsv" | wc -l)"
ok="$(awk -F'\t' 'NR > 1 && $7 == 0 && $8 == 0' "$work/joblog.tsv" | wc -l)"
((ran == lines && ok == ran)) ||
  fail "parallel's job log: $ok of $ran jobs exited 0 ($lines lines in jobs.txt): $(cat "$work/joblog.tsv")"
report_and_check "$work/sweep" "$work/report" "${four_runs_check[@]}"
