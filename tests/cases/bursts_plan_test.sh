#!/usr/bin/env bash
# intermittent_bursts' plan (cases/intermittent_bursts/main.cpp): a grid's duration_s sets its series'
# length; a point in two grids is one run, as long as the longer of their series; a grid's seeds are
# one run each, the seed a point shares with another grid one run of both; a duration_s that
# leaves nothing after the transient, or a seed that is not a whole number, is refused, naming the
# key, its value and the valid range.
# The runs are compared by their files in the run store (the hash of the run's key, --list-runs).
#   tests/cases/bursts_plan_test.sh <intermittent_bursts binary>
set -uo pipefail
program=${1:?usage: $0 <intermittent_bursts binary>}
source "$(dirname "$0")/preamble.sh"
# file_of <grids> <label>: the run-store file of the run <label> under --param grid=<grids>
file_of() {
  "$program" --preset paper --out "$scratch/out" --run-store "$scratch/store" --list-runs --param "grid=$1" |
    awk -F'\t' -v l="$2" '$2 == l { print $4 }'
}
point='ratio=[0.85],dissipation=[0.03]'
label=r0.850_eps0.0300_e0.65_seed1
short=$(file_of "[{name=\"a\",$point,duration_s=15}]" $label)
long=$(file_of "[{name=\"a\",$point,duration_s=60}]" $label)
both=$(file_of "[{name=\"a\",$point,duration_s=15},{name=\"b\",$point,duration_s=60}]" $label)
both_reversed=$(file_of "[{name=\"b\",$point,duration_s=60},{name=\"a\",$point,duration_s=15}]" $label)
default=$(file_of "[{name=\"a\",$point}]" $label)
[ -n "$short" ] && [ -n "$long" ] || fail "no run $label listed"
[ "$short" != "$long" ] || fail "15 s and 60 s series are the same run ($short)"
[ "$both" = "$long" ] || fail "the point of a 15 s and a 60 s grid is $both, not the 60 s run $long"
[ "$both_reversed" = "$long" ] || fail "in the other order, the point is $both_reversed, not the 60 s run $long"
[ "$default" = "$short" ] || fail "without duration_s the run is $default, not the preset's 15 s series $short"
runs=$("$program" --preset paper --out "$scratch/out" --run-store "$scratch/store" --list-runs \
        --param "grid=[{name=\"a\",$point,duration_s=15},{name=\"b\",$point,duration_s=60}]" | grep -vc '^#')
[ "$runs" = 1 ] || fail "the point of two grids is $runs runs, not 1"
# seeds: grid b repeats grid a's point at seeds 1-3; its seed 1 is grid a's run
seeded=$("$program" --preset paper --out "$scratch/out" --run-store "$scratch/store" --list-runs \
         --param "grid=[{name=\"a\",$point},{name=\"b\",$point,seeds=[1,2,3]}]" | grep -v '^#')
[ "$(echo "$seeded" | wc -l)" = 3 ] || fail "a point at seeds 1-3 in one grid and 1 in another is not 3 runs: $seeded"
[ "$(echo "$seeded" | awk -F'\t' '$2 == "'$label'" { print $4 }')" = "$default" ] ||
  fail "seed 1 of grid b is not grid a's run $default"
echo "$seeded" | awk -F'\t' '{ print $2 }' | grep -qx "r0.850_eps0.0300_e0.65_seed3" || fail "no run at seed 3: $seeded"
message=$("$program" --preset paper --out "$scratch/out" --run-store "$scratch/store" --list-runs \
          --param "grid=[{name=\"a\",$point,seeds=[1.5]}]" 2>&1)
rc=$?
[ $rc = 2 ] || fail "seeds = [1.5] exits $rc, not 2 (bad input)"
case $message in *"seed 1.5 is not an integer in 0 to 2147483647"*) ;; *) fail "the message does not name the seed 1.5 and the range: $message" ;; esac
message=$("$program" --preset paper --out "$scratch/out" --run-store "$scratch/store" --list-runs \
          --param "grid=[{name=\"a\",$point,duration_s=0.5}]" 2>&1)
rc=$?
[ $rc = 2 ] || fail "duration_s = 0.5 (below the transient) exits $rc, not 2 (bad input)"
case $message in *"duration_s 0.5 outside (transient_s = 1, 1e4] s"*) ;; *) fail "the message does not name duration_s, 0.5 and the range: $message" ;; esac
[ $status = 0 ] && echo "bursts plan: a grid's duration_s and seeds, a point in two grids as the longer series, a bad duration_s and seed refused"
exit $status
