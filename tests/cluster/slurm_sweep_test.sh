#!/usr/bin/env bash
# A sweep of a case through a real Slurm (label cluster): a single-node cluster of its own (munge,
# slurmctld, slurmd from the Debian packages, started by hand: no systemd; its own config, ports,
# munge socket and state under a scratch directory, so that it touches no cluster of the machine),
# a tiny two-stage plan of jump_metastability_2d submitted by cases/common/sweep.sh, one task's
# program killed (SIGKILL) once it has written a periodic checkpoint, the gather job's report of it, the
# resubmission that runs only what is missing (the killed run from its checkpoint) and whose gather
# job submits stage 1 and then analyses; then the same results.tsv and run keys as the in-process
# runner's. The daemons are stopped by their PIDs whatever happens.
#   slurm_sweep_test.sh <case program> <sweep.sh> <work directory>
set -euo pipefail
program=$1 sweep=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
if [ "$(id -u)" != 0 ]; then
  echo "SKIP: a single-node Slurm needs root (slurmd starts the jobs; CI runs as root)"
  exit 77
fi
source "$(dirname "$0")/single_node_slurm.sh"
rm -rf "$work"
mkdir -p "$work"
work=$(realpath "$work")
on_exit() {
  local rc=$?
  [ $rc = 0 ] || { echo "--- slurmctld log (tail)"; tail -n 20 "${cluster-}/slurmctld.log" 2>/dev/null; } >&2 || true
  stop_cluster
  exit $rc
}
trap on_exit EXIT
start=$(date +%s)
start_cluster || fail "the cluster did not start"
echo "cluster up in $(($(date +%s) - start)) s: $(sinfo -h -o '%P %a %D %T %N')"

# The tiny plan: stage 0 a sweep of three theta (one dies; the middle one, the longest, is the one
# killed), stage 1 a perturbed and an unperturbed run below the jump stage 0 brackets.
case_args=(--preset ci --no-figures --bed-store "$work/beds"
           --param "sweep=[0.02,0.1,0.2]" "series=[]" "grain_check=[]" "bed_height_check=[]" "perturbed_of_theta_c=[0.5]"
           "settling_of_theta_c=[]" transient_s=0.2 perturbed_duration_s=0.4 may_die_below=0.06
           --set scene.duration_s=1.2)
# The in-process runner's results (two workers), the reference.
"$program" "${case_args[@]}" --workers 2 --run-store "$work/runs_workers" --out "$work/workers" >"$work/workers.log" 2>&1 ||
  fail "the in-process run failed: $(tail "$work/workers.log")"
echo "in-process runner done at $(($(date +%s) - start)) s"

# Through Slurm: checkpoints every 0.6 s of wall time, so that the killed run has one.
slurm_args=("${case_args[@]}" --run-store "$work/runs_slurm" --out "$work/slurm" --checkpoint-minutes 0.01)
ids=$(bash "$sweep" --runner slurm --program "$program" --time 10:00 -- "${slurm_args[@]}")
array=${ids%% *}
echo "stage 0 submitted: array job $array"
log1=$work/slurm/slurm/logs/stage0.1.1.log
for _ in $(seq 300); do grep -q "checkpoint written" "$log1" 2>/dev/null && break; sleep 0.1; done
grep -q "checkpoint written" "$log1" || fail "task 1 wrote no checkpoint: $(cat "$log1" 2>&1)"
# SIGKILL to the task's program, as a node failure or the out-of-memory killer would: nothing is
# written at the kill, the run continues from its last periodic checkpoint. (scancel would send
# SIGTERM first, and the run would checkpoint where it stopped: kill_test covers that path.)
task_pid=$(pgrep -f -- "--run-store $work/runs_slurm .*--only-runs sweep_theta0.100_seed1\$") ||
  fail "task 1's program is not running"
[ "$(wc -w <<<"$task_pid")" = 1 ] || fail "more than one process of task 1: $task_pid"
kill -KILL "$task_pid"
echo "task ${array}_1 killed (SIGKILL to its program, PID $task_pid) at $(($(date +%s) - start)) s"
wait_for_jobs 120 || fail "stage 0 did not end"
gather=$work/slurm/slurm/logs/gather0.1.log
grep -q "FAILED: task 1 (job ${array}_1) of stage 0 did not keep its runs: sweep_theta0.100_seed1 (checkpoint)" "$gather" ||
  fail "the gather job did not report the killed task by name: $(cat "$gather")"
grep -q "its log: $log1" "$gather" || fail "the gather job did not name the killed task's log: $(cat "$gather")"
grep -q "FAILED: task [02]" "$gather" && fail "the gather job reported a task that completed: $(cat "$gather")"
[ ! -e "$work/slurm/results.tsv" ] || fail "results.tsv written with a run missing"
echo "the gather job reported the killed task"

# The same command again: only the killed run (from its checkpoint), then stage 1 and the gather.
bash "$sweep" --runner slurm --program "$program" --time 10:00 -- "${slurm_args[@]}" >/dev/null
[ "$(wc -l <"$work/slurm/slurm/stage0.2.tasks")" = 1 ] || fail "the resubmission ran more than the missing run: $(cat "$work/slurm/slurm/stage0.2.tasks")"
wait_for_jobs 180 || fail "the resubmission did not end"
grep -q "continued from its checkpoint" "$work/slurm/slurm/logs/stage0.2.0.log" ||
  fail "the killed run started over: $(cat "$work/slurm/slurm/logs/stage0.2.0.log")"
[ "$(wc -l <"$work/slurm/slurm/stage1.1.tasks")" = 2 ] || fail "stage 1 was not submitted by the gather job with its 2 runs"
[ -f "$work/slurm/results.tsv" ] || fail "no results.tsv: $(cat "$work"/slurm/slurm/logs/gather*.log)"
echo "the resubmission completed the sweep at $(($(date +%s) - start)) s"

# The same runs (keys: the store's file names and the key lines in them) and the same results; the
# run's wall time (cost_run_seconds) and the provenance comments differ by nature.
keys() { for f in "$1"/*.tsv; do echo "$(basename "$f")"; grep '^key' "$f"; done; }
[ "$(keys "$work/runs_workers")" = "$(keys "$work/runs_slurm")" ] || fail "the run keys differ"
[ "$(ls "$work/runs_workers"/*.tsv | wc -l)" = 5 ] || fail "expected the plan's 5 runs in the store"
results() { grep -v -e '^#' -e '^cost_run_seconds' "$1/results.tsv"; }
diff <(results "$work/workers") <(results "$work/slurm") || fail "results.tsv differs between the runners"
echo "PASS: the same 5 run keys and the same results.tsv ($(results "$work/slurm" | wc -l) values) as the in-process runner," \
     "$(($(date +%s) - start)) s in all"
