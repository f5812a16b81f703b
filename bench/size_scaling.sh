#!/usr/bin/env bash
# "The cost per particle-step should not grow by more than 10% from 4,500 to 18,000 grains"
# (issue #4): bench_bed on the LAMMPS bed and on the same bed tiled 4 x along x, one thread,
# pinned to one vCPU, back to back, the order alternating from round to round (as in
# off_costs_nothing.sh: this VM's vCPUs drift in speed, bench/JOURNAL.md). Each round gives one
# ratio of the two costs per particle-step; the last line is their median.
# Usage: bench/size_scaling.sh [build-dir] [rounds] [seconds per run] [cpu]
set -euo pipefail
build=${1:-build}
rounds=${2:-9}
seconds=${3:-1}
cpu=${4:-0}
here=$(cd "$(dirname "$0")" && pwd)
bed=$build/bench/bench_bed
[[ -x $bed ]] || { echo "size_scaling: $bed is missing: run 'make bench' first" >&2; exit 2; }
rate() { taskset -c "$cpu" "$bed" --grains "$here/beds/bed3d_4500.txt" --replicate "$1" --threads 1 --seconds "$seconds" 2>/dev/null | tail -1 | awk '{print $2}'; }
ratios=""
for ((r = 1; r <= rounds; ++r)); do
  if ((r % 2)); then small=$(rate 1); large=$(rate 4); else large=$(rate 4); small=$(rate 1); fi
  ratios="$ratios $(awk -v s="$small" -v l="$large" 'BEGIN {print s / l}')"
  echo "round $r: 4,500 grains $small, 18,000 grains $large particle-steps/s"
done
echo "$ratios" | tr ' ' '\n' | grep . | sort -g |
  awk '{a[NR] = $1} END {printf "cost per particle-step, 18,000 / 4,500 grains, 1 thread: median %.3f (%.3f to %.3f over %d rounds; the issue allows 1.10)\n", a[int((NR + 1) / 2)], a[1], a[NR], NR}'
