#!/usr/bin/env bash
# A preset's kept runs as text beside its committed results (cases/<case>/results/<preset>/runs/),
# so that a preset longer than one sitting, or spread over machines, continues from what is
# committed, and a changed analysis re-reads the committed runs instead of running them again.
# A kept run is its record (run_store.hpp: the key, named scalars and tables to 17 digits, tens to
# hundreds of kB) and, when filmed, its laser sheet's white-pixel series; checkpoints (binary, and
# only a run's state in the middle) are not archived.
#
#   archive_runs.sh save <case> <preset> <build-dir> [--archive DIR] [-- <the case's options>]
#       the runs of the plan kept in <build-dir>/runs, copied to the archive (new and changed ones);
#       the case's options (--param, --set) change the plan as they would the run
#   archive_runs.sh restore <case> <preset> <build-dir> [--archive DIR]
#       the archive's runs copied into <build-dir>/runs, never over a file there (`make <case>` does
#       this first); a run is reused only under its own key and the build's physics fingerprint
#       (a run of another build is ignored, as in the store)
# --archive: another archive than cases/<case>/results/<preset>/runs; --run-store: another store
# than <build-dir>/runs (the program is always <build-dir>/bin/<case>).
set -euo pipefail

usage() { echo "usage: $0 save|restore <case> <preset> <build-dir> [--archive DIR] [--run-store DIR] [-- <the case's options>]" >&2; exit 2; }
[ $# -ge 4 ] || usage
action=$1 case=$2 preset=$3 build=$4
shift 4
root=$(cd "$(dirname "$0")/../.." && pwd)
[ -d "$root/cases/$case" ] || { echo "$0: error: case '$case': no directory cases/$case" >&2; exit 2; }
archive=$root/cases/$case/results/$preset/runs
store=$build/runs
case_options=()
while [ $# -gt 0 ]; do
  case $1 in
    --archive) [ $# -ge 2 ] || usage; archive=$2; shift 2 ;;
    --run-store) [ $# -ge 2 ] || usage; store=$2; shift 2 ;;
    --) shift; case_options=("$@"); break ;;
    *) echo "$0: error: unknown option '$1'" >&2; usage ;;
  esac
done

case $action in
  restore)
    [ -d "$archive" ] || exit 0
    mkdir -p "$store"
    restored=0
    for f in "$archive"/*.tsv; do
      [ -e "$f" ] || continue
      [ -e "$store/$(basename "$f")" ] && continue
      cp "$f" "$store/$(basename "$f").partial" && mv "$store/$(basename "$f").partial" "$store/$(basename "$f")"
      restored=$((restored + 1))
    done
    [ $restored = 0 ] || echo "archive_runs: $restored file(s) of $archive restored into $store"
    ;;
  save)
    program=$build/bin/$case
    [ -x "$program" ] || { echo "$0: error: $program is not built (make $case builds it)" >&2; exit 2; }
    listing=$("$program" --preset "$preset" --run-store "$store" --out "$build/cases/$case/$preset" --list-runs \
              ${case_options[@]+"${case_options[@]}"})
    mkdir -p "$archive"
    saved=0 kept=0
    copy() {  # a file of the store into the archive, when new or changed
      if ! cmp -s "$1" "$archive/$(basename "$1")"; then
        cp "$1" "$archive/$(basename "$1").partial" && mv "$archive/$(basename "$1").partial" "$archive/$(basename "$1")"
        saved=$((saved + 1))
      fi
    }
    kept_labels=" "
    while IFS=$'\t' read -r _stage label status file; do
      [ "$status" = kept ] || continue
      kept=$((kept + 1)) kept_labels="$kept_labels$label "
      copy "$store/$file"
    done < <(echo "$listing" | grep -v '^#')
    # their laser sheets' series: files of their own, under the key with the camera
    # (case_runner.hpp), each naming its run in its provenance line ("... [<preset>] run <label>")
    for series in "$store"/*.laser_sheet.tsv; do
      [ -e "$series" ] || continue
      label=$(sed -n "2s/.*\\[$preset\\] run \\([^ ]*\\)\$/\\1/p" "$series")
      [ -n "$label" ] && [[ $kept_labels == *" $label "* ]] && copy "$series"
    done
    missing=$(echo "$listing" | grep -v '^#' | awk -F'\t' '$3 != "kept"' | wc -l)
    echo "archive_runs: $kept kept run(s) of $case/$preset in $archive ($saved file(s) new or changed);" \
         "$missing run(s) of the plan not yet kept"
    ;;
  *) usage ;;
esac
