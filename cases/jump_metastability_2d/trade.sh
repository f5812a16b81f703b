#!/usr/bin/env bash
# The speed-accuracy trade of jump_metastability_2d (README, "Speed-accuracy trade"): flux runs at
# theta = 0.07, 0.10, 0.20 with one knob changed at a time from the base setting (tau_c 0.05,
# n_c 50, 8 s runs, 500 grains, seed 1, the case's model defaults), each run's cost and saturated
# flux collected into one table.
# Resumable: a setting whose results.tsv exists is not run again.
# Usage: cases/jump_metastability_2d/trade.sh [build-dir] [table]
set -euo pipefail
build=${1:-build}
table=${2:-cases/jump_metastability_2d/results/trade/trade.tsv}
out=$build/cases/jump_metastability_2d/trade
case_bin=$build/bin/jump_metastability_2d
thetas="[0.07,0.10,0.20]"  # above this model's jump, where every run lives
tags="0.070 0.100 0.200"  # the same theta as the case's result keys write them
# Flux runs only: the sweep, none of the ci preset's other runs.
common="--param sweep=$thetas series=[] bed_height_check=[] perturbed_of_theta_c=[] settling_of_theta_c=[] --no-figures"
# name | knob | value | arguments
settings=(
  "base|base|-|--set scene.duration_s=8"
  "tau_c_0.1|tau_c|0.1|--set scene.duration_s=8 contact.tau_c=0.1"
  "tau_c_0.02|tau_c|0.02|--set scene.duration_s=8 contact.tau_c=0.02"
  "tau_c_0.01|tau_c|0.01|--set scene.duration_s=8 contact.tau_c=0.01"
  "tau_c_0.01_seed_2|tau_c|0.01 seed 2|--set scene.duration_s=8 contact.tau_c=0.01 scene.seed=2"
  "n_c_25|steps_per_contact|25|--set scene.duration_s=8 contact.steps_per_contact=25"
  "n_c_100|steps_per_contact|100|--set scene.duration_s=8 contact.steps_per_contact=100"
  "duration_4|duration_s|4|--set scene.duration_s=4"
  "duration_16|duration_s|16|--set scene.duration_s=16"
  "grains_1000|grains|1000|--set scene.duration_s=8 bed.grains=1000"
  "seed_2|seed|2|--set scene.duration_s=8 scene.seed=2"
  "seed_3|seed|3|--set scene.duration_s=8 scene.seed=3"
)
for s in "${settings[@]}"; do
  IFS='|' read -r name knob value args <<<"$s"
  if [[ -f $out/$name/results.tsv ]]; then echo "trade: $name done before, kept"; continue; fi
  echo "trade: running $name ($args)"
  # shellcheck disable=SC2086
  "$case_bin" --preset ci --out "$out/$name" --bed-store "$build/beds" --run-store "$build/runs" $common $args >"$out.$name.log" 2>&1 ||
    { echo "trade: $name failed, see $out.$name.log"; exit 1; }
done
mkdir -p "$(dirname "$table")"
tmp=$table.partial
{
  echo "# jump_metastability_2d speed-accuracy trade: one knob changed at a time from the base setting"
  echo "# (tau_c 0.05, n_c 50, 8 s runs with 1.5 s transient, 500 grains, seed 1); q = saturated q~ (A = L_x W),"
  echo "# err = its block standard error; cost = particle-steps and run seconds of the three runs (one thread each)."
  echo "# $(date -u +%Y-%m-%d) $(git rev-parse --short HEAD 2>/dev/null || echo '?') $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
  printf 'name\tknob\tvalue\tparticle_steps\trun_seconds'
  for t in $tags; do printf '\tq_%s\terr_%s' "$t" "$t"; done
  printf '\n'
  for s in "${settings[@]}"; do
    IFS='|' read -r name knob value args <<<"$s"
    awk -v name="$name" -v knob="$knob" -v value="$value" -v tags="$tags" -F'\t' '
      { v[$1] = $2 }
      END {
        printf "%s\t%s\t%s\t%.4g\t%.1f", name, knob, value, v["cost_particle_steps"], v["cost_run_seconds"]
        n = split(tags, th, " ")
        for (k = 1; k <= n; ++k) printf "\t%.5g\t%.2g", v["q_theta_" th[k]], v["q_error_theta_" th[k]]
        printf "\n"
      }' "$out/$name/results.tsv"
  done
} >"$tmp"
mv "$tmp" "$table"
echo "trade: table in $table"
column -t -s $'\t' "$table" | sed -n '5,$p'
