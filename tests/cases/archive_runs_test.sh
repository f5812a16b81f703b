#!/usr/bin/env bash
# The archive of a preset's kept runs (cases/common/archive_runs.sh), on a tiny plan of
# jump_metastability_2d run for real (two short 2D runs): `save` copies exactly the plan's kept runs
# out of the run store; `restore` into an empty store brings them back byte for byte, and the case
# program then finds every run of the plan kept (a preset continues from its archive); `restore`
# never writes over a file of the store and leaves no partial file; a second `save` copies nothing.
#   tests/cases/archive_runs_test.sh <build-dir>
set -uo pipefail
build=$(realpath "${1:?usage: $0 <build-dir>}")
program=$build/bin/jump_metastability_2d
source "$(dirname "$0")/preamble.sh"
# Two runs, one stage: the sweep at two theta, nothing placed from its results.
options=(--param "sweep=[0.1,0.2]" "series=[]" "grain_check=[]" "bed_height_check=[]" "perturbed_of_theta_c=[]"
         "settling_of_theta_c=[]" transient_s=0.2 --set scene.duration_s=0.4)
mkdir -p "$scratch/a" "$scratch/b"
"$program" --preset ci --no-figures --workers 2 --bed-store "$build/beds" --run-store "$scratch/a/runs" --out "$scratch/a/out" \
  "${options[@]}" > "$scratch/run.log" 2>&1 || fail "the tiny plan did not run: $(tail -3 "$scratch/run.log")"
list() {  # list <store>: the plan's runs, label and status
  "$program" --preset ci --run-store "$1" --out "$scratch/out" --list-runs "${options[@]}" | grep -v '^#' | cut -f2,3
}
kept_files=$("$program" --preset ci --run-store "$scratch/a/runs" --out "$scratch/out" --list-runs "${options[@]}" |
             awk -F'\t' '$3 == "kept" { print $4 }' | sort)
[ "$(echo "$kept_files" | grep -c .)" = 2 ] || fail "the tiny plan kept not 2 runs: $kept_files"

bash cases/common/archive_runs.sh save jump_metastability_2d ci "$build" --run-store "$scratch/a/runs" --archive "$scratch/archive" -- "${options[@]}" \
  > "$scratch/save.log" || fail "save failed: $(cat "$scratch/save.log")"
archived=$(ls "$scratch/archive" | sort)
[ "$archived" = "$kept_files" ] || fail "the archive holds '$archived', not the plan's kept runs '$kept_files'"
grep -q "2 kept run(s)" "$scratch/save.log" || fail "save does not say it kept 2 runs: $(cat "$scratch/save.log")"

bash cases/common/archive_runs.sh restore jump_metastability_2d ci "$build" --run-store "$scratch/b/runs" --archive "$scratch/archive" > /dev/null ||
  fail "restore failed"
for f in $kept_files; do
  cmp -s "$scratch/a/runs/$f" "$scratch/b/runs/$f" || fail "restored $f differs from the store's"
done
[ -z "$(ls "$scratch/b/runs" | grep partial)" ] || fail "restore left partial files: $(ls "$scratch/b/runs")"
statuses=$(list "$scratch/b/runs" | cut -f2 | sort -u)
[ "$statuses" = kept ] || fail "after restore the plan's runs are '$statuses', not all kept"

first=$(echo "$kept_files" | head -1)
echo "# changed in the store" >> "$scratch/b/runs/$first"
bash cases/common/archive_runs.sh restore jump_metastability_2d ci "$build" --run-store "$scratch/b/runs" --archive "$scratch/archive" > /dev/null
tail -1 "$scratch/b/runs/$first" | grep -q "changed in the store" || fail "restore wrote over the store's $first"

bash cases/common/archive_runs.sh save jump_metastability_2d ci "$build" --run-store "$scratch/a/runs" --archive "$scratch/archive" -- "${options[@]}" \
  > "$scratch/save2.log"
grep -q "(0 file(s) new or changed)" "$scratch/save2.log" || fail "a second save copied files: $(cat "$scratch/save2.log")"
[ $status = 0 ] && echo "archive_runs: save copies the plan's kept runs, restore brings them back byte for byte without overwriting, the plan resumes from them"
exit $status
