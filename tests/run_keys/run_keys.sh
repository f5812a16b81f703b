#!/usr/bin/env bash
# The run keys of every case's presets against the committed lists (reference/<case>/run_keys/<preset>.tsv).
# A run's file in the run store is the hash of its key, the build token aside: the scene's canonical
# text and the case's settings. Committed results (cases/<case>/results/<preset>/) were made from
# runs under these keys; a change to the canonical text of an existing scene (a new key written
# even when unset, a renamed one, another number format) would silently orphan them: every later
# sweep would recompute them, and `--reuse-runs-of-any-build` would find nothing. The list is each
# preset's first stage, as `--list-runs` prints it (the stages after it are planned from its results).
#   tests/run_keys/run_keys.sh <build-dir> [--update]
# --update writes the lists anew (after a change of a preset's runs that is meant: say so in the commit).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:?usage: $0 <build-dir> [--update]}")
update=${2:-}
empty=$(mktemp -d)
trap 'rm -rf "$empty"' EXIT
status=0 checked=0
for case_dir in "$root"/cases/*/; do
  case=$(basename "$case_dir")
  [ -f "$case_dir/presets.toml" ] || continue
  program=$build/bin/$case
  [ -x "$program" ] || { echo "FAIL: $program is not built"; status=1; continue; }
  for preset in $(sed -n 's/^\[\([a-z_0-9]*\)\]$/\1/p' "$case_dir/presets.toml"); do
    listed=$("$program" --preset "$preset" --out "$empty/out" --run-store "$empty/store" --list-runs \
             | awk -F'\t' '!/^#/ { print $2 "\t" $4 }' | sort)
    golden=$root/reference/$case/run_keys/$preset.tsv
    if [ "$update" = --update ]; then
      mkdir -p "$(dirname "$golden")"
      { echo "# $case $preset: stage 0's runs (label, file in the run store); tests/run_keys/run_keys.sh"
        echo "$listed"; } > "$golden.tmp" && mv "$golden.tmp" "$golden"
      echo "wrote $golden ($(echo "$listed" | wc -l) runs)"
    elif [ ! -f "$golden" ]; then
      echo "FAIL: $case $preset: no committed run keys ($golden; tests/run_keys/run_keys.sh $1 --update)"; status=1
    elif ! diff <(grep -v '^#' "$golden") <(echo "$listed") > "$empty/diff"; then
      echo "FAIL: $case $preset: the run keys changed (< committed, > now): its committed results no longer name runs in the store"
      cat "$empty/diff"; status=1
    else
      checked=$((checked + $(echo "$listed" | wc -l)))
    fi
    # The committed results' own record, where it has one (runs.tsv's kept_as, its 6th column):
    # every run of the first stage is among the files they were made from.
    runs=$case_dir/results/$preset/runs.tsv
    if [ "$update" != --update ] && [ -f "$runs" ] && [ "$(awk -F'\t' '!/^#/ { print NF; exit }' "$runs")" -ge 6 ]; then
      missing=$(comm -23 <(echo "$listed" | cut -f2 | sort) <(grep -v '^#' "$runs" | cut -f6 | sort))
      [ -z "$missing" ] || { echo "FAIL: $case $preset: runs not among those of results/$preset/runs.tsv:" $missing; status=1; }
    fi
  done
done
[ "$update" = --update ] || [ $status = 1 ] || echo "run keys: all $checked runs of the committed lists"
exit $status
