#!/usr/bin/env bash
# A case's speed-accuracy trade: flux runs at a few theta with one knob changed at a time from a
# base setting, each setting's cost and saturated flux collected into one table. What is traded
# (the theta, the base, the knobs) is the case's own: cases/<case>/trade.conf, a bash file that
# sets
#   thetas    the sweep, as the case's --param takes it, e.g. "[0.10,0.20]"
#   tags      the same theta as the case's result keys write them, e.g. "0.100 0.200"
#   common    arguments of every run (the preset, the plan's other runs switched off)
#   q_key, err_key   result-key prefixes of the flux and its error (the tag is appended)
#   about     comment lines for the table's head (what the base setting is, the units of q)
#   extra     optional: further result keys shown as columns after the fluxes (e.g. max_overlap_D)
#   settings  "name|knob|value|arguments" per setting
#   parallel  optional: how many settings run at once (default 1), for a trade whose settings
#             have one run each: each setting's program is then given one worker of its own
#             (its `common` says --workers 1), and the settings side by side fill the cores
# Resumable: a setting whose results.tsv exists is not run again; interrupted runs continue from
# their checkpoints in the run store. SIGINT or SIGTERM reaches every setting running.
# Usage: cases/common/trade.sh <case> [build-dir] [table]
set -euo pipefail
case_name=${1:?usage: trade.sh <case> [build-dir] [table]}
build=${2:-build}
table=${3:-cases/$case_name/results/trade/trade.tsv}
conf=cases/$case_name/trade.conf
[[ -f $conf ]] || { echo "trade: $conf not found (the case has no speed-accuracy trade)" >&2; exit 2; }
# shellcheck source=/dev/null
source "$conf"
extra=${extra:-}
out=$build/cases/$case_name/trade
case_bin=$build/bin/$case_name
mkdir -p "$out"
parallel=${parallel:-1}
[[ $parallel =~ ^[1-9][0-9]*$ ]] || { echo "trade: parallel = '$parallel' in $conf: must be a whole number from 1" >&2; exit 2; }
pids=() names=() interrupted=0 failed=0
trap 'interrupted=1; kill -TERM "${pids[@]}" 2>/dev/null || true' INT TERM
# finish_one: waits for whichever setting ends first and reports how it ended (a signal to this
# script ends a wait early: it waits on until the settings have written their checkpoints)
finish_one() {
  local rc ended="" k name
  while [[ -z ${ended:-} ]]; do
    rc=0
    wait -n -p ended "${pids[@]}" || rc=$?
  done
  for k in "${!pids[@]}"; do [[ ${pids[k]} == "$ended" ]] && name=${names[k]} && unset 'pids[k]' 'names[k]'; done
  pids=("${pids[@]}") names=("${names[@]}")
  # 3: the case stopped with its checkpoints (a signal, --stop-after-steps; core/exit_codes.hpp)
  if ((rc == 3)); then echo "trade: $name interrupted, its runs checkpointed: run the trade again to continue" >&2; interrupted=1
  elif ((rc != 0)); then echo "trade: $name failed (exit $rc), see $out/$name.log" >&2; failed=1
  else echo "trade: $name done"; fi
}
for s in "${settings[@]}"; do
  IFS='|' read -r name knob value args <<<"$s"
  if [[ -f $out/$name/results.tsv ]]; then echo "trade: $name done before, kept"; continue; fi
  ((interrupted == 0)) || break
  echo "trade: running $name ($args)"
  # shellcheck disable=SC2086
  "$case_bin" $common --out "$out/$name" --bed-store "$build/beds" --run-store "$build/runs" \
    --param "sweep=$thetas" $args >"$out/$name.log" 2>&1 &
  pids+=($!) names+=("$name")
  if ((${#pids[@]} >= parallel)); then finish_one; fi
done
while ((${#pids[@]} > 0)); do finish_one; done
trap - INT TERM
((interrupted == 0)) || exit 3
((failed == 0)) || exit 1
mkdir -p "$(dirname "$table")"
tmp=$table.partial
{
  echo "# $case_name speed-accuracy trade: one knob changed at a time from the base setting"
  printf '%s\n' "${about[@]/#/# }"
  echo "# cost = particle-steps and summed run seconds of the setting's runs"
  echo "# $(date -u +%Y-%m-%d) $(git rev-parse --short HEAD 2>/dev/null || echo '?') $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
  printf 'name\tknob\tvalue\tparticle_steps\trun_seconds'
  for t in $tags; do printf '\tq_%s\terr_%s' "$t" "$t"; done
  for k in $extra; do printf '\t%s' "$k"; done
  printf '\n'
  for s in "${settings[@]}"; do
    IFS='|' read -r name knob value args <<<"$s"
    awk -v name="$name" -v knob="$knob" -v value="$value" -v tags="$tags" -v extra="$extra" \
        -v q_key="$q_key" -v err_key="$err_key" -F'\t' '
      { v[$1] = $2 }
      END {
        printf "%s\t%s\t%s\t%.4g\t%.1f", name, knob, value, v["cost_particle_steps"], v["cost_run_seconds"]
        n = split(tags, th, " ")
        for (k = 1; k <= n; ++k) printf "\t%.5g\t%.2g", v[q_key th[k]], v[err_key th[k]]
        n = split(extra, ex, " ")
        for (k = 1; k <= n; ++k) printf "\t%.4g", v[ex[k]]
        printf "\n"
      }' "$out/$name/results.tsv"
  done
} >"$tmp"
mv "$tmp" "$table"
echo "trade: table in $table"
column -t -s $'\t' "$table" | grep -v '^#'
