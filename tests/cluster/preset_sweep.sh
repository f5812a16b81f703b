#!/usr/bin/env bash
# A preset of jump_metastability_2d (paper by default) through the Slurm runner
# (cases/common/sweep.sh) on a single-node cluster of its own (single_node_slurm.sh), against the
# committed results of the in-process runner (cases/jump_metastability_2d/results/<preset>/
# results.tsv): the same values, all but the runs' wall time (cost_run_seconds). With --in-process-store DIR (a run store that
# holds the in-process runner's paper runs, e.g. build/runs), also the same run keys: every run
# of the Slurm sweep is in DIR under the same file with the same key (the build token aside).
# paper: hours (~2 core-hours, README, "Running on a cluster"); ci: minutes. Root; the daemons
# are stopped at the end, whatever happens. A task that fails is resubmitted (twice at most):
# only what is missing runs again.
#   tests/cluster/preset_sweep.sh [--preset P] [--build DIR] [--in-process-store DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=build in_process="" preset=paper
while [ $# -gt 0 ]; do
  case $1 in
    --preset) preset=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --in-process-store) in_process=$(realpath "$2"); shift 2 ;;
    *) echo "usage: $0 [--preset P] [--build DIR] [--in-process-store DIR]" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" = 0 ] || { echo "a single-node Slurm needs root" >&2; exit 2; }
cd "$root"
cmake --build "$build" --target jump_metastability_2d
source tests/cluster/single_node_slurm.sh
trap stop_cluster EXIT
start_cluster
work=$build/preset_sweep/$preset
committed=cases/jump_metastability_2d/results/$preset/results.tsv
[ -f "$committed" ] || { echo "no committed results: $committed" >&2; exit 2; }
rm -rf "$work"
args=(--preset "$preset" --out "$work/out" --run-store "$work/runs" --bed-store "$build/beds")
for attempt in 1 2 3; do
  [ ! -f "$work/out/results.tsv" ] || break
  bash cases/common/sweep.sh --runner slurm --program "$build/bin/jump_metastability_2d" -- "${args[@]}" >/dev/null
  while [ -n "$(squeue -h)" ]; do sleep 30; done
  echo "submission $attempt ended: $(ls "$work/runs"/*.tsv 2>/dev/null | wc -l) runs kept" >&2
done
[ -f "$work/out/results.tsv" ] || { cat "$work"/out/slurm/logs/gather*.log >&2; echo "FAIL: no results.tsv" >&2; exit 1; }
values() { grep -v -e '^#' -e '^cost_run_seconds' "$1"; }
status=0
if diff <(values "$committed") <(values "$work/out/results.tsv"); then
  echo "results.tsv: the committed in-process values, $(values "$work/out/results.tsv" | wc -l) of them"
else
  echo "FAIL: results.tsv differs from the committed one (above: < committed, > Slurm)"; status=1
fi
# The committed runs.tsv, where there is one: the same runs (label, kind, particle-steps, stopped)
# and, when it records them (its 6th column), the same files in the store (the hash of each run's
# key, the build token aside).
committed_runs=$(dirname "$committed")/runs.tsv
if [ -f "$committed_runs" ]; then
  columns=1,2,3,5
  [ "$(awk -F'\t' '!/^#/ { print NF; exit }' "$committed_runs")" -lt 6 ] || columns=1,2,3,5,6
  if diff <(grep -v '^#' "$committed_runs" | cut -f$columns | sort) <(grep -v '^#' "$work/out/runs.tsv" | cut -f$columns | sort); then
    what="label, kind, particle-steps, stopped"
    [ $columns = 1,2,3,5 ] || what="$what, file in the store"
    echo "runs: the $(grep -vc '^#' "$committed_runs") of the committed runs.tsv ($what)"
  else
    echo "FAIL: the runs differ from the committed runs.tsv (above: < committed, > Slurm)"; status=1
  fi
fi
if [ -n "$in_process" ]; then
  for f in "$work/runs"/*.tsv; do
    other=$in_process/$(basename "$f")
    if [ ! -f "$other" ] || [ "$(grep '^key' "$f" | grep -v '^key	build=')" != "$(grep '^key' "$other" | grep -v '^key	build=')" ]; then
      echo "FAIL: run $(basename "$f") is not in $in_process under the same key"; status=1
    fi
  done
  [ $status = 1 ] || echo "run keys: all $(ls "$work/runs"/*.tsv | wc -l) in $in_process"
fi
exit $status
