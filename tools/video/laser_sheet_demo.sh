#!/usr/bin/env bash
# The tunnel's instrument on a 3D run (docs/video_bursts.md): runs scenes/laser_sheet_3d.toml with
# its laser sheet, the video pipeline on the frames (the jump scaled by frame area, and the
# tunnel's 70 pixels as they are), and the correlation of the white-pixel count with the run's
# flux q at the same times, over the whole run and after its first second (the trigger's transient).
# Usage: tools/video/laser_sheet_demo.sh [BUILD_DIR]   (from the project's root; BUILD_DIR: build)
set -euo pipefail
build=${1:-build}
out=build/scenes/laser_sheet_3d
if [ ! -f "$out/final.h5" ]; then
  "$build/saltation" scenes/laser_sheet_3d.toml --overwrite
fi
"$build/bin/video_bursts" "$out/laser_sheet" --out "$out/bursts.tsv"
"$build/bin/video_bursts" "$out/laser_sheet" --jump-frame-pixels 0 --out "$out/bursts_70px.tsv"
# Pearson's r of white pixels (bursts.series.tsv, column 3) against q (series.tsv, column 7),
# row by row: both are sampled at the frames' steps (series_interval_s = laser_sheet_interval_s).
correlate() {
  awk -F'\t' -v from="$1" '
    FNR == 1 { file++ }
    /^#/ || $1 == "sample" { next }
    file == 1 { q[n1++] = $7; t[n1 - 1] = $1; next }
    file == 2 { w[n2++] = $3 }
    END {
      n = n1 < n2 ? n1 : n2; m = 0
      for (k = 0; k < n; k++) if (t[k] >= from) { x = w[k]; y = q[k]; sx += x; sy += y; sxx += x*x; syy += y*y; sxy += x*y; m++ }
      vx = sxx - sx*sx/m; vy = syy - sy*sy/m
      printf "from t = %g s: %d samples, mean white pixels %.1f, mean q %.4g kg/(m s), r = %.3f\n", from, m, sx/m, sy/m, (sxy - sx*sy/m) / sqrt(vx*vy)
    }' "$out/series.tsv" "$out/bursts.series.tsv"
}
echo "# white pixels against the flux q of the same run"
correlate 0
correlate 1
