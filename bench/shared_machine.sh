#!/usr/bin/env bash
# Two threads against one on a machine that other busy processes share (issue #17): a cluster node
# shared with another job, a laptop with a browser open. `busy` processes (`yes > /dev/null`, each
# pinned to a vCPU from the last one down with -p, or left to the scheduler) run throughout; in
# each round every build's bench_bed runs the 3D LAMMPS bed (4,500 grains) on one thread and on
# two, unpinned, the order alternating from round to round (this VM's vCPUs drift in speed,
# bench/JOURNAL.md). A round gives one ratio, two threads' rate over one thread's in the same
# conditions; the issue asks for at least 0.8 under one busy process. With -b 0 it measures the
# quiet machine. Several build directories are measured interleaved, for a before/after.
# Usage: bench/shared_machine.sh [-r rounds] [-s seconds per run] [-b busy processes] [-p] [build-dir ...]
set -euo pipefail
rounds=5 seconds=3 busy=1 pin_busy=0
while getopts "r:s:b:p" option; do
  case $option in
    r) rounds=$OPTARG ;;
    s) seconds=$OPTARG ;;
    b) busy=$OPTARG ;;
    p) pin_busy=1 ;;
    *) sed -n 's/^# Usage: //p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
builds=("${@:-build}")
here=$(cd "$(dirname "$0")" && pwd)
for b in "${builds[@]}"; do
  [[ -x $b/bench/bench_bed ]] || { echo "shared_machine: $b/bench/bench_bed is missing: run 'make bench' first" >&2; exit 2; }
done
cpus=$(nproc)
pids=()
stop_busy() { ((${#pids[@]})) && kill "${pids[@]}" 2>/dev/null && wait "${pids[@]}" 2>/dev/null; true; }
trap stop_busy EXIT
for ((k = 0; k < busy; ++k)); do
  if ((pin_busy)); then taskset -c $(((cpus - 1 - k % cpus))) yes >/dev/null & else yes >/dev/null & fi
  pids+=($!)
done
echo "machine: $cpus vCPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
echo "busy processes: $busy$( ((pin_busy)) && echo ', pinned from the last vCPU down'); $rounds rounds of $seconds s; load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
rate() { "$1/bench/bench_bed" --grains "$here/beds/bed3d_4500.txt" --threads "$2" --seconds "$seconds" 2>/dev/null | tail -1 | awk '{print $2}'; }
declare -A ones twos ratios
for ((r = 1; r <= rounds; ++r)); do
  for b in "${builds[@]}"; do
    if ((r % 2)); then one=$(rate "$b" 1); two=$(rate "$b" 2); else two=$(rate "$b" 2); one=$(rate "$b" 1); fi
    ones[$b]="${ones[$b]:-} $one" twos[$b]="${twos[$b]:-} $two"
    ratios[$b]="${ratios[$b]:-} $(awk -v o="$one" -v t="$two" 'BEGIN {print t / o}')"
    echo "round $r, $b: 1 thread $one, 2 threads $two particle-steps/s"
  done
done
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END {printf "%.3g (%.3g to %.3g)", a[int((NR + 1) / 2)], a[1], a[NR]}'; }
for b in "${builds[@]}"; do
  echo "$b, $busy busy: 1 thread $(median <<<"${ones[$b]}"), 2 threads $(median <<<"${twos[$b]}"); 2 threads / 1 thread, per round: $(median <<<"${ratios[$b]}")"
done
