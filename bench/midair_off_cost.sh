#!/usr/bin/env bash
# "Mid-air collisions switched off cost nothing against a scene without the class rule" (ch. 7):
# the pair kernel alone on the frozen 3D bench bed (bench/kernel_cost.cpp), under the uniform law
# and under ch. 7's class rule with half of the listed pairs above the bed height, mid-air
# collisions off (those pairs pass through) and on (their own e). The same list and the same
# pairs in every run; interleaved rounds, the order rotating, pinned to one vCPU, because this
# VM's vCPUs drift in speed (off_costs_nothing.sh says why a median of per-round ratios).
# The kernel is about a quarter to a third of a saltating step (bench_saltation's shares), so a
# kernel ratio r costs the step about (r - 1) / 3.
# Usage: bench/midair_off_cost.sh [build-dir] [rounds] [cpu]
set -euo pipefail
build=${1:-build}
rounds=${2:-7}
cpu=${3:-0}
program=$build/bench/kernel_cost
[[ -x $program ]] || { echo "midair_off_cost: $program is missing: run 'make bench' first" >&2; exit 2; }
echo "machine: $(nproc) vCPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); pinned to vCPU $cpu"
declare -A ns
declare -a off_ratios midair_ratios
for ((r = 1; r <= rounds; ++r)); do
  order=(uniform off midair)
  for ((k = 0; k < r % 3; ++k)); do order=("${order[@]:1}" "${order[0]}"); done
  for c in "${order[@]}"; do
    ns[$c]=$(taskset -c "$cpu" "$program" --classes "$c" --sweeps 1000 | awk '/^ns per entry/ {print $4}')
  done
  printf 'round %d: ns per entry uniform %s, off %s, midair %s\n' "$r" "${ns[uniform]}" "${ns[off]}" "${ns[midair]}"
  off_ratios+=("$(awk -v a="${ns[off]}" -v b="${ns[uniform]}" 'BEGIN {print a / b}')")
  midair_ratios+=("$(awk -v a="${ns[midair]}" -v b="${ns[uniform]}" 'BEGIN {print a / b}')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
range() { printf '%s\n' "$@" | sort -g | sed -n '1p;$p' | paste -sd' ' | awk '{printf "%.3f to %.3f", $1, $2}'; }
printf 'kernel time / uniform law: mid-air off %.3f (%s), mid-air e = 0.9 %.3f (%s); medians of the rounds\n' \
  "$(median "${off_ratios[@]}")" "$(range "${off_ratios[@]}")" "$(median "${midair_ratios[@]}")" "$(range "${midair_ratios[@]}")"
