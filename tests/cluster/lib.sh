# Shared by the cluster tests (sourced): a fresh work folder per test, removed at the end
# whatever happens; a deadline under ctest's TIMEOUT, so that the EXIT trap (which stops a
# private Slurm cluster) still runs when something hangs; the report and its check.
#
#   source lib.sh
#   cluster_test_init NAME COVSIM DEADLINE_S [TOOL...]   # fails when a tool is missing
#   on_cleanup CMD                                        # run at exit, last added first
#   report_and_check SWEEP_OUT REPORT_DIR [check_results.py options]
#
# Set COVSIM_TEST_KEEP=1 to keep the work folder (its path is printed).
set -euo pipefail

cluster_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# Debian's python3 (scripts/setup.sh installs it) before whatever is first on PATH: a version
# manager's shim there can take most of a second to start.
python=python3
[[ -x /usr/bin/python3 ]] && python=/usr/bin/python3
test_name=""
covsim=""
work=""
cleanups=()
watchdog_pid=""

fail() {
  echo "$test_name: FAIL: $*" >&2
  exit 1
}

note() { echo "$test_name: [${SECONDS} s] $*" >&2; }

# A missing tool fails the test: CI installs them (scripts/setup.sh), so a skip would hide a
# broken setup.
need_tools() {
  local missing=() t
  for t in "$@"; do
    command -v "$t" >/dev/null 2>&1 || missing+=("$t")
  done
  if ((${#missing[@]})); then
    fail "missing commands: ${missing[*]} (scripts/setup.sh installs parallel, slurm-wlm, munge, python3)"
  fi
}

need_root() {
  [[ "$(id -u)" -eq 0 ]] || fail "must run as root (uid is $(id -u)): slurmd starts jobs as their user"
}

on_cleanup() { cleanups+=("$*"); }

cluster_test_exit() {
  local rc=$? i
  trap - EXIT INT TERM
  set +e
  if [[ -n "$watchdog_pid" ]]; then
    kill "$watchdog_pid" 2>/dev/null
    wait "$watchdog_pid" 2>/dev/null
  fi
  for ((i = ${#cleanups[@]} - 1; i >= 0; i--)); do
    eval "${cleanups[i]}"
  done
  if [[ -n "$work" && -d "$work" ]]; then
    if [[ "${COVSIM_TEST_KEEP:-0}" == 1 ]]; then
      note "kept $work"
    else
      rm -rf "$work"
    fi
  fi
  if ((rc == 0)); then
    note PASS
  else
    note "FAIL (exit $rc)"
  fi
  exit "$rc"
}

cluster_test_init() {
  test_name="$1"
  covsim="$2"
  local deadline="$3"
  shift 3
  SECONDS=0
  [[ -n "$covsim" && -x "$covsim" ]] || fail "covsim binary '$covsim' is not an executable file"
  need_tools python3 "$@"
  trap cluster_test_exit EXIT
  trap 'note "interrupted (SIGINT)"; exit 130' INT
  trap 'note "stopped (SIGTERM)"; exit 143' TERM
  work="$(mktemp -d "${TMPDIR:-/tmp}/covsim-$test_name.XXXXXX")"
  # The deadline: TERM to this shell's children (the command it waits on) but a private
  # cluster's daemons (its stop needs them), then to the shell, whose TERM trap exits through
  # the cleanup. Quiet and short-sleeping, so that it holds ctest's output pipe for at most
  # 0.1 s once killed.
  local main=$$
  (
    for ((i = 0; i < deadline * 10; i++)); do
      sleep 0.1
      kill -0 "$main" 2>/dev/null || exit 0
    done
    echo "$test_name: over the ${deadline} s deadline: stopping" >&2
    self=$BASHPID
    while read -r p comm; do
      case "$comm" in munged | slurmctld | slurmd) continue ;; esac
      [[ "$p" == "$self" ]] || kill -TERM "$p" 2>/dev/null
    done < <(ps -o pid=,comm= --ppid "$main")
    kill -TERM "$main" 2>/dev/null
  ) </dev/null >/dev/null &
  watchdog_pid=$!
  note "work folder $work"
}

# Runs `covsim report` over the sweep's output folder and checks results.csv against the
# runs' own summary.json files.
report_and_check() {
  local sweep_out="$1" report_dir="$2"
  shift 2
  "$covsim" report "$sweep_out" --out "$report_dir" || fail "covsim report $sweep_out failed (exit $?)"
  [[ -f "$report_dir/results.csv" ]] || fail "covsim report wrote no $report_dir/results.csv"
  "$python" "$cluster_dir/check_results.py" "$sweep_out" "$report_dir/results.csv" "$@" ||
    fail "results.csv does not match the runs (above)"
}

# What four_runs.yaml must give: 2 modes x 2 seeds, 5 simulated seconds each.
four_runs_check=(--axis mode=paper,safe --axis seed=1,2 --fixed time.duration=5
  --fixed render.enabled=false --sim-time 5)
