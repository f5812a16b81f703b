#!/usr/bin/env bash
# Runs the speed benchmarks on the beds that the peer engine (LAMMPS) also ran, on one and two
# threads, each configuration `rounds` times interleaved with the others (this VM's vCPUs drift in
# speed by up to 1.7x from one minute to the next, bench/JOURNAL.md), and prints one line per
# configuration: the median and the range of its particle-steps/s.
# Usage: bench/run_all.sh [build-dir] [rounds] [seconds per run]
set -euo pipefail
build=${1:-build}
rounds=${2:-3}
seconds=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
bed=$build/bench/bench_bed
salt=$build/bench/bench_saltation
for p in "$bed" "$salt"; do
  [[ -x $p ]] || { echo "run_all: $p is missing: run 'make bench' first" >&2; exit 2; }
done
echo "machine: $(nproc) vCPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); $rounds rounds of $seconds s"
# Two threads are as fast as a line moves between the two vCPUs, which the host changes.
line_cost() { [[ -x $build/bench/region_cost ]] && echo "$1: $("$build/bench/region_cost" 2 20000 | tail -1)" || true; }
line_cost before
labels=() commands=()
add() { labels+=("$1"); shift; commands+=("$*"); }
# One-thread runs are pinned to vCPU 0, so that a round compares them on one vCPU (the two
# drift apart, bench/JOURNAL.md), and the 4,500 and 18,000-grain beds run back to back.
pin=()
command -v taskset >/dev/null && pin=(taskset -c 0)
for t in 1 2; do
  p=()
  ((t == 1)) && p=("${pin[@]}")
  add "3D bed 4,500 (LAMMPS bed), $t thread(s)" "${p[@]}" "$bed" --grains "$here/beds/bed3d_4500.txt" --threads $t --seconds "$seconds"
  add "3D bed 18,000 (4 x along x), $t thread(s)" "${p[@]}" "$bed" --grains "$here/beds/bed3d_4500.txt" --replicate 4 --threads $t --seconds "$seconds"
  add "2D bed 500 (LAMMPS bed), $t thread(s)" "${p[@]}" "$bed" --grains "$here/beds/bed2d_500.txt" --threads $t --seconds "$seconds"
done
# The machine's own ceiling for two threads: two one-thread runs of the LAMMPS bed at the same
# time, one on each vCPU, their rates added. On this VM it is well below twice one run alone
# (bench/JOURNAL.md): no two-thread code can beat it, so it is the yardstick for the line above.
(($(nproc) >= 2)) && add "3D bed 4,500, two 1-thread runs at once (sum)" ceiling
add "2D saltation, theta 0.1, 250 D, 1 thread" "${pin[@]}" "$salt" --seconds "$seconds"
add "2D saltation, theta 0.1, 1000 D, 1 thread" "${pin[@]}" "$salt" --seconds "$seconds" --height 1000
# 3D saltation (scenes/saltation_3d.toml, 4,500 grains, 700 D tall) at theta = 0.1 and 0.44, timed
# after 1 s of simulated time: q~ levels off by 0.3 s at 0.1 and by 0.5-0.6 s at 0.44 (within
# 2% of its 0.5-2.5 s mean; bench/JOURNAL.md), so 1 s is a developed layer at both. The developed
# states are kept in $build/bench/developed (a minute or two each to make, once): the rounds
# start from them.
for theta in 0.1 0.44; do
  developed=(--scene "$here/../scenes/saltation_3d.toml" --shields $theta --develop 1
             --developed "$build/bench/developed/saltation_3d_$theta.h5" --seconds "$seconds")
  "$salt" "${developed[@]}" --steps 500 >/dev/null 2>&1  # makes the developed state if missing
  add "3D saltation, theta $theta, 1 thread" "${pin[@]}" "$salt" "${developed[@]}" --threads 1
  add "3D saltation, theta $theta, 2 threads" "$salt" "${developed[@]}" --threads 2
done
declare -a rates
for ((r = 1; r <= rounds; ++r)); do
  for k in "${!commands[@]}"; do
    if [[ ${commands[$k]} == ceiling ]]; then
      one=("$bed" --grains "$here/beds/bed3d_4500.txt" --threads 1 --seconds "$seconds")
      rate=$( (taskset -c 0 "${one[@]}" 2>/dev/null | tail -1 & taskset -c 1 "${one[@]}" 2>/dev/null | tail -1; wait) |
        awk '{s += $2} END {print s}')
      rates[$k]="${rates[$k]:-} $rate"
      continue
    fi
    # shellcheck disable=SC2086
    rate=$(${commands[$k]} 2>/dev/null | tail -1 | awk '{print $2}')
    rates[$k]="${rates[$k]:-} $rate"
  done
done
for k in "${!commands[@]}"; do
  echo "${rates[$k]}" | tr ' ' '\n' | grep . | sort -g |
    awk -v label="${labels[$k]}" '{a[NR] = $1} END {printf "%-44s median %.3g particle-steps/s (%.3g to %.3g)\n", label, a[int((NR + 1) / 2)], a[1], a[NR]}'
done
line_cost after
# How the cost per particle-step grows with the bed (issue #4: by 10% at most to 18,000 grains).
bash "$here/size_scaling.sh" "$build" 5 "$seconds" | tail -1
# What the optional physics costs when it is off (issue #4: within 2%).
bash "$here/off_costs_nothing.sh" "$build" 3 | tail -1
