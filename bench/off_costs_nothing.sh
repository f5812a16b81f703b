#!/usr/bin/env bash
# "A switched-off feature costs nothing" (issue #4): bench_saltation (the core with the optional
# physics, lift and perturbation switched off at run time) against bench_saltation_bare (the
# core built without them, optional_physics.hpp), on the same saltating scene, the same number
# of steps, pinned to one vCPU and interleaved A B A B..., because this VM's vCPUs drift in speed
# (bench/JOURNAL.md). The two must end in the same state (same checksum). The last line is the
# median over the rounds of each round's speed ratio: the vCPU can change speed by 40% from one
# run to the next (2026-12-15: 2.1e7 then 3.0e7 particle-steps/s), and a ratio of two adjacent
# runs is hit by such a jump only in the round where it happens, while a ratio of medians is
# hit whenever the jumps fall unevenly between the two programs. The order within a round
# alternates (full bare, bare full, ...) so that a slow drift does not favour either.
# Usage: bench/off_costs_nothing.sh [build-dir] [rounds] [cpu]
set -euo pipefail
build=${1:-build}
rounds=${2:-5}
cpu=${3:-0}
steps=40000
full=$build/bench/bench_saltation
bare=$build/bench/bench_saltation_bare
for p in "$full" "$bare"; do
  [[ -x $p ]] || { echo "off_costs_nothing: $p is missing: run 'make bench' first" >&2; exit 2; }
done
echo "machine: $(nproc) vCPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); pinned to vCPU $cpu; $steps steps a run"
declare -a rate_full rate_bare ratios
sums=""
for ((r = 1; r <= rounds; ++r)); do
  order="full bare"; ((r % 2 == 0)) && order="bare full"
  for which in $order; do
    program=$full; [[ $which == bare ]] && program=$bare
    out=$(taskset -c "$cpu" "$program" --steps $steps --develop 0.5 2>/dev/null)
    rate=$(awk '/^particle-steps\/s:/ {print $2}' <<<"$out")
    sum=$(awk '/^state checksum/ {print $NF}' <<<"$out")
    sums+="$sum "
    printf 'round %d %-5s %s particle-steps/s, checksum %s\n' "$r" "$which" "$rate" "$sum"
    if [[ $which == full ]]; then rate_full+=("$rate"); else rate_bare+=("$rate"); fi
  done
  ratios+=("$(awk -v f="${rate_full[-1]}" -v b="${rate_bare[-1]}" 'BEGIN {print b / f}')")
done
distinct=$(tr ' ' '\n' <<<"$sums" | sed '/^$/d' | sort -u | wc -l)
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
m_full=$(median "${rate_full[@]}")
m_bare=$(median "${rate_bare[@]}")
m_ratio=$(median "${ratios[@]}")
if [[ $distinct -ne 1 ]]; then
  echo "off_costs_nothing: the two builds ended in different states ($distinct checksums): they do not run the same physics (if one binary is older than the other, make bench rebuilds both)" >&2
  exit 1
fi
awk -v f="$m_full" -v b="$m_bare" -v r="$m_ratio" -v lo="$(printf '%s\n' "${ratios[@]}" | sort -g | head -1)" \
  -v hi="$(printf '%s\n' "${ratios[@]}" | sort -g | tail -1)" 'BEGIN {
  printf "same final state in every run; median particle-steps/s: with optional physics (off) %.4g, bare build %.4g\n", f, b
  printf "per-round speed ratio bare / full: median %.4f (from %.4f to %.4f)\n", r, lo, hi
  printf "off costs: %+.1f%% (median of the rounds; the issue allows 2%%)\n", 100 * (r - 1) }'
