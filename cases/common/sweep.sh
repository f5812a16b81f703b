#!/usr/bin/env bash
# A case's plan run by local processes or by a Slurm job array, instead of the case program's own
# workers. The plan is the case program's: `--list-runs` prints it, `--only-runs` runs some of its
# runs into the run store, `--gather` analyses what the store holds (cases/common/case_runner.hpp).
# So every runner computes the same runs under the same keys, and a run kept is never run again.
#
#   sweep.sh --runner processes|slurm --program build/bin/<case> [options] -- <the case's options>
#
# processes: the missing runs of the first incomplete stage, --jobs at a time, one process each;
#   then the next stage (placed by the results of the one before), then the gather.
# slurm: the missing runs of the first incomplete stage as one job array (--runs-per-task runs per
#   task), and a gather job after it (--dependency=afterany, so that it runs whatever became of the
#   tasks). The gather job checks every task's runs itself: a task that did not leave its runs in
#   the store is reported by name with its log, and the gather stops (exit 3); run the same command
#   again to run only what is missing (a killed run continues from its checkpoint). When every task
#   did its work, the gather job submits the next stage's array (and its gather), or, after the
#   last stage, analyses, checks and plots (the case program with --gather).
#   The job scripts, their task lists and logs go to <out>/slurm/ (<out>: the case's --out).
set -euo pipefail

usage() {
  cat <<'EOF'
usage: sweep.sh --runner processes|slurm --program PATH [options] -- [the case's options]
  --runner R           processes (local) or slurm (a job array and a gather job)
  --program PATH       the case's program (build/bin/<case>)
  --jobs N             processes: runs at a time (default: the CPUs, nproc)
  --partition P        slurm: the partition (sbatch --partition)
  --account A          slurm: the account charged (sbatch --account)
  --time T             slurm: the time limit of each task and of the gather job (sbatch --time,
                       e.g. 2:00:00); a run stopped by it keeps a checkpoint (SIGTERM) and the
                       next submission continues it
  --runs-per-task N    slurm: runs of the plan in each array task, one after the other (default 1)
  --cpus-per-task N    slurm: CPUs of each task, its runs side by side (default 1)
  --sbatch-option X    slurm: one more sbatch option for every job (repeatable), e.g. --qos=long
  --dry-run            slurm: write the job scripts, print the sbatch lines, submit nothing
Exit codes: 0 done (processes) or submitted (slurm); 2 bad input; 3 runs missing after their
tasks ended (the message names them and their logs); otherwise the case program's.
EOF
}

fail() { echo "sweep.sh: error: $*" >&2; exit 2; }

runner="" program="" jobs=$(nproc) partition="" account="" time_limit="" runs_per_task=1 cpus_per_task=1 dry_run=0
sbatch_extra=() gather_after=()
while [ $# -gt 0 ]; do
  case $1 in
    --runner) runner=${2-}; shift 2 ;;
    --program) program=${2-}; shift 2 ;;
    --jobs) jobs=${2-}; shift 2 ;;
    --partition) partition=${2-}; shift 2 ;;
    --account) account=${2-}; shift 2 ;;
    --time) time_limit=${2-}; shift 2 ;;
    --runs-per-task) runs_per_task=${2-}; shift 2 ;;
    --cpus-per-task) cpus_per_task=${2-}; shift 2 ;;
    --sbatch-option) sbatch_extra+=("${2-}"); shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --gather-after) gather_after=("${2-}" "${3-}" "${4-}"); shift 4 ;;  # the gather job's own: stage, submission, array job
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) usage >&2; fail "unknown option '$1' (the case's options go after --)" ;;
  esac
done
case_args=("$@")
case $runner in processes|slurm) ;; *) fail "--runner '$runner': expected processes or slurm" ;; esac
[ -x "$program" ] || fail "--program '$program': not an executable (build it: make <case>, or cmake --build build --target <case>)"
for n in jobs runs_per_task cpus_per_task; do
  [[ ${!n} =~ ^[1-9][0-9]*$ ]] || fail "--${n//_/-} '${!n}': expected a whole number >= 1"
done
program=$(realpath "$program")
self=$(realpath "${BASH_SOURCE[0]}")
here=$(pwd)  # the jobs start here too: the case's relative paths (--out, --run-store) mean the same

# The case's output folder, as the program chooses it (--out, else build/cases/<case>/<preset>).
case_name=$(basename "$program") preset=ci out=""
for ((i = 0; i < ${#case_args[@]}; ++i)); do
  case ${case_args[i]} in
    --out) out=${case_args[i + 1]-} ;;
    --out=*) out=${case_args[i]#--out=} ;;
    --preset) preset=${case_args[i + 1]-} ;;
    --preset=*) preset=${case_args[i]#--preset=} ;;
    --workers*|--only-runs*|--list-runs|--gather|--check-only) fail "'${case_args[i]}' is the runner's to set, not a case option here" ;;
    --fresh) fail "--fresh: every task would run its runs again and the gather would never find them kept; remove the runs from the run store instead" ;;
  esac
