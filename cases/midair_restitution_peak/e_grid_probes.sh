#!/usr/bin/env bash
# midair_restitution_peak: is the missing restitution peak a property of the contacts' softness, of
# the bed-height rule, or of the winds run? The e grid at theta = 0.44 (where the thesis' e = 0.7
# overtakes e = 1, L3847-3849, and its peak of fig. 7.8 is clear) under five settings, and e = 0.7,
# 1.0 and off at stronger winds, each a custom run of the ci preset with the speed-accuracy trade's
# base (5 s runs, a 1.5 s transient, n_c 50, seed 1; README, "Speed-accuracy trade"):
#   packing_tau_c_0.05      MODEL.md's packing rule for h0, the paper preset's tau_c
#   packing_tau_c_0.02      stiffer contacts (the trade's tau_c that moved the fluxes)
#   packing_tau_c_0.01      stiffer again, e = 0.7 and off only (is tau_c = 0.02 converged?)
#   threshold_tau_c_0.05    the thesis' h0 rule (the wind first above 0.1 u*, L2133-2140)
#   threshold_tau_c_0.02    both
#   packing_strong_winds    theta = 0.6, 0.8, e = 0.7, 1.0 and off ("for theta > 0.44 the flux is higher
#                           for e = 0.7 than for e = 1.0", L3847-3849)
# Resumable (the runs are kept in the run store; a setting with its results.tsv is not run again).
# Writes the combined table (every setting's q~(theta, e), its error and q~/q~(off) at the same theta)
# and, with gnuplot, the figure q~(e)/q~(off) against e at theta = 0.44.
#   cases/midair_restitution_peak/e_grid_probes.sh [build-dir] [table]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
table=${2:-cases/midair_restitution_peak/results/e_grid_probes/flux_vs_e.tsv}
program=$build/bin/midair_restitution_peak
[[ -x $program ]] || { echo "e_grid_probes: $program is not built (cmake --build $build --target midair_restitution_peak)" >&2; exit 2; }
out=$build/cases/midair_restitution_peak/e_grid_probes
grid='[0.5,0.6,0.7,0.75,0.8,0.9,1.0]'
threshold='wind.bed_height_rule="wind_threshold"'
# name|theta|tau_c|h0 rule|mid-air e (off is always run)|extra --set
settings=(
  "packing_tau_c_0.05|[0.44]|0.05|packing|$grid|"
  "packing_tau_c_0.02|[0.44]|0.02|packing|$grid|"
  "packing_tau_c_0.01|[0.44]|0.01|packing|[0.7]|"
  "threshold_tau_c_0.05|[0.44]|0.05|wind_threshold|$grid|$threshold"
  "threshold_tau_c_0.02|[0.44]|0.02|wind_threshold|$grid|$threshold"
  "packing_strong_winds|[0.6,0.8]|0.05|packing|[0.7,1.0]|"
)
for s in "${settings[@]}"; do
  IFS='|' read -r name thetas tau_c rule e_grid extra <<<"$s"
  if [[ -f $out/$name/results.tsv ]]; then echo "e_grid_probes: $name done before, kept"; continue; fi
  echo "e_grid_probes: running $name"
  rc=0
  # shellcheck disable=SC2086
  "$program" --preset ci --no-figures --workers 2 --run-store "$build/runs" --bed-store "$build/beds" \
    --param transient_s=1.5 "sweep=$thetas" "midair_e=$e_grid" \
    --set scene.duration_s=5 contact.tau_c="$tau_c" $extra --out "$out/$name" >"$out.$name.log" 2>&1 || rc=$?
  # 1: the regression gate, which a custom run does not have; 3: stopped with its checkpoints
  if ((rc == 3)); then echo "e_grid_probes: $name interrupted, its runs checkpointed: run again to continue" >&2; exit 3; fi
  if ((rc != 0 && rc != 1)) || [[ ! -f $out/$name/results.tsv ]]; then
    echo "e_grid_probes: $name failed (exit $rc), see $out.$name.log" >&2; exit 1
  fi
done
mkdir -p "$(dirname "$table")"
{
  echo "# midair_restitution_peak: saturated q~ against the mid-air e (-1: off) under six settings"
  echo "# (cases/midair_restitution_peak/e_grid_probes.sh): 5 s runs, 1.5 s transient, n_c 50, seed 1;"
  echo "# error = the block standard error; ratio = q~(e) / q~(off) of the same setting and theta"
  echo "# $(date -u +%Y-%m-%d) $(git rev-parse --short HEAD 2>/dev/null || echo '?') $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
  printf 'setting\ttau_c\th0_rule\ttheta\te\tq_dimensionless\terror\tratio_to_off\n'
  for s in "${settings[@]}"; do
    IFS='|' read -r name _ tau_c rule _ _ <<<"$s"
    awk -v name="$name" -v tau_c="$tau_c" -v rule="$rule" -F'\t' '
      !/^#/ { th[++n] = $1; e[n] = $2; q[n] = $3; err[n] = $4; if ($2 == -1) off[$1] = $3 }
      END { for (k = 1; k <= n; ++k) printf "%s\t%s\t%s\t%g\t%g\t%.5g\t%.2g\t%.4g\n", name, tau_c, rule, th[k], e[k], q[k], err[k], q[k] / off[th[k]] }
    ' "$out/$name/flux_vs_e.tsv"
  done
} >"$table.partial"
mv "$table.partial" "$table"
echo "e_grid_probes: table in $table"
column -t -s $'\t' "$table" | grep -v '^#'
if command -v gnuplot >/dev/null; then
  gnuplot -e "table='$table'; output='$out/flux_ratio_vs_e.png'" "$root/plots/midair_e_grid_probes.gp" &&
    echo "e_grid_probes: figure in $out/flux_ratio_vs_e.png"
fi
