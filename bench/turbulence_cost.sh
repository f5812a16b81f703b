#!/usr/bin/env bash
# What the turbulence tracer costs (turbulence/tracer.hpp; issue "turbulent fluctuations", its
# budget: a step with it at most 1.3x the step without, and off nothing). bench_saltation on the
# 3D scene of ch. 4.2 (scenes/saltation_3d.toml) on the 4,500-grain bed of bench/beds, the
# setting of the intermittent-bursts case (a bed at rest, the wind at u* = 0.17 m/s, theta =
# 0.0065, below the threshold), the same number of steps, pinned to one vCPU, interleaved:
#   off    this build, no [turbulence] (the tracer not in the scene)
#   force  this build, <eps> = 0.03 m^2/s^3, F = m a_t (the default coupling)
#   drag   this build, <eps> = 0.03 m^2/s^3, u_t in the drag (eq. 2.40)
#   every  this build, <eps> = 0.03 m^2/s^3, F = m a_t, the tracers stepped at every DEM step
#          (update_t_eta = 0: their worst case; by default they step every t_eta / 100)
#   before (with a second build dir) the same bench built from the commit before the tracer
# The order within a round rotates, so that a slow drift favours none, and the report is the
# median over the rounds of each round's ratio (bench/off_costs_nothing.sh says why: this VM's
# vCPU changes speed by tens of percent from one run to the next, a ratio of adjacent runs is hit
# only in the round where it happens), and the rates are per second of the process' CPU time (on
# a machine loaded by other work the wall time holds the waits for the vCPU; one thread, so CPU
# time is the step's). "off" and "before" must end in the same state. The tracer's
# own share of the step is printed per run ("tracer x% of the step": the force fields' stage less
# the wind's); with the force coupling the bed's grains are shaken, so the pair list may be rebuilt
# more often than over the bed at rest: the list builds are printed with each run.
# Usage: bench/turbulence_cost.sh [build-dir] [build-dir-before|-] [rounds] [cpu] [steps]
set -euo pipefail
build=${1:-build}
before=${2:--}
rounds=${3:-5}
cpu=${4:-0}
steps=${5:-2000}
here=$(cd "$(dirname "$0")" && pwd)
bench=$build/bench/bench_saltation
[[ -x $bench ]] || { echo "turbulence_cost: $bench is missing: build the bench_saltation target" >&2; exit 2; }
programs=(off force drag every)
if [[ $before != - ]]; then
  [[ -x $before/bench/bench_saltation ]] || { echo "turbulence_cost: $before/bench/bench_saltation is missing" >&2; exit 2; }
  programs+=(before)
fi
scene=$(mktemp --suffix=.toml)
trap 'rm -f "$scene"' EXIT
# The 3D scene with the committed bed instead of a generated one, and no trigger (the case has none).
sed -e 's|^source = "generate"|source = "file"\nfile = "'"$here"'/beds/bed3d_4500.txt"|' -e '/^layers = /d' \
    -e 's|^grains = 5 .*|grains = 0|' -e 's|^shields = 0.1|shields = 0.0065|' "$here/../scenes/saltation_3d.toml" >"$scene"
echo "machine: $(nproc) vCPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); pinned to vCPU $cpu; $steps steps a run"
declare -A rate sum
declare -a r_force r_drag r_every r_before
for ((r = 1; r <= rounds; ++r)); do
  n=${#programs[@]}
  order=()
  for ((k = 0; k < n; ++k)); do order+=("${programs[$(((k + r) % n))]}"); done
  for which in "${order[@]}"; do
    program=$bench; args=()
    case $which in
      force) args=(--turbulence 0.03) ;;
      drag) args=(--turbulence 0.03 --coupling drag) ;;
      every) args=(--turbulence 0.03 --update-t-eta 0) ;;
      before) program=$before/bench/bench_saltation ;;
    esac
    out=$(taskset -c "$cpu" "$program" --scene "$scene" --steps "$steps" --develop 0 "${args[@]}" 2>/dev/null)
    rate[$which]=$(awk '/^particle-steps per CPU second:/ {print $5}' <<<"$out")
    sum[$which]=$(awk '/^state checksum/ {print $NF}' <<<"$out")
    share=$(awk '/^turbulence tracer:/ {print $3}' <<<"$out")
    builds=$(awk '/^list builds:/ {print $3}' <<<"$out")
    printf 'round %d %-6s %s particle-steps per CPU second, %s list builds, checksum %s%s\n' "$r" "$which" "${rate[$which]}" "$builds" \
      "${sum[$which]}" "${share:+, tracer $share of the step}"
  done
  r_force+=("$(awk -v a="${rate[off]}" -v b="${rate[force]}" 'BEGIN {print a / b}')")
  r_drag+=("$(awk -v a="${rate[off]}" -v b="${rate[drag]}" 'BEGIN {print a / b}')")
  r_every+=("$(awk -v a="${rate[off]}" -v b="${rate[every]}" 'BEGIN {print a / b}')")
  if [[ $before != - ]]; then
    r_before+=("$(awk -v a="${rate[before]}" -v b="${rate[off]}" 'BEGIN {print a / b}')")
    if [[ ${sum[off]} != "${sum[before]}" ]]; then
      echo "turbulence_cost: off and before ended in different states (${sum[off]}, ${sum[before]}): not the same physics" >&2
      exit 1
    fi
  fi
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
range() { printf '%s\n' "$@" | sort -g | awk 'NR == 1 {lo = $1} {hi = $1} END {printf "%.3f to %.3f", lo, hi}'; }
printf 'step time with the tracer / without, F = m a_t: median %.3f (%s; the budget is 1.3)\n' "$(median "${r_force[@]}")" "$(range "${r_force[@]}")"
printf 'step time with the tracer / without, u_t in the drag: median %.3f (%s)\n' "$(median "${r_drag[@]}")" "$(range "${r_drag[@]}")"
printf 'step time with the tracer / without, F = m a_t, tracers stepped every DEM step: median %.3f (%s)\n' \
  "$(median "${r_every[@]}")" "$(range "${r_every[@]}")"
if [[ $before != - ]]; then
  printf 'step time off / before the tracer: median %.3f (%s; off costs %+.1f%%)\n' "$(median "${r_before[@]}")" \
    "$(range "${r_before[@]}")" "$(awk -v m="$(median "${r_before[@]}")" 'BEGIN {print 100 * (m - 1)}')"
fi