done
[ -n "$out" ] || out=build/cases/$case_name/$preset

# The plan's runs of the first incomplete stage that are not kept: "stage label status" lines.
# Also sets `listing` (the whole listing) for the gather's checks.
missing_runs() {
  listing=$("$program" "${case_args[@]}" --list-runs) || { echo "sweep.sh: $case_name --list-runs failed" >&2; exit 2; }
  awk -F'\t' '!/^#/ && $3 != "kept" { print $1 "\t" $2 "\t" $3 }' <<<"$listing"
}
status_of() { awk -F'\t' -v l="$1" '!/^#/ && $2 == l { print $3 }' <<<"$listing"; }

# ---- local processes --------------------------------------------------------------------------
if [ "$runner" = processes ]; then
  logs=$out/processes/logs
  mkdir -p "$logs"
  while :; do
    todo=$(missing_runs)
    [ -n "$todo" ] || break
    stage=$(head -1 <<<"$todo" | cut -f1)
    echo "sweep.sh: stage $stage: $(wc -l <<<"$todo") runs, $jobs at a time; logs in $logs" >&2
    # One process per run, $jobs at a time; a failure is found below by what the store holds.
    running=0
    for label in $(cut -f2 <<<"$todo"); do
      if [ $running -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
      "$program" "${case_args[@]}" --workers 1 --only-runs "$label" >"$logs/stage${stage}_$label.log" 2>&1 &
      running=$((running + 1))
    done
    wait || true
    missing_runs >/dev/null
    failed=0
    while IFS=$'\t' read -r _ label _; do
      status=$(status_of "$label")
      if [ "$status" != kept ]; then
        failed=1
        echo "FAILED: run $label of stage $stage is $status; its log: $logs/stage${stage}_$label.log" >&2
        tail -n 5 "$logs/stage${stage}_$label.log" 2>/dev/null | sed 's/^/    /' >&2 || true
      fi
    done <<<"$todo"
    [ $failed = 0 ] || { echo "run the same command again to run only what is missing" >&2; exit 3; }
  done
  exec "$program" "${case_args[@]}" --gather
fi

# ---- Slurm ------------------------------------------------------------------------------------
dir=$out/slurm
mkdir -p "$dir/logs"
dir=$(realpath "$dir")
quoted() { local a q=""; for a in "$@"; do q+=" $(printf '%q' "$a")"; done; printf '%s' "${q# }"; }
job_options=()
[ -z "$partition" ] || job_options+=("--partition=$partition")
[ -z "$account" ] || job_options+=("--account=$account")
[ -z "$time_limit" ] || job_options+=("--time=$time_limit")
job_options+=("${sbatch_extra[@]}")
runner_options=(--runner slurm --program "$program" --runs-per-task "$runs_per_task" --cpus-per-task "$cpus_per_task")
[ -z "$partition" ] || runner_options+=(--partition "$partition")
[ -z "$account" ] || runner_options+=(--account "$account")
[ -z "$time_limit" ] || runner_options+=(--time "$time_limit")
for x in "${sbatch_extra[@]}"; do runner_options+=(--sbatch-option "$x"); done
directives() { local o; for o in "$@"; do echo "#SBATCH $o"; done; }

# Submits (or, with --dry-run, prints) the array of the missing runs `todo` of stage $1 and the
# gather job after it.
submit_stage() {
  local stage=$1 todo=$2 k=1
  while [ -e "$dir/stage$stage.$k.tasks" ]; do k=$((k + 1)); done  # a resubmission never overwrites
  local name=stage$stage.$k tasks=$dir/stage$stage.$k.tasks
  cut -f2 <<<"$todo" | paste -sd' ' | xargs -n "$runs_per_task" | tr ' ' ',' >"$tasks"
  local count
  count=$(wc -l <"$tasks")
  local array_options=("--job-name=$case_name.$preset.$name" "--array=0-$((count - 1))" "--cpus-per-task=$cpus_per_task"
                       "--output=$dir/logs/$name.%a.log" "${job_options[@]}")
  {
    echo "#!/bin/bash"
    echo "# $case_name, preset $preset, stage $stage: task i runs the runs on line i+1 of $tasks"
    echo "# (resubmit what is missing with the command that wrote this, not this script: it knows what is kept)"
    directives "${array_options[@]}"
    echo "cd $(printf '%q' "$here")"
    echo "runs=\$(sed -n \"\$((SLURM_ARRAY_TASK_ID + 1))p\" $(printf '%q' "$tasks"))"
    echo "exec $(quoted "$program" "${case_args[@]}") --workers $cpus_per_task --only-runs \"\$runs\""
  } >"$dir/$name.sh"
  local gather_options=("--job-name=$case_name.$preset.gather$stage.$k" "--output=$dir/logs/gather$stage.$k.log" "${job_options[@]}")
  {
    echo "#!/bin/bash"
    echo "# $case_name, preset $preset: after the array of stage $stage ($name.sh, its job id the argument),"
    echo "# check each task's runs, then submit the next stage or analyse, check and plot"
    directives "${gather_options[@]}"
    echo "cd $(printf '%q' "$here")"
    echo "exec bash $(quoted "$self" "${runner_options[@]}") --gather-after $stage $k \"\$1\" -- $(quoted "${case_args[@]}")"
  } >"$dir/gather$stage.$k.sh"
  chmod +x "$dir/$name.sh" "$dir/gather$stage.$k.sh"
  echo "stage $stage: $(wc -l <<<"$todo") runs in $count tasks ($tasks); scripts in $dir" >&2
  local array_line=(sbatch --parsable "${array_options[@]}" "$dir/$name.sh")
  if [ $dry_run = 1 ]; then
    echo "$(quoted "${array_line[@]}")"
    echo "$(quoted sbatch --parsable --dependency=afterany:ARRAY_JOB_ID "${gather_options[@]}" "$dir/gather$stage.$k.sh") ARRAY_JOB_ID"
    return
  fi
  local array_job gather_job
  array_job=$("${array_line[@]}")
  array_job=${array_job%%;*}
  gather_job=$(sbatch --parsable "--dependency=afterany:$array_job" "${gather_options[@]}" "$dir/gather$stage.$k.sh" "$array_job")
  gather_job=${gather_job%%;*}
  echo "submitted: array job $array_job ($name.sh), gather job $gather_job (gather$stage.$k.sh)" >&2
  echo "$array_job $gather_job"
}

# What comes next: the array of the first incomplete stage, or, when every run is kept, the gather
# (in the gather job itself: now; at submission: a gather job).
advance() {
  local todo
  todo=$(missing_runs)
  if [ -n "$todo" ]; then
    local stage
    stage=$(head -1 <<<"$todo" | cut -f1)
    submit_stage "$stage" "$todo"
    if [ "$stage" = 0 ] && [ $dry_run = 1 ]; then
      echo "# the gather job submits each later stage's array (placed by the results of the one before) the same way" >&2
    fi
  elif [ ${#gather_after[@]} -gt 0 ]; then
    exec "$program" "${case_args[@]}" --gather
  else
    local gather_options=("--job-name=$case_name.$preset.gather" "--output=$dir/logs/gather.log" "${job_options[@]}")
    local line=(sbatch --parsable "${gather_options[@]}" --wrap "$(quoted "$program" "${case_args[@]}") --gather")
    echo "every run is kept; the gather alone:" >&2
    if [ $dry_run = 1 ]; then echo "$(quoted "${line[@]}")"; else "${line[@]}"; fi
  fi
}

if [ ${#gather_after[@]} -eq 0 ]; then
  advance
  exit 0
fi

# The gather job of stage $stage, submission $k: every task's runs must be kept.
stage=${gather_after[0]} k=${gather_after[1]} array_job=${gather_after[2]}
tasks=$dir/stage$stage.$k.tasks
[ -f "$tasks" ] || fail "--gather-after: no task list $tasks"
missing_runs >/dev/null
failed=0 task=0
while read -r runs; do
  lost=""
  for label in ${runs//,/ }; do
    status=$(status_of "$label")
    [ "$status" = kept ] || lost+=" $label (${status:-not in the plan})"
  done
  if [ -n "$lost" ]; then
    failed=$((failed + 1))
    log=$dir/logs/stage$stage.$k.$task.log
    echo "FAILED: task $task (job ${array_job}_$task) of stage $stage did not keep its runs:$lost; its log: $log" >&2
    # What Slurm says of it (kept for MinJobAge after its end, 300 s by default).
    state=$(scontrol -o show job "${array_job}_$task" 2>/dev/null | grep -oE '(JobState|ExitCode|Reason)=[^ ]+' | paste -sd' ') || true
    [ -z "$state" ] || echo "    slurm: $state" >&2
    tail -n 5 "$log" 2>/dev/null | sed 's/^/    /' >&2 || echo "    (no log)" >&2
  fi
  task=$((task + 1))
done <"$tasks"
if [ $failed -gt 0 ]; then
  echo "$failed of $task tasks failed; to run only what is missing (a killed run continues from its checkpoint):" >&2
  echo "  cd $(printf '%q' "$here") && bash $(quoted "$self" "${runner_options[@]}") -- $(quoted "${case_args[@]}")" >&2
  exit 3
fi
echo "every task of stage $stage kept its runs" >&2
advance
