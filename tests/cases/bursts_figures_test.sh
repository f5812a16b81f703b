#!/usr/bin/env bash
# intermittent_bursts' analysis and figures on runs of its paper preset (the archived records,
# results/paper/runs/), gathered without running: a run with no tracer and no airborne flux at all
# (u*/u*_t = 0.75) beside two with bursts (0.90 and 0.95 at <eps> = 0.005), all three filmed by
# the laser sheet. The figures must all be drawn: a series with nothing in flight once made the
# plot script stop (an integer tic step of 1/2 = 0) and so the whole case fail.
#   tests/cases/bursts_figures_test.sh <build-dir>
set -uo pipefail
build=${1:?usage: $0 <build-dir>}
source "$(dirname "$0")/preamble.sh"
bash cases/common/archive_runs.sh restore intermittent_bursts paper "$build" --run-store "$scratch/store" || fail "restore"
grids='[{name="quiet",ratio=[0.75],dissipation=[0],duration_s=5},{name="map",ratio=[0.90,0.95],dissipation=[0.005]}]'
"$build/bin/intermittent_bursts" --preset paper --run-store "$scratch/store" --bed-store "$scratch/beds" --out "$scratch/out" \
  --reuse-runs-of-any-build --gather --param "grid=$grids" >"$scratch/log" 2>&1
rc=$?
[ $rc -eq 0 ] || { tail -5 "$scratch/log"; fail "gather exited $rc (0 expected: a custom plan is checked, not gated)"; }
# the quiet run is the case this test is for: no airborne flux in its whole series
q=$(awk -F'\t' '$1 == "r0.750_eps0.0000_e0.65_seed1" {print $6}' "$scratch/out/bursts.tsv")
[ "$q" = 0 ] || fail "the quiet run's mean airborne flux is '$q', not 0: the test no longer covers an empty series"
for figure in flux_series regime_map flux_vs_u_star flux_vs_dissipation instrument_vs_detector; do
  for ext in png svg; do
    [ -s "$scratch/out/$figure.$ext" ] || fail "no figure $figure.$ext"
  done
done
[ $status -eq 0 ] && echo "the analysis and the five figures of three paper runs, one without flux: ok"
exit $status
