#!/usr/bin/env bash
# Runs the speed benchmarks on the beds that the peer engine (LAMMPS) also ran, on one and two
# threads, and prints one summary line per run. Usage: bench/run_all.sh [build-dir]
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
bench=$build/bench/bench_bed
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
run() {  # label, [program], arguments...
  local label=$1; shift
  local program=$bench
  if [[ $# -gt 0 && -x $1 ]]; then program=$1; shift; fi
  local line
  line=$("$program" "$@" | tail -1)
  printf '%-34s %s\n' "$label" "$line"
}
for t in 1 2; do
  run "3D bed 4,500 (LAMMPS bed)" --grains "$here/beds/bed3d_4500.txt" --threads $t
  run "3D bed 18,000 (4 x along x)" --grains "$here/beds/bed3d_4500.txt" --replicate 4 --threads $t
  run "2D bed 500 (LAMMPS bed)" --grains "$here/beds/bed2d_500.txt" --threads $t
  run "3D standard bed (generated)" --bed-store "$build/beds" --threads $t
  run "2D saltation, theta 0.1, 250 D" "$build/bench/bench_saltation" --threads $t --seconds 5
  run "2D saltation, theta 0.1, 1000 D" "$build/bench/bench_saltation" --threads $t --seconds 5 --height 1000
done
# What the optional physics costs when it is off (issue #4: within 2%).
bash "$here/off_costs_nothing.sh" "$build" 3 | tail -1
