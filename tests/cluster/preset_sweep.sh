#!/usr/bin/env bash
# A preset of jump_metastability_2d (paper by default) through the Slurm runner
# (cases/common/sweep.sh) on a single-node cluster of its own (single_node_slurm.sh), against the
# in-process runner: (1) the in-process runner of the same build on the Slurm sweep's store finds
# every run there (the same keys) and writes the same results.tsv; (2) a sample of runs (the N
# cheapest, --check-runs, 4 by default) computed again in-process into a copy of the store without
# them gives each run's record line for line (its wall time aside); (3) the committed in-process
# results (cases/jump_metastability_2d/results/<preset>/results.tsv): the same values, all but the
# runs' wall time, when they are of the same physics (their provenance's fingerprint); of another
# build's they are another realization, and the comparison is printed, not failed. With
# --in-process-store DIR (a run store that holds the in-process runner's paper runs, e.g.
# build/runs), also: every run of the Slurm sweep is in DIR under the same file with the same key.
# paper: hours (~2 core-hours, docs/cluster.md); ci: minutes. Root; the daemons
# are stopped at the end, whatever happens. A task that fails is resubmitted (twice at most):
# only what is missing runs again.
#   tests/cluster/preset_sweep.sh [--preset P] [--build DIR] [--in-process-store DIR] [--check-runs N]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=build in_process="" preset=paper check_runs=4
while [ $# -gt 0 ]; do
  case $1 in
    --preset) preset=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --in-process-store) in_process=$(realpath "$2"); shift 2 ;;
    --check-runs) check_runs=$2; shift 2 ;;
    *) echo "usage: $0 [--preset P] [--build DIR] [--in-process-store DIR] [--check-runs N]" >&2; exit 2 ;;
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
program=$build/bin/jump_metastability_2d
# 1. The in-process runner of the same build on the Slurm sweep's store: it must find every run
# there (the same keys) and write the same results.tsv.
"$program" --preset "$preset" --out "$work/in_process" --run-store "$work/runs" --bed-store "$build/beds" --no-figures \
  > "$work/in_process.log" 2>&1 || true
if grep -q 'runs to run\|run .* of .* s, checkpoint\|runs done' "$work/in_process.log"; then
  echo "FAIL: the in-process runner found runs missing in the Slurm store ($work/in_process.log)"; status=1
elif diff <(values "$work/out/results.tsv") <(values "$work/in_process/results.tsv") > /dev/null; then
  echo "in-process runner on the Slurm store: every run reused ($(grep '^reusing' "$work/in_process.log" | sed 's/ kept in.*//' | paste -sd';')), the same results.tsv ($(values "$work/out/results.tsv" | wc -l) values)"
else
  echo "FAIL: the in-process runner's results.tsv differs from the Slurm gather's"; status=1
fi
# 2. A sample of runs computed again by the in-process runner into a copy of the store without
# them: each run's record the same as the Slurm task's, line for line (its wall time aside).
sample=$(grep -v '^#' "$work/out/runs.tsv" | sort -t$'\t' -k3 -g | head -${check_runs})
rm -rf "$work/check_store" && cp -r "$work/runs" "$work/check_store"
for f in $(cut -f6 <<<"$sample"); do rm "$work/check_store/$f"; done
"$program" --preset "$preset" --out "$work/check_out" --run-store "$work/check_store" --bed-store "$build/beds" --workers 2 \
  --only-runs "$(cut -f1 <<<"$sample" | paste -sd,)" > "$work/check.log" 2>&1
record() { grep -v -e '^# provenance' -e 'wall_seconds' "$1"; }
same=0
for f in $(cut -f6 <<<"$sample"); do
  if diff <(record "$work/runs/$f") <(record "$work/check_store/$f") > /dev/null; then same=$((same + 1)); else echo "FAIL: run $f differs between the runners"; status=1; fi
done
echo "runs computed again in-process: $same of $(wc -l <<<"$sample") the same record as the Slurm task's ($(cut -f1 <<<"$sample" | paste -sd' '))"
# 3. The committed in-process results: the same values when they come from the same physics (the
# fingerprint in their provenance line). From another build's physics they are another realization
# of the same model, and the comparison is printed, not failed.
committed_physics=$(sed -n 's/.*physics \([0-9a-f]\{16\}\).*/\1/p' "$committed" | head -1)
build_physics=$("$program" --version | sed -n 's/.*physics \([0-9a-f]\{16\}\).*/\1/p')
if diff <(values "$committed") <(values "$work/out/results.tsv") > "$work/committed.diff"; then
  echo "results.tsv: the committed in-process values, $(values "$work/out/results.tsv" | wc -l) of them"
elif [ "$committed_physics" = "$build_physics" ]; then
  cat "$work/committed.diff"; echo "FAIL: results.tsv differs from the committed one of the same physics ($build_physics)"; status=1
else
  echo "NOTE: the committed results.tsv is of physics ${committed_physics:-unrecorded}, this build's $build_physics: another realization, $(grep -c '^>' "$work/committed.diff") of $(values "$work/out/results.tsv" | wc -l) values differ ($work/committed.diff)"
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
